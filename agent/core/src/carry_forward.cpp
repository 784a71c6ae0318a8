#include "coflow/agent/carry_forward.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::agent {

Eigen::Vector3d carry_forward(const Eigen::Vector3d& position_m,
                              const Eigen::Vector3d& velocity_mps, double age_s, double max_age_s) {
  if (!std::isfinite(age_s) || !velocity_mps.allFinite() || !(age_s > 0.0)) return position_m;
  return position_m + std::min(age_s, std::max(0.0, max_age_s)) * velocity_mps;
}

}  // namespace coflow::agent
