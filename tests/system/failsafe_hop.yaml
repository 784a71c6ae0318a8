# A straight 4 m hop on the wall clock, for the failsafe tests: a process is stopped or
# killed while the team cruises, and the agents must hold (or land) in bounded time.
name: failsafe-hop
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
failsafe:
  land_after_s: 0.5
  land_altitude_m: 0.4
run:
  max_sim_time_s: 11
