#include "coflow/agent/carry_forward.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::agent {

Eigen::Vector3d carry_forward(const Eigen::Vector3d& position_m,
                              const Eigen::Vector3d& velocity_mps, double age_s, double max_age_s) {
  if (!std::isfinite(age_s) || !velocity_mps.allFinite() || !(age_s > 0.0)) return position_m;
  return position_m + std::min(age_s, std::max(0.0, max_age_s)) * velocity_mps;
}

double pose_age_s(std::uint64_t exposure_ns, std::uint64_t published_ns, std::int64_t heard_ns,
                  std::int64_t now_ns) {
  const double latency_ns = static_cast<double>(published_ns) - static_cast<double>(exposure_ns);
  return 1e-9 * (latency_ns + static_cast<double>(now_ns - heard_ns));
}

double EstimatorClock::step(std::uint64_t sample_ns, std::int64_t heard_ns, std::int64_t now_ns,
                            double first_dt_s, double max_dt_s) {
  const std::int64_t est_ns = static_cast<std::int64_t>(sample_ns) + (now_ns - heard_ns);
  const std::int64_t last_ns = last_ns_;
  last_ns_ = est_ns;
  if (last_ns < 0) return first_dt_s;
  return std::clamp(1e-9 * static_cast<double>(est_ns - last_ns), 0.0, std::max(0.0, max_dt_s));
}

}  // namespace coflow::agent
