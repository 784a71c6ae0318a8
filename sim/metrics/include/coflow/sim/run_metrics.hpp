#pragma once
// What a run is judged by (contracts.md, `coflow run` summary): clearance of every agent
// and of the payload to every obstacle surface, internal force, rotor-speed ratio,
// payload speed, tracking error, arrival. Pure: fed truth once per tick.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "coflow/scenario/scenario.hpp"

namespace coflow::sim {

// Signed horizontal (xy) distance [m] from p to the payload's outline through the
// grasp points: for n = 2 the bar, the segment between them; for n >= 3 the plate, the
// polygon through them in order (negative inside it, by the depth to its boundary).
double payload_outline_distance_m(const Eigen::Vector2d& p, const Eigen::Vector3d* grasp_m, int n);

struct RunSample {
  double t_s{0.0};                                              // [s] sim time
  Eigen::Vector3d payload_position_m{Eigen::Vector3d::Zero()};  // [m; world]
  Eigen::Vector3d payload_velocity_mps{Eigen::Vector3d::Zero()};
  const Eigen::Vector3d* agent_position_m{nullptr};  // [m; world] N multirotor centres
  const Eigen::Vector3d* grasp_position_m{nullptr};  // [m; world] N end-effectors, by agent id
  int agents{0};
  double internal_force_n{0.0};
  double max_rotor_speed_ratio{0.0};
  bool have_setpoint{false};
  Eigen::Vector2d setpoint_m{Eigen::Vector2d::Zero()};  // [m; world xy] commanded centroid
  double setpoint_kappa_per_m{0.0};                     // [1/m] its path's curvature
  bool planner_arrived{false};
};

struct RunSummary {
  bool reached{false};
  double arrival_time_s{-1.0};
  double final_distance_m{0.0};
  double final_speed_mps{0.0};
  // [m] agents (robot_radius around each centre) and payload; <= 0 means contact
  double min_clearance_m{std::numeric_limits<double>::infinity()};
  // [m] obstacle surface to the payload's bar or plate (<= 0: overlap, also an obstacle
  // inside the plate's polygon)
  double min_payload_clearance_m{std::numeric_limits<double>::infinity()};
  double max_internal_force_n{0.0};
  double max_rotor_speed_ratio{0.0};
  double max_speed_mps{0.0};
  double max_tracking_error_m{0.0};
  double max_altitude_error_m{0.0};
};

class RunMetrics {
 public:
  // Arrival: payload within `tolerance_m` of the goal (xy) at under `speed_tolerance_mps`
  // while the planner reports arrival.
  RunMetrics(const scenario::Scenario& s, double tolerance_m = 0.1,
             double speed_tolerance_mps = 0.05);
  void update(const RunSample& sample);
  const RunSummary& summary() const { return summary_; }

 private:
  // Moving obstacles where they are at t_s (sim time).
  double clearance_to_obstacles(const Eigen::Vector3d& p, double own_radius_m, double t_s) const;
  const scenario::Scenario& scenario_;
  double tolerance_m_;
  double speed_tolerance_mps_;
  RunSummary summary_;
};

}  // namespace coflow::sim
