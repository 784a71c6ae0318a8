#include "coflow/agent/kinematics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "coflow/agent/rotation.hpp"

namespace coflow::agent {

ArmChain arm_chain(const ArmParams& arm, const VectorJ& joints_rad) {
  ArmChain c;
  c.dof = arm.dof;
  c.origin_m[0].setZero();
  double phi = 0.0;
  for (int j = 0; j < arm.dof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    phi += joints_rad[j];
    c.phi_rad[i] = phi;
    c.origin_m[i + 1] =
        c.origin_m[i] + arm.link_length_m[i] * Eigen::Vector3d(-std::sin(phi), 0.0, -std::cos(phi));
  }
  return c;
}

EndEffectorPose forward_kinematics(const ArmParams& arm, const Eigen::Vector3d& body_position_m,
                                   const Eigen::Matrix3d& body_rotation,
                                   const VectorJ& joints_rad) {
  const ArmChain c = arm_chain(arm, joints_rad);
  const double phi = arm.dof > 0 ? c.phi_rad[static_cast<std::size_t>(arm.dof - 1)] : 0.0;
  EndEffectorPose e;
  e.position_m = body_position_m + body_rotation * c.origin_m[static_cast<std::size_t>(arm.dof)];
  e.rotation = body_rotation * rot_y(phi);
  const double down = e.rotation(2, 2);  // -(approach axis . world z), approach = -z_ee
  e.pitch_rad = std::asin(std::clamp(down, -1.0, 1.0));
  return e;
}

namespace {

// Joints nearest to `nominal` (clamped into the limits) whose sum is `total`; returns
// false when the limits cannot reach it (then the sum is as close as they allow).
bool distribute(const ArmParams& arm, double total, const VectorJ& nominal, VectorJ& q) {
  const int n = arm.dof;
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    q[j] = std::clamp(nominal[j], arm.joint_min_rad[i], arm.joint_max_rad[i]);
  }
  constexpr double kTolRad = 1e-12;
  for (int pass = 0; pass <= n; ++pass) {
    const double residual = total - q.sum();
    if (std::fabs(residual) <= kTolRad) return true;
    int free_count = 0;
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const bool room = residual > 0.0 ? q[j] < arm.joint_max_rad[i] : q[j] > arm.joint_min_rad[i];
      if (room) ++free_count;
    }
    if (free_count == 0) return false;
    const double share = residual / static_cast<double>(free_count);
    for (int j = 0; j < n; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const bool room = residual > 0.0 ? q[j] < arm.joint_max_rad[i] : q[j] > arm.joint_min_rad[i];
      if (room) q[j] = std::clamp(q[j] + share, arm.joint_min_rad[i], arm.joint_max_rad[i]);
    }
  }
  return std::fabs(total - q.sum()) <= 1e-9;
}

}  // namespace

IkSolution inverse_kinematics(const ArmParams& arm, const EndEffectorTarget& target,
                              double roll_rad, double pitch_rad,
                              const VectorJ& nominal_joints_rad) {
  IkSolution s;
  s.yaw_rad = target.yaw_rad;
  s.joints_rad.resize(arm.dof);
  const Eigen::Matrix3d r_body = rotation_from_euler(roll_rad, pitch_rad, target.yaw_rad);

  if (arm.dof > 0) {
    // sin(theta_o) = -e_z . (R_b rot_y(phi) [0, 0, -1]) = A cos(phi) + B sin(phi).
    const double a = std::cos(pitch_rad) * std::cos(roll_rad);
    const double b = -std::sin(pitch_rad);
    const double amplitude = std::hypot(a, b);
    const double nominal_sum = nominal_joints_rad.head(arm.dof).sum();
    double phi = nominal_sum;
    constexpr double kSingularAmplitude = 1e-6;  // body z within 1e-6 rad of horizontal
    if (amplitude < kSingularAmplitude) {
      s.status = IkStatus::kOrientationUnreachable;
    } else {
      double ratio = std::sin(target.pitch_rad) / amplitude;
      if (std::fabs(ratio) > 1.0) {
        // A tilted arm plane cannot bring the tip that far from the horizon; take the
        // nearest and report it when it is more than a small angle short.
        constexpr double kShortfallTolRad = 0.02;
        const double shortfall = std::asin(std::fmin(1.0, std::fabs(std::sin(target.pitch_rad)))) -
                                 std::asin(std::fmin(1.0, amplitude));
        if (shortfall > kShortfallTolRad) s.status = IkStatus::kOrientationUnreachable;
        ratio = std::clamp(ratio, -1.0, 1.0);
      }
      const double delta = std::atan2(b, a);
      const double spread = std::acos(ratio);
      // Two branches (the tip forward or folded back): take the one nearest the nominal.
      const double p1 = nominal_sum + wrap_pi(delta - spread - nominal_sum);
      const double p2 = nominal_sum + wrap_pi(delta + spread - nominal_sum);
      phi = std::fabs(p1 - nominal_sum) <= std::fabs(p2 - nominal_sum) ? p1 : p2;
    }
    if (!distribute(arm, phi, nominal_joints_rad, s.joints_rad) && s.status == IkStatus::kOk) {
      s.status = IkStatus::kJointLimit;
    }
  }
  const ArmChain c = arm_chain(arm, s.joints_rad);
  s.body_position_m = target.position_m - r_body * c.origin_m[static_cast<std::size_t>(arm.dof)];
  return s;
}

}  // namespace coflow::agent
