#pragma once
// Small rotation helpers shared by the simulator's source files (not installed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace coflow::sim::detail {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// e_y x a for the planar arm (joint axes are all body +y).
inline Eigen::Vector3d ey_cross(const Eigen::Vector3d& a) { return {a.z(), 0.0, -a.x()}; }

// q <- q * exp(phi / 2) for a body-frame rotation vector phi, renormalized.
inline void integrate_body_rotation(Eigen::Quaterniond& q, const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  Eigen::Quaterniond dq;
  if (angle < 1e-9) {
    // Second-order series of exp: exact to rounding at these angles.
    dq = Eigen::Quaterniond(1.0 - angle * angle / 8.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  } else {
    const double s = std::sin(0.5 * angle) / angle;
    dq = Eigen::Quaterniond(std::cos(0.5 * angle), s * phi.x(), s * phi.y(), s * phi.z());
  }
  q = q * dq;
  q.normalize();
}

// vee of the skew part of a rotation matrix: the SO(3) error used for grasp torques.
inline Eigen::Vector3d vee_skew(const Eigen::Matrix3d& a) {
  return 0.5 * Eigen::Vector3d(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
}

// Rotation about y by theta.
inline Eigen::Matrix3d rot_y(double theta) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

}  // namespace coflow::sim::detail
