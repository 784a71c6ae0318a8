name: moving-obstacle
# Beyond the paper (issue #29): one obstacle crossing the straight line at 0.3 m/s, in
# front of the team, timed to meet it there. The planner flies the flow relative to the
# obstacle (docs/planner.md, "Moving obstacles").
start: [0.0, 0.0]          # centroid start in the horizontal plane, m
goal: [6.0, 0.0]           # centroid goal, m
altitude: 1.0              # flight altitude of the payload, m
constraints:
  v_max: 0.8               # m/s, centroid speed limit
  kappa_max: 2.5           # 1/m, curvature limit of the flown (filtered) centroid path
obstacles:                 # vertical cylinders, unknown to the planner until sensed
  - {center: [3.0, -1.8], radius: 0.3, velocity: [0.0, 0.3]}   # centre at t = 0; m/s, constant
sensing_range: 2.0         # m; an obstacle becomes known when the centroid comes this close to its surface
team:
  agents: 2                # N aerial manipulators, N >= 2
  grasp_distance: 1.2      # m between neighbouring grasp points
  robot_radius: 0.3        # m, one manipulator with its rotors
