#include "coflow/sim/position_hold.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace coflow::sim {

namespace {
Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }
}  // namespace

PositionHold::PositionHold(const AgentParams& params, const HoverInputs& hover, double gravity_mps2,
                           const PositionHoldGains& gains)
    : p_(params), g_(gains), gravity_mps2_(gravity_mps2) {
  const Eigen::Matrix<double, 4, kMaxRotors> a = rotor_allocation(p_);
  RotorVector w2 = RotorVector::Zero();
  for (int k = 0; k < p_.rotor_count; ++k)
    w2[k] = hover.rotor_speed_rad_s[k] * hover.rotor_speed_rad_s[k];
  hover_wrench_ = a * w2;
  // Unused rotors are zero columns: A^T (A A^T)^-1 leaves them at zero.
  allocation_pinv_ = a.transpose() * (a * a.transpose()).inverse();
}

void PositionHold::engage(const RigidBodyState& body) {
  hold_m_ = body.position_m;
  const Eigen::Matrix3d r = body.orientation.toRotationMatrix();
  yaw_rad_ = std::atan2(r(1, 0), r(0, 0));
}

RotorVector PositionHold::rotor_speeds(const RigidBodyState& body) const {
  const Eigen::Matrix3d r = body.orientation.toRotationMatrix();
  // The hover thrust carries the aircraft and its share of the payload: that mass is moved.
  const double mass_kg = hover_wrench_[0] / gravity_mps2_;
  const Eigen::Vector3d accel_mps2 = -g_.position_per_s2 * (body.position_m - hold_m_) -
                                     g_.velocity_per_s * body.velocity_mps +
                                     Eigen::Vector3d(0.0, 0.0, gravity_mps2_);
  const Eigen::Vector3d force_n = mass_kg * accel_mps2;
  const double thrust_n = std::max(0.0, force_n.dot(r.col(2)));
  const Eigen::Vector3d b3 = force_n.normalized();
  const Eigen::Vector3d heading(std::cos(yaw_rad_), std::sin(yaw_rad_), 0.0);
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  Eigen::Matrix3d rd;
  rd.col(0) = b2.cross(b3);
  rd.col(1) = b2;
  rd.col(2) = b3;
  const Eigen::Vector3d e_r = 0.5 * vee(rd.transpose() * r - r.transpose() * rd);
  const Eigen::Vector3d moment_nm =
      hover_wrench_.tail<3>() +
      p_.body_inertia_kgm2.cwiseProduct(-g_.attitude_per_s2 * e_r -
                                        g_.rate_per_s * body.angular_velocity_rad_s);
  Eigen::Vector4d wrench;
  wrench << thrust_n, moment_nm;
  const RotorVector w2 = allocation_pinv_ * wrench;
  RotorVector omega = RotorVector::Zero();
  const double lo = p_.omega_min_rad_s * p_.omega_min_rad_s;
  const double hi = p_.omega_max_rad_s * p_.omega_max_rad_s;
  for (int k = 0; k < p_.rotor_count; ++k) omega[k] = std::sqrt(std::clamp(w2[k], lo, hi));
  return omega;
}

}  // namespace coflow::sim
