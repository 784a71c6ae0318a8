# A short hop without obstacles: the wall-clock system test flies it in real time.
name: short-hop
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
run:
  max_sim_time_s: 30
