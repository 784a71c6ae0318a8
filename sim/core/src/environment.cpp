#include "coflow/sim/environment.hpp"

#include <cmath>

namespace coflow::sim {

Wind::Wind(const WindConfig& c, double step_s, std::uint64_t seed) : mean_(c.mean_mps), rng_(seed) {
  gusty_ = c.gust_std_mps > 0.0 && c.gust_time_constant_s > 0.0;
  if (gusty_) {
    decay_ = std::exp(-step_s / c.gust_time_constant_s);
    kick_std_ = c.gust_std_mps * std::sqrt(1.0 - decay_ * decay_);
    // Start in the stationary distribution so that statistics do not depend on t.
    for (int a = 0; a < 3; ++a) gust_[a] = c.gust_std_mps * normal_(rng_);
  }
}

void Wind::step() {
  if (!gusty_) return;
  for (int a = 0; a < 3; ++a) gust_[a] = decay_ * gust_[a] + kick_std_ * normal_(rng_);
}

double downwash_thrust_factor(const DownwashConfig& c, double wake_radius_m, double tan_spread,
                              const Eigen::Vector3d& above, const Eigen::Vector3d& below) {
  const double dz = above.z() - below.z();
  if (!c.enabled || dz <= 0.0) return 1.0;
  const double r_w = wake_radius_m + dz * tan_spread;
  const double rho2 = (above.head<2>() - below.head<2>()).squaredNorm();
  if (rho2 >= r_w * r_w) return 1.0;
  const double shape = 1.0 - std::sqrt(rho2) / r_w;
  return 1.0 - c.max_thrust_loss * shape * shape * std::exp(-dz / c.decay_length_m);
}

double downwash_thrust_factor(const DownwashConfig& c, double wake_radius_m,
                              const Eigen::Vector3d& above, const Eigen::Vector3d& below) {
  return downwash_thrust_factor(c, wake_radius_m, std::tan(c.spread_rad), above, below);
}

}  // namespace coflow::sim
