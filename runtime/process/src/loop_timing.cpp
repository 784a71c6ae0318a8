#include "coflow/runtime/loop_timing.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace coflow::runtime {

LoopSchedule::LoopSchedule(std::int64_t start_ns, std::int64_t period_ns, std::int64_t catch_up_ns)
    : period_ns_(period_ns), catch_up_ns_(catch_up_ns), deadline_ns_(start_ns) {
  if (period_ns <= 0) throw std::invalid_argument("loop period must be > 0");
  if (catch_up_ns < 0) throw std::invalid_argument("loop catch-up must be >= 0");
}

void LoopSchedule::cycle_started(std::int64_t now_ns) {
  started_ns_ = now_ns;
  lateness_ns_ = now_ns - deadline_ns_;
  const double jitter_s = static_cast<double>(std::llabs(lateness_ns_)) * 1e-9;
  stats_.jitter_max_s = std::max(stats_.jitter_max_s, jitter_s);
  jitter_sum_s_ += jitter_s;
  if (last_start_ns_ >= 0) {
    period_sum_s_ += static_cast<double>(now_ns - last_start_ns_) * 1e-9;
  }
  last_start_ns_ = now_ns;
  ++stats_.cycles;
  stats_.jitter_mean_s = jitter_sum_s_ / static_cast<double>(stats_.cycles);
  if (stats_.cycles > 1) {
    stats_.period_mean_s = period_sum_s_ / static_cast<double>(stats_.cycles - 1);
  }
}

void LoopSchedule::cycle_finished(std::int64_t now_ns) {
  stats_.busy_max_s = std::max(stats_.busy_max_s, static_cast<double>(now_ns - started_ns_) * 1e-9);
  deadline_ns_ += period_ns_;
  if (now_ns > deadline_ns_) {
    ++stats_.overruns;
    if (now_ns - deadline_ns_ <= catch_up_ns_) {
      ++stats_.caught_up;
      return;
    }
    const std::int64_t behind = (now_ns - deadline_ns_) / period_ns_;
    stats_.skipped += static_cast<std::uint64_t>(behind + 1);  // D .. D + behind * P
    deadline_ns_ += (behind + 1) * period_ns_;
  }
}

}  // namespace coflow::runtime
