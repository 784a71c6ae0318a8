#pragma once
// Wind (mean + seeded Ornstein-Uhlenbeck gusts) and rotor downwash between agents.

#include <random>

#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

class Wind {
 public:
  Wind(const WindConfig& c, double step_s, std::uint64_t seed);
  // Advances the gust process by one integration step (exact OU discretisation).
  void step();
  Eigen::Vector3d velocity_mps() const { return mean_ + gust_; }  // [m/s; world]

 private:
  Eigen::Vector3d mean_;
  Eigen::Vector3d gust_{Eigen::Vector3d::Zero()};
  double decay_{0.0};
  double kick_std_{0.0};
  bool gusty_{false};
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Fraction of its thrust that an agent at `below` keeps when another agent's rotors are at
// `above` (1 = no loss). Loss = max_loss (1 - rho / r_w)^2 exp(-dz / decay) for dz > 0 and
// rho < r_w(dz) = wake_radius + dz tan(spread), with rho the horizontal distance.
double downwash_thrust_factor(const DownwashConfig& c, double wake_radius_m,
                              const Eigen::Vector3d& above, const Eigen::Vector3d& below);
// Same, with tan(spread_rad) computed once by the caller (hot path).
double downwash_thrust_factor(const DownwashConfig& c, double wake_radius_m, double tan_spread,
                              const Eigen::Vector3d& above, const Eigen::Vector3d& below);

}  // namespace coflow::sim
