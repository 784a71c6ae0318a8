# The hardware path in CI: the simulator streams its emulated motion capture as NatNet
# (Y-up, like Motive) on loopback; coflow_mocap_bridge turns it back into the pose topic.
# The system test rewrites the two ports to free ones.
name: natnet-hop
start: [0.0, 0.0]
goal: [1.5, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles: []
sensing_range: 2.0
team:
  agents: 2
  grasp_distance: 1.2
  robot_radius: 0.3
sim:
  natnet: {enabled: true, command_port: 41510, data_port: 41511, up_axis: y}
mocap:
  source: natnet
  server: 127.0.0.1
  local: 127.0.0.1
  command_port: 41510
  data_port: 41511
  up_axis: y
  bodies:
    - {rigid_body: 1, agent: 1}
    - {rigid_body: 2, agent: 2}
run:
  max_sim_time_s: 30
