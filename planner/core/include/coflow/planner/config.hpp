#pragma once
// Planner parameters. Mission and limits come from the scenario; the tuning has defaults
// (the paper's where it gives them) and is read from the scenario file's optional
// `planner:` section by planner/offline (docs/planner.md lists the keys).

#include <Eigen/Core>

#include "coflow/planner/flow_field.hpp"

namespace coflow::planner {

struct PlannerConfig {
  // Mission and limits.
  Eigen::Vector2d start_m{0.0, 0.0};  // [m; world xy] centroid start
  Eigen::Vector2d goal_m{6.0, 0.0};   // [m; world xy] centroid goal
  double v_max_mps{0.8};              // [m/s] speed limit of the flown (filtered) path
  double kappa_max_per_m{2.5};        // [1/m] curvature limit of the flown path

  // Stepping.
  double dt_s{0.01};  // [s] control period (100 Hz, the Vicon rate)

  // Flow and activation (eqs. 18, 22-24).
  double c_s_mps{1.0};                    // [m/s] attraction magnitude c_s before the cap (22)
  double start_activation_radius_m{0.5};  // [m] h_s acts within this distance of the start
  double epsilon{0.1};                    // [-] h_s(0) = epsilon / (1 + epsilon) (eq. 24)
  ObstacleModel obstacle_model{ObstacleModel::kCircleTheorem};  // see flow_field.hpp
  double goal_fade_radius_m{0.5};  // [m] kPaperDoublet: doublets fade out within this

  // Arrival (replaces h_g, eq. 23: finite time, bounded acceleration and jerk).
  double goal_activation_radius_m{1.0};       // [m] minimum braking distance (paper's b_p)
  double max_accel_mps2{0.5};                 // [m/s^2] braking acceleration bound on arrival
  double max_jerk_mps3{1.0};                  // [m/s^3] jerk bound on arrival
  double arrival_tolerance_m{0.01};           // [m] filtered centroid to goal, to count as arrived
  double arrival_speed_tolerance_mps{0.005};  // [m/s] filtered speed, to count as arrived

  // Filter (25): paper Sec. IV uses 0.5 s and alpha = 0.5.
  double filter_window_s{0.5};  // [s] moving-average window
  double filter_alpha_s{0.5};   // [s] low-pass time constant alpha

  // VCC (Alg. 1).
  double vcc_step_m{0.02};           // [m] lateral step of the entry waypoint x_in
  double vcc_max_offset_m{3.0};      // [m] give up beyond this lateral shift, or beyond ...
  double vcc_max_offset_radii{3.0};  // [-] ... this many inflated radii of the obstacle, if
                                     //     more: the obstacle a team of 8 inflates to 1.9 m
                                     //     needed a 3.6-4 m shift on the team course
  double vcc_kappa_fraction{1.0};    // [-] raw streamline held to this fraction of kappa_max
  double vcc_rollout_ds_m{0.03};     // [m] arc-length step of the streamline roll-out
  double vcc_clearance_m{0.02};      // [m] clearance to inflated surfaces that VCC keeps
                                     //     on the raw streamline and the filtered roll-out
  // Transition onto the new streamline: the lateral offset x_c^d - x_in fades with a
  // quintic in the ARC LENGTH of the new streamline over L = sqrt(5.77 b / (f kappa_max))
  // (the quintic's own curvature is then about f kappa_max), with the flow slowed so that
  // flow plus offset rate stays within v_max. f is tried from this list, largest L first;
  // the filtered roll-out decides.
  double transition_kappa_fractions[3]{0.5, 1.0, 2.0};
  double transition_min_length_m{0.3};  // [m]

  // Below this filtered speed the curvature of the flown path is not constrained: at rest
  // the heading is undefined and the lateral acceleration kappa v^2 vanishes.
  double kappa_min_speed_mps{0.02};  // [m/s]

  // Moving obstacles: the planner's circle of one moving at u grows by
  // moving_lag_margin |u| (W/2 + alpha), the distance it moves while the filtered path
  // trails the raw one (docs/planner.md, "Moving obstacles"). Static ones: unchanged.
  double moving_lag_margin{1.0};  // [-]
  double moving_recheck_s{0.5};   // [s] between checks of the flown path against them
  double moving_band_radii{1.0};  // [-] the carrier velocity fades out over this many radii
  // A clearance to a known circle shrinks by at most this fraction per second while
  // something moves (a barrier behind the flow; Planner::keep_out).
  double moving_barrier_rate_per_s{2.0};  // [1/s]
  // The VCC roll-out against a moving obstacle judges this long ahead (its prediction is
  // open loop; the rechecks correct the rest).
  double moving_verify_horizon_s{6.0};  // [s]

  // Failure detection.
  double stall_speed_mps{1e-3};  // [m/s] raw speed below this counts as stalled ...
  double stall_time_s{3.0};      // [s] ... for this long (outside the arrival phase)
};

}  // namespace coflow::planner
