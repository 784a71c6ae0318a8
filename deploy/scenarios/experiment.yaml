# Paper Sec. V: two hexacopters (DJI F550 frame, six E300 motors, 2.5 kg each with a
# 1-DOF arm) carry a payload past two obstacles unknown in advance, in a motion-capture
# room (Vicon, 100 Hz). v_max = 1/3 m/s, kappa_max = 3.5 1/m.
name: experiment
start: [-3.5, 0.0]
goal: [3.5, 0.2]
altitude: 1.2
constraints:
  v_max: 0.3333333333333333
  kappa_max: 3.5
obstacles:
  - {center: [-1.2, 0.15], radius: 0.15}
  - {center: [1.6, -0.35], radius: 0.15}
sensing_range: 1.5
team:
  agents: 2
  grasp_distance: 1.0
  robot_radius: 0.45        # F550 with 10-inch propellers
obstacle_margin: 0.1
manipulator:
  airframe: hex
  body_mass: 2.2            # kg; with the arm about 2.5 kg as in the paper
  rotor_arm: 0.275          # m, F550 motor-to-centre
  omega_max: 1000.0         # rad/s
  arm_dof: 1
  link_length: [0.3]
  link_mass: [0.3]
payload:
  mass: 0.4
planner:
  filter_window: 0.5
  filter_alpha: 0.5
