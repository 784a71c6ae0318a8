#include "coflow/sim/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::sim {

RunMetrics::RunMetrics(const scenario::Scenario& s, double tolerance_m, double speed_tolerance_mps)
    : scenario_(s), tolerance_m_(tolerance_m), speed_tolerance_mps_(speed_tolerance_mps) {}

double RunMetrics::clearance_to_obstacles(const Eigen::Vector3d& p, double own_radius_m) const {
  double c = std::numeric_limits<double>::infinity();
  for (const auto& o : scenario_.obstacles) {
    const double d = (p.head<2>() - o.center_m).norm() - o.radius_m - own_radius_m;
    c = std::min(c, d);
  }
  return c;
}

void RunMetrics::update(const RunSample& x) {
  RunSummary& s = summary_;
  // Obstacles are vertical cylinders taller than the flight: clearance is horizontal.
  // An agent occupies robot_radius around its centre; the payload is the polyline
  // through its grasp points (sampled), which lies inside the formation.
  for (int i = 0; i < x.agents; ++i) {
    s.min_clearance_m = std::min(
        s.min_clearance_m, clearance_to_obstacles(x.agent_position_m[i], scenario_.team.robot_radius_m));
  }
  double payload_c = clearance_to_obstacles(x.payload_position_m, 0.0);
  for (int i = 0; i < x.agents; ++i) {
    const Eigen::Vector3d& a = x.grasp_position_m[i];
    const Eigen::Vector3d& b = x.grasp_position_m[(i + 1) % x.agents];
    constexpr int kSamples = 8;
    for (int k = 0; k <= kSamples; ++k) {
      const double u = static_cast<double>(k) / kSamples;
      payload_c = std::min(payload_c, clearance_to_obstacles(a + u * (b - a), 0.0));
    }
    if (x.agents == 2) break;  // a bar: one segment
  }
  s.min_payload_clearance_m = std::min(s.min_payload_clearance_m, payload_c);
  s.min_clearance_m = std::min(s.min_clearance_m, payload_c);
  s.max_internal_force_n = std::max(s.max_internal_force_n, x.internal_force_n);
  s.max_rotor_speed_ratio = std::max(s.max_rotor_speed_ratio, x.max_rotor_speed_ratio);
  const double speed = x.payload_velocity_mps.head<2>().norm();
  s.max_speed_mps = std::max(s.max_speed_mps, speed);
  if (x.have_setpoint) {
    s.max_tracking_error_m =
        std::max(s.max_tracking_error_m, (x.payload_position_m.head<2>() - x.setpoint_m).norm());
  }
  s.max_altitude_error_m =
      std::max(s.max_altitude_error_m, std::fabs(x.payload_position_m.z() - scenario_.altitude_m));
  s.final_distance_m = (x.payload_position_m.head<2>() - scenario_.goal_m).norm();
  s.final_speed_mps = speed;
  if (!s.reached && x.planner_arrived && s.final_distance_m <= tolerance_m_ &&
      speed <= speed_tolerance_mps_) {
    s.reached = true;
    s.arrival_time_s = x.t_s;
  }
}

}  // namespace coflow::sim
