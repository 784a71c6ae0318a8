#include "coflow/px4/rotor_normalisation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coflow::px4 {

double relative_thrust(double omega_rad_s, const vehicle::RotorParams& r) {
  if (!std::isfinite(omega_rad_s)) return std::numeric_limits<double>::quiet_NaN();
  const double lo2 = r.omega_min_rad_s * r.omega_min_rad_s;
  const double hi2 = r.omega_max_rad_s * r.omega_max_rad_s;
  return std::clamp((omega_rad_s * omega_rad_s - lo2) / (hi2 - lo2), 0.0, 1.0);
}

double omega_from_relative_thrust(double u, const vehicle::RotorParams& r) {
  if (!std::isfinite(u)) return std::numeric_limits<double>::quiet_NaN();
  const double lo2 = r.omega_min_rad_s * r.omega_min_rad_s;
  const double hi2 = r.omega_max_rad_s * r.omega_max_rad_s;
  return std::sqrt(lo2 + std::clamp(u, 0.0, 1.0) * (hi2 - lo2));
}

double thrust_model_factor(const vehicle::RotorParams& r) {
  return (r.omega_max_rad_s - r.omega_min_rad_s) / (r.omega_max_rad_s + r.omega_min_rad_s);
}

}  // namespace coflow::px4
