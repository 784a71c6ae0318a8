# The team-size course (issue 12): two obstacles near the straight line, 9 m, grasp
# distance 1 m; only team.agents changes between the runs of docs/results.md ("Teams").
# The system tests fly it with N = 3 and 4 (a copy with team.agents changed).
name: team-course
start: [0.0, 0.0]
goal: [9.0, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles:
  - {center: [2.5, 0.2], radius: 0.3}
  - {center: [6.5, -0.3], radius: 0.3}
sensing_range: 3.0
team:
  agents: 2
  grasp_distance: 1.0
  robot_radius: 0.3
run:
  max_sim_time_s: 60
