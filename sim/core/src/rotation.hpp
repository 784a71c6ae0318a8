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
  const double a2 = phi.squaredNorm();
  double c = 0.0;
  double s = 0.0;  // sin(|phi| / 2) / |phi|
  if (a2 < 1e-4) {
    // Series of cos(a/2) and sin(a/2)/a to a^4: the first term left out is below
    // a^6 / 46080 < 3e-17 for |phi| < 0.01 rad (10 rad/s at 1 kHz), i.e. exact to rounding.
    c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    s = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
  } else {
    const double angle = std::sqrt(a2);
    c = std::cos(0.5 * angle);
    s = std::sin(0.5 * angle) / angle;
  }
  q = q * Eigen::Quaterniond(c, s * phi.x(), s * phi.y(), s * phi.z());
  q.coeffs() *= 1.0 / std::sqrt(q.coeffs().squaredNorm());  // one division, not four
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
