#include "coflow/netem/impairment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coflow::netem {

const char* validate(const LinkImpairment& p) {
  if (!(p.loss >= 0.0 && p.loss < 1.0)) return "loss";
  if (!(std::isfinite(p.loss_burst) && p.loss_burst >= 0.0 && p.loss_burst <= 1e6))
    return "loss_burst";
  if (!(p.delay_ms >= 0.0 && p.delay_ms <= 10'000.0)) return "delay_ms";
  if (!(p.jitter_ms >= 0.0 && p.jitter_ms <= 10'000.0)) return "jitter_ms";
  return nullptr;
}

std::string describe(const LinkImpairment& p) {
  char loss[48], burst[48] = "", delay[64];
  std::snprintf(loss, sizeof loss, "loss %.3g %%", 100.0 * p.loss);
  if (p.loss_burst > 1.0) std::snprintf(burst, sizeof burst, " in bursts of %.3g", p.loss_burst);
  std::snprintf(delay, sizeof delay, ", delay %.3g +- %.3g ms", p.delay_ms, p.jitter_ms);
  return std::string(loss) + burst + delay + (p.reorder ? ", reordering" : ", in order") +
         ", seed " + std::to_string(p.seed);
}

ImpairmentModel::ImpairmentModel(const LinkImpairment& p) : p_(p), rng_(p.seed) {
  if (p_.loss_burst > 1.0 && p_.loss > 0.0) {
    // Stationary loss of the two-state chain: enter / (enter + leave) = loss.
    leave_bad_ = 1.0 / p_.loss_burst;
    enter_bad_ = std::min(1.0, p_.loss * leave_bad_ / (1.0 - p_.loss));
  }
}

bool ImpairmentModel::lose() {
  if (p_.loss <= 0.0) return false;
  if (p_.loss_burst <= 1.0) return unit_(rng_) < p_.loss;
  bad_ = bad_ ? unit_(rng_) >= leave_bad_ : unit_(rng_) < enter_bad_;
  return bad_;
}

std::optional<std::int64_t> ImpairmentModel::admit(std::int64_t arrival_ns) {
  ++stats_.packets;
  if (lose()) {
    ++stats_.dropped;
    return std::nullopt;
  }
  double delay_ms = p_.delay_ms;
  if (p_.jitter_ms > 0.0) delay_ms += p_.jitter_ms * (2.0 * unit_(rng_) - 1.0);
  std::int64_t release_ns = arrival_ns + std::llround(std::max(0.0, delay_ms) * 1e6);
  if (!p_.reorder) release_ns = std::max(release_ns, last_release_ns_);
  if (release_ns < last_release_ns_) ++stats_.reordered;
  last_release_ns_ = std::max(last_release_ns_, release_ns);
  if (release_ns > arrival_ns) ++stats_.delayed;
  stats_.max_delay_ns = std::max(stats_.max_delay_ns, release_ns - arrival_ns);
  return release_ns;
}

}  // namespace coflow::netem
