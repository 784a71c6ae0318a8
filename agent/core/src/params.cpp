#include "coflow/agent/params.hpp"

#include <algorithm>
#include <cmath>

#include "coflow/agent/rotation.hpp"

namespace coflow::agent {

double ArmParams::mass_kg() const {
  double m = 0.0;
  for (int j = 0; j < dof; ++j) m += link_mass_kg[static_cast<std::size_t>(j)];
  return m;
}

ManipulatorParams manipulator_params_from(const scenario::Manipulator& m, double gravity_mps2) {
  ManipulatorParams p;
  p.body_mass_kg = m.body_mass_kg;
  p.body_inertia_kgm2 = m.body_inertia_kgm2;
  p.gravity_mps2 = gravity_mps2;
  p.rotors = rotor_params_from(m);
  p.arm.dof = std::clamp(m.arm_dof, 0, kMaxArmDof);
  for (int j = 0; j < p.arm.dof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    auto at = [i](const std::vector<double>& v, double fallback) {
      return i < v.size() ? v[i] : fallback;
    };
    p.arm.link_length_m[i] = at(m.link_length_m, 0.0);
    p.arm.link_mass_kg[i] = at(m.link_mass_kg, 0.0);
    p.arm.joint_min_rad[i] = at(m.joint_min_rad, -M_PI);
    p.arm.joint_max_rad[i] = at(m.joint_max_rad, M_PI);
  }
  return p;
}

PayloadShare payload_share_from(const scenario::Payload& p, const scenario::Team& team,
                                double payload_yaw_in_ee_rad) {
  PayloadShare s;
  const int n = team.agents < 1 ? 1 : team.agents;
  s.share = 1.0 / static_cast<double>(n);
  s.mass_kg = s.share * p.mass_kg;
  const double c = std::cos(payload_yaw_in_ee_rad), sn = std::sin(payload_yaw_in_ee_rad);
  Eigen::Matrix3d r_ee_payload;
  r_ee_payload << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;
  // A plate (N >= 3): no c_i J_o at the end-effector. The N shares c_i m_o at the
  // vertices already carry m_o R^2 about z (and m_o R^2 / 2 in plane), more than the
  // plate's own m_o R^2 (1 + 2 cos^2(pi/N)) / 6, so the rotational share counts it twice;
  // and rigidly at each end-effector (where the simulator has a link tied to the plate
  // by the rotational spring) it made the loop of N >= 6 unstable from rounding
  // (docs/sim.md "Teams", TeamHover in tests/agent/team_flight_test.cpp). The bar of
  // N = 2 keeps it: two-agent flights are unchanged.
  if (team.agents <= 2) {
    s.inertia_kgm2 =
        s.share * r_ee_payload * p.inertia_kgm2.asDiagonal() * r_ee_payload.transpose();
  } else {
    s.inertia_kgm2.setZero();
  }
  s.com_in_ee_m.setZero();
  return s;
}

}  // namespace coflow::agent
