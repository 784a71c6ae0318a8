#include "coflow/vehicle/mixer.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace coflow::vehicle {

Mixer::Mixer(const RotorParams& rotors) : rotors_(rotors) {
  const int k = rotors_.count;
  a_.resize(4, k);
  for (int i = 0; i < k; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const double x = rotors_.arm_m * std::cos(rotors_.angle_rad[s]);
    const double y = rotors_.arm_m * std::sin(rotors_.angle_rad[s]);
    a_(0, i) = 1.0;
    a_(1, i) = y;
    a_(2, i) = -x;
    a_(3, i) = -rotors_.spin[s] * rotors_.k_m / rotors_.k_f;
  }
  const Eigen::Matrix4d gram = a_ * a_.transpose();
  a_pinv_ = a_.transpose() * gram.inverse();
}

namespace {

// Largest s in [0, 1] with lo <= base + s * dir <= hi for every motor (base must fit).
double max_fraction(const VectorR& base, const VectorR& dir, double lo, double hi) {
  double s = 1.0;
  for (int i = 0; i < base.size(); ++i) {
    if (dir[i] > 0.0) s = std::min(s, (hi - base[i]) / dir[i]);
    if (dir[i] < 0.0) s = std::min(s, (lo - base[i]) / dir[i]);
  }
  return std::max(0.0, s);
}

}  // namespace

MixerOutput Mixer::mix(double thrust_n, const Eigen::Vector3d& moment_body_nm) const {
  const double lo = rotors_.thrust_min_n();
  const double hi = rotors_.thrust_max_n();
  const int k = rotors_.count;
  const VectorR collective = a_pinv_.col(0);  // rotor thrusts per newton of total thrust
  const VectorR h_rp = a_pinv_.col(1) * moment_body_nm.x() + a_pinv_.col(2) * moment_body_nm.y();
  const VectorR h_yaw = a_pinv_.col(3) * moment_body_nm.z();
  const VectorR h_free = collective * thrust_n + h_rp + h_yaw;

  MixerOutput out;
  constexpr double kTolN = 1e-9;  // round-off allowance on the limits
  for (int i = 0; i < k; ++i)
    if (h_free[i] < lo - kTolN || h_free[i] > hi + kTolN) out.saturation_flags |= (1u << i);

  VectorR h = h_free;
  if (out.saturation_flags != 0) {
    VectorR base = collective * thrust_n + h_rp;
    const bool base_fits = base.minCoeff() >= lo - kTolN && base.maxCoeff() <= hi + kTolN;
    if (!base_fits) {
      // Collective shift c keeping lo <= h_rp + c * collective <= hi.
      double rp_scale = 1.0;
      const double spread = h_rp.maxCoeff() - h_rp.minCoeff();
      if (spread > hi - lo) rp_scale = (hi - lo) / spread;
      const VectorR rp = rp_scale * h_rp;
      double c_lo = -std::numeric_limits<double>::infinity();
      double c_hi = std::numeric_limits<double>::infinity();
      for (int i = 0; i < k; ++i) {
        c_lo = std::max(c_lo, (lo - rp[i]) / collective[i]);
        c_hi = std::min(c_hi, (hi - rp[i]) / collective[i]);
      }
      const double c = std::clamp(thrust_n, c_lo, std::max(c_lo, c_hi));
      out.roll_pitch_scale = rp_scale;
      out.thrust_change_n = c - thrust_n;
      base = collective * c + rp;
    }
    out.yaw_scale = max_fraction(base, h_yaw, lo, hi);
    h = base + out.yaw_scale * h_yaw;
  }
  out.thrust_n.resize(k);
  out.rotor_speed_rad_s.resize(k);
  for (int i = 0; i < k; ++i) {
    const double hk = std::clamp(h[i], lo, hi);
    out.thrust_n[i] = hk;
    out.rotor_speed_rad_s[i] =
        std::clamp(std::sqrt(hk / rotors_.k_f), rotors_.omega_min_rad_s, rotors_.omega_max_rad_s);
  }
  out.achieved = a_ * out.thrust_n;
  return out;
}

Eigen::Vector4d Mixer::wrench_from_speeds(const VectorR& omega_rad_s) const {
  const VectorR h = rotors_.k_f * omega_rad_s.array().square().matrix();
  return a_ * h;
}

}  // namespace coflow::vehicle
