# Paper Sec. IV, Fig. 8: several obstacles, v_max = 0.8 m/s, kappa_max = 2.5 1/m.
# Quadrotors with a 2-DOF arm (the manipulator defaults), two agents. The obstacles sit
# near the straight line so that the path must bend round each in turn.
name: multi-obstacle-k25
start: [0.0, 0.0]
goal: [14.0, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles:
  - {center: [3.0, 0.1], radius: 0.3}
  - {center: [7.0, -1.0], radius: 0.35}
  - {center: [11.0, 0.0], radius: 0.3}
sensing_range: 2.0
team:
  agents: 2
  grasp_distance: 1.2
  robot_radius: 0.3
