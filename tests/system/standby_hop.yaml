# single_obstacle with a hot-standby planner (tests/system/standby_test.cpp): the paper's
# single-obstacle course, flown with a second planner that takes over when the first is lost.
name: single-obstacle-standby
start: [0.0, 0.0]
goal: [6.0, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles:
  - {center: [3.0, 0.1], radius: 0.3}
sensing_range: 2.0
team:
  agents: 2
  grasp_distance: 1.2
  robot_radius: 0.3
run:
  standby_planner: true
