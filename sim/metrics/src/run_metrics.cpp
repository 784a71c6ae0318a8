#include "coflow/sim/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::sim {

namespace {

double segment_distance_m(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                          const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

}  // namespace

double payload_outline_distance_m(const Eigen::Vector2d& p, const Eigen::Vector3d* grasp_m, int n) {
  if (n < 2)
    return n == 1 ? (p - grasp_m[0].head<2>()).norm() : std::numeric_limits<double>::infinity();
  if (n == 2) return segment_distance_m(p, grasp_m[0].head<2>(), grasp_m[1].head<2>());
  double d = std::numeric_limits<double>::infinity();
  bool inside = false;  // even-odd rule: crossings of a ray from p towards +x
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d a = grasp_m[j].head<2>();
    const Eigen::Vector2d b = grasp_m[i].head<2>();
    d = std::min(d, segment_distance_m(p, a, b));
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside ? -d : d;
}

RunMetrics::RunMetrics(const scenario::Scenario& s, double tolerance_m, double speed_tolerance_mps)
    : scenario_(s), tolerance_m_(tolerance_m), speed_tolerance_mps_(speed_tolerance_mps) {}

double RunMetrics::clearance_to_obstacles(const Eigen::Vector3d& p, double own_radius_m,
                                          double t_s) const {
  double c = std::numeric_limits<double>::infinity();
  for (const auto& o : scenario_.obstacles) {
    const double d = (p.head<2>() - o.center_at(t_s)).norm() - o.radius_m - own_radius_m;
    c = std::min(c, d);
  }
  return c;
}

void RunMetrics::update(const RunSample& x) {
  RunSummary& s = summary_;
  // Obstacles are vertical cylinders taller than the flight: clearance is horizontal.
  // An agent occupies robot_radius around its centre; the payload is the bar (N = 2) or
  // plate (N >= 3) spanning its grasp points, so an obstacle inside the plate's polygon
  // counts (negative clearance), not only one near its edges.
  for (int i = 0; i < x.agents; ++i) {
    s.min_clearance_m = std::min(
        s.min_clearance_m,
        clearance_to_obstacles(x.agent_position_m[i], scenario_.team.robot_radius_m, x.t_s));
  }
  double payload_c = clearance_to_obstacles(x.payload_position_m, 0.0, x.t_s);
  for (const auto& o : scenario_.obstacles) {
    payload_c = std::min(
        payload_c,
        payload_outline_distance_m(o.center_at(x.t_s), x.grasp_position_m, x.agents) - o.radius_m);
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
