#include "coflow/px4/frames.hpp"

#include <cmath>

namespace coflow::px4 {

namespace {

Eigen::Quaterniond canonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // q and -q are one rotation; pick w >= 0
  return q;
}

}  // namespace

const Eigen::Matrix3d& r_ned_enu() {
  static const Eigen::Matrix3d kR = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return kR;
}

const Eigen::Matrix3d& r_frd_flu() {
  static const Eigen::Matrix3d kR = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return kR;
}

const Eigen::Quaterniond& q_ned_enu() {
  // 180 deg about (1, 1, 0)/sqrt(2): w = cos(90 deg) = 0, vector = sin(90 deg) * axis.
  static const Eigen::Quaterniond kQ(0.0, M_SQRT1_2, M_SQRT1_2, 0.0);
  return kQ;
}

const Eigen::Quaterniond& q_frd_flu() {
  static const Eigen::Quaterniond kQ(0.0, 1.0, 0.0, 0.0);  // 180 deg about x
  return kQ;
}

Eigen::Quaterniond q_ned_frd_from_enu_flu(const Eigen::Quaterniond& q_enu_flu) {
  // q_flu_frd is q_frd_flu's inverse; a half turn is its own inverse up to sign.
  return canonical(q_ned_enu() * q_enu_flu * q_frd_flu().conjugate());
}

Eigen::Quaterniond q_enu_flu_from_ned_frd(const Eigen::Quaterniond& q_ned_frd) {
  return canonical(q_ned_enu().conjugate() * q_ned_frd * q_frd_flu());
}

}  // namespace coflow::px4
