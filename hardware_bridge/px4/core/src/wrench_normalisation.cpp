#include "coflow/px4/wrench_normalisation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace coflow::px4 {

namespace {

// Entries below this fraction of a column's largest are zero for the non-zero counts (PX4
// uses an absolute 1e-3 in its own units; rotors on an axis give exact zeros up to round-off).
constexpr double kZeroFraction = 1e-6;

int non_zero(const Eigen::VectorXd& col) {
  const double big = col.cwiseAbs().maxCoeff();
  int n = 0;
  for (Eigen::Index i = 0; i < col.size(); ++i) n += std::abs(col[i]) > kZeroFraction * big ? 1 : 0;
  return n;
}

}  // namespace

WrenchNormaliser::WrenchNormaliser(const vehicle::RotorParams& rotors) : rotors_(rotors) {
  const int n = rotors_.count;
  const double dthrust_n = rotors_.thrust_max_n() - rotors_.thrust_min_n();  // per unit u
  const double drag_per_thrust_m = rotors_.k_m / rotors_.k_f;
  b_frd_.resize(4, n);
  vehicle::AllocationMatrix b_newton(4, n);  // the same per newton of rotor thrust
  for (int i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    // Position in FRD: FLU (L cos a, L sin a) -> (L cos a, -L sin a).
    const double px = rotors_.arm_m * std::cos(rotors_.angle_rad[s]);
    const double py = -rotors_.arm_m * std::sin(rotors_.angle_rad[s]);
    // Thrust f = (0, 0, -T): torque p x f = (-py T, px T, 0); a CCW rotor's drag turns the
    // body clockwise seen from above, +z in FRD.
    b_newton(0, i) = -py;
    b_newton(1, i) = px;
    b_newton(2, i) = rotors_.spin[s] * drag_per_thrust_m;
    b_newton(3, i) = -1.0;
  }
  b_frd_ = b_newton * dthrust_n;
  const Eigen::Matrix4d gram = b_frd_ * b_frd_.transpose();
  pinv_ = b_frd_.transpose() * gram.inverse();

  const Eigen::VectorXd roll = pinv_.col(0);
  const Eigen::VectorXd pitch = pinv_.col(1);
  const Eigen::VectorXd yaw = pinv_.col(2);
  const Eigen::VectorXd thrust = pinv_.col(3);
  const double s_roll = std::sqrt(roll.squaredNorm() / (non_zero(roll) / 2.0));
  const double s_pitch = std::sqrt(pitch.squaredNorm() / (non_zero(pitch) / 2.0));
  const double s_rp = std::max(s_roll, s_pitch);
  double thrust_sum = 0.0;
  const double thrust_big = thrust.cwiseAbs().maxCoeff();
  int thrust_n = 0;
  for (Eigen::Index i = 0; i < thrust.size(); ++i) {
    if (std::abs(thrust[i]) > kZeroFraction * thrust_big) {
      thrust_sum += std::abs(thrust[i]);
      ++thrust_n;
    }
  }
  scales_ = Eigen::Vector4d(s_rp, s_rp, yaw.maxCoeff(), thrust_sum / thrust_n);

  const vehicle::VectorR idle = vehicle::VectorR::Constant(n, rotors_.thrust_min_n());
  idle_frd_ = b_newton * idle;
  idle_thrust_n_ = -idle_frd_[3];
}

ThrustTorqueSetpoint WrenchNormaliser::normalise(double thrust_n,
                                                 const Eigen::Vector3d& moment_flu_nm,
                                                 bool* saturated) const {
  // FLU -> FRD: x stays, y and z flip; thrust along +z FLU is -z FRD.
  const Eigen::Vector4d w_frd(moment_flu_nm.x(), -moment_flu_nm.y(), -moment_flu_nm.z(), -thrust_n);
  const Eigen::Vector4d c = scales_.cwiseProduct(w_frd - idle_frd_);
  ThrustTorqueSetpoint sp;
  bool clamped = false;
  auto put = [&clamped](double v) {
    if (!std::isfinite(v)) return std::numeric_limits<float>::quiet_NaN();
    if (v > 1.0 || v < -1.0) clamped = true;
    return static_cast<float>(std::clamp(v, -1.0, 1.0));
  };
  sp.torque_frd = {put(c[0]), put(c[1]), put(c[2])};
  sp.thrust_frd = {0.0F, 0.0F, put(c[3])};
  if (saturated != nullptr) *saturated = clamped;
  return sp;
}

vehicle::VectorR WrenchNormaliser::relative_thrusts(const ThrustTorqueSetpoint& sp) const {
  const Eigen::Vector4d c =
      Eigen::Vector4f(sp.torque_frd[0], sp.torque_frd[1], sp.torque_frd[2], sp.thrust_frd[2])
          .cast<double>();
  vehicle::VectorR u = pinv_ * c.cwiseQuotient(scales_);
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = std::clamp(u[i], 0.0, 1.0);
  return u;
}

Eigen::Vector4d WrenchNormaliser::physical_wrench(const ThrustTorqueSetpoint& sp) const {
  const Eigen::Vector4d c =
      Eigen::Vector4f(sp.torque_frd[0], sp.torque_frd[1], sp.torque_frd[2], sp.thrust_frd[2])
          .cast<double>();
  const Eigen::Vector4d w_frd = c.cwiseQuotient(scales_) + idle_frd_;
  return {-w_frd[3], w_frd[0], -w_frd[1], -w_frd[2]};
}

}  // namespace coflow::px4
