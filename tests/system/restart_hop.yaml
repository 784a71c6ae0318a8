# A straight 4 m hop on the wall clock for the restart tests: a process is killed while the
# team cruises and started again; the failsafe's defaults (a peer silent for 2 s lands) leave
# it the time to rejoin.
name: restart-hop
start: [0.0, 0.0]
goal: [4.0, 0.0]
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
run:
  max_sim_time_s: 40
