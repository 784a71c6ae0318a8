# A straight 3 m flight for the lossy-link system test (wifi_test.cpp): long enough for a
# 1 s cut of one agent's link while cruising, and a resume, in about 15 s.
name: wifi-hop
start: [0.0, 0.0]
goal: [3.0, 0.0]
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
