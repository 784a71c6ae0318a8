#include "coflow/scenario/scenario.hpp"

#include <cmath>
#include <numeric>

namespace coflow::scenario {

double Manipulator::arm_mass_kg() const {
  return std::accumulate(link_mass_kg.begin(), link_mass_kg.end(), 0.0);
}

double formation_radius_m(const Team& team) {
  const double n = static_cast<double>(team.agents < 2 ? 2 : team.agents);
  return team.grasp_distance_m / (2.0 * std::sin(M_PI / n));
}

Eigen::Vector3d polygon_plate_inertia_kgm2(int n, double circumradius_m, double mass_kg) {
  // Second moments of area of a polygon from its vertices (Green's theorem over each edge
  // i -> i+1, cross_i = x_i y_{i+1} - x_{i+1} y_i): A = sum cross_i / 2,
  // int y^2 dA = sum cross_i (y_i^2 + y_i y_{i+1} + y_{i+1}^2) / 12, likewise for x.
  double area = 0.0;
  double int_x2 = 0.0;
  double int_y2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    const double a1 = 2.0 * M_PI * static_cast<double>(i + 1) / static_cast<double>(n);
    const double x0 = circumradius_m * std::cos(a0);
    const double y0 = circumradius_m * std::sin(a0);
    const double x1 = circumradius_m * std::cos(a1);
    const double y1 = circumradius_m * std::sin(a1);
    const double cross = x0 * y1 - x1 * y0;
    area += 0.5 * cross;
    int_x2 += cross * (x0 * x0 + x0 * x1 + x1 * x1) / 12.0;
    int_y2 += cross * (y0 * y0 + y0 * y1 + y1 * y1) / 12.0;
  }
  const double density_kg_m2 = mass_kg / area;
  const double ixx = density_kg_m2 * int_y2;  // thin plate: no z extent
  const double iyy = density_kg_m2 * int_x2;
  return {ixx, iyy, ixx + iyy};
}

Eigen::Vector3d default_payload_inertia_kgm2(const Team& team, double mass_kg) {
  if (team.agents <= 2) return Payload{}.inertia_kgm2;
  return polygon_plate_inertia_kgm2(team.agents, formation_radius_m(team), mass_kg);
}

Payload default_payload(const Team& team) {
  Payload p;
  p.mass_kg = kPayloadMassPerGraspKg * static_cast<double>(team.agents < 2 ? 2 : team.agents);
  p.inertia_kgm2 = default_payload_inertia_kgm2(team, p.mass_kg);
  return p;
}

double inflated_radius_m(const Scenario& s, const Obstacle& o) {
  return o.radius_m + formation_radius_m(s.team) + s.team.robot_radius_m + s.obstacle_margin_m;
}

namespace {
bool finite2(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
}  // namespace

std::optional<Problem> validate(const Scenario& s) {
  if (!finite2(s.start_m)) return Problem{"start", "must be two finite numbers"};
  if (!finite2(s.goal_m)) return Problem{"goal", "must be two finite numbers"};
  if (!std::isfinite(s.altitude_m) || s.altitude_m <= 0.0)
    return Problem{"altitude", "must be a finite number > 0"};
  if (!std::isfinite(s.constraints.v_max_mps) || s.constraints.v_max_mps <= 0.0)
    return Problem{"constraints.v_max", "must be a finite number > 0"};
  if (!std::isfinite(s.constraints.kappa_max_per_m) || s.constraints.kappa_max_per_m <= 0.0)
    return Problem{"constraints.kappa_max", "must be a finite number > 0"};
  if (!std::isfinite(s.sensing_range_m) || s.sensing_range_m <= 0.0)
    return Problem{"sensing_range", "must be a finite number > 0"};
  if (s.team.agents < 2 || s.team.agents > kMaxTeamSize)
    return Problem{"team.agents", "must be in [2, " + std::to_string(kMaxTeamSize) + "]"};
  if (!std::isfinite(s.team.grasp_distance_m) || s.team.grasp_distance_m <= 0.0)
    return Problem{"team.grasp_distance", "must be a finite number > 0"};
  if (!std::isfinite(s.team.robot_radius_m) || s.team.robot_radius_m < 0.0)
    return Problem{"team.robot_radius", "must be a finite number >= 0"};
  if (!std::isfinite(s.obstacle_margin_m) || s.obstacle_margin_m < 0.0)
    return Problem{"obstacle_margin", "must be a finite number >= 0"};
  if ((s.goal_m - s.start_m).norm() < 1e-6) return Problem{"goal", "must differ from start"};
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    if (!finite2(o.center_m)) return Problem{key + ".center", "must be two finite numbers"};
    if (!std::isfinite(o.radius_m) || o.radius_m < 0.0)
      return Problem{key + ".radius", "must be a finite number >= 0"};
    if (!finite2(o.velocity_mps) || o.velocity_mps.norm() > kMaxObstacleSpeedMps)
      return Problem{key + ".velocity",
                     "must be two finite numbers [vx, vy] in m/s, speed at most " +
                         std::to_string(static_cast<int>(kMaxObstacleSpeedMps)) + " m/s"};
    const double r = inflated_radius_m(s, o);
    if ((s.start_m - o.center_m).norm() <= r)
      return Problem{"start", "lies inside inflated " + key + " (inflated radius " +
                                  std::to_string(r) + " m)"};
    if ((s.goal_m - o.center_m).norm() <= r)
      return Problem{
          "goal", "lies inside inflated " + key + " (inflated radius " + std::to_string(r) + " m)"};
  }
  const Manipulator& m = s.manipulator;
  const auto n = static_cast<std::size_t>(m.arm_dof);
  if (m.arm_dof < 1 || m.arm_dof > 6) return Problem{"manipulator.arm_dof", "must be 1..6"};
  if (m.link_length_m.size() != n)
    return Problem{"manipulator.link_length", "needs arm_dof entries"};
  if (m.link_mass_kg.size() != n) return Problem{"manipulator.link_mass", "needs arm_dof entries"};
  if (m.joint_min_rad.size() != n || m.joint_max_rad.size() != n)
    return Problem{"manipulator.joint_limits", "needs arm_dof entries"};
  for (std::size_t j = 0; j < n; ++j) {
    if (!(m.link_length_m[j] > 0.0) || !std::isfinite(m.link_length_m[j]))
      return Problem{"manipulator.link_length", "must be finite and > 0"};
    if (!(m.link_mass_kg[j] >= 0.0) || !std::isfinite(m.link_mass_kg[j]))
      return Problem{"manipulator.link_mass", "must be finite and >= 0"};
    if (!(m.joint_min_rad[j] < m.joint_max_rad[j]))
      return Problem{"manipulator.joint_limits", "min must be below max"};
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(m.body_mass_kg)) return Problem{"manipulator.body_mass", "must be finite and > 0"};
  if (!positive(m.body_inertia_kgm2.minCoeff()) || !m.body_inertia_kgm2.allFinite())
    return Problem{"manipulator.body_inertia", "must be finite and > 0"};
  if (!positive(m.rotor_arm_m)) return Problem{"manipulator.rotor_arm", "must be finite and > 0"};
  if (!positive(m.k_f)) return Problem{"manipulator.k_f", "must be finite and > 0"};
  if (!positive(m.k_m)) return Problem{"manipulator.k_m", "must be finite and > 0"};
  if (!(m.omega_min_rad_s >= 0.0) || !(m.omega_min_rad_s < m.omega_max_rad_s) ||
      !std::isfinite(m.omega_max_rad_s))
    return Problem{"manipulator.omega_max", "must be finite and above omega_min >= 0"};
  if (!positive(m.rotor_time_constant_s))
    return Problem{"manipulator.rotor_time_constant", "must be finite and > 0"};
  if (!positive(s.payload.mass_kg)) return Problem{"payload.mass", "must be finite and > 0"};
  if (!positive(s.payload.inertia_kgm2.minCoeff()) || !s.payload.inertia_kgm2.allFinite())
    return Problem{"payload.inertia", "must be finite and > 0"};
  return std::nullopt;
}

}  // namespace coflow::scenario
