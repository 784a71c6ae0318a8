#include "coflow/runtime/clock.hpp"

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

namespace coflow::runtime {

ClockMode parse_clock_mode(const std::string& s) {
  if (s == "wall") return ClockMode::kWall;
  if (s == "lockstep") return ClockMode::kLockstep;
  throw std::invalid_argument("clock must be wall or lockstep, not '" + s + "'");
}

const char* to_string(ClockMode m) { return m == ClockMode::kWall ? "wall" : "lockstep"; }

namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// A test's offset and drift of this process's clock (clock.hpp), read once.
struct Skew {
  std::int64_t offset_ns{0};
  double drift{0.0};         // fraction: 1e-6 per ppm
  std::int64_t epoch_ns{0};  // the monotonic instant the drift counts from
  Skew() {
    // NOLINTNEXTLINE(cert-err34-c): a test's skew hook; what does not parse reads as 0
    if (const char* o = std::getenv("COFLOW_CLOCK_OFFSET_NS")) offset_ns = std::atoll(o);
    // NOLINTNEXTLINE(cert-err34-c): as above
    if (const char* d = std::getenv("COFLOW_CLOCK_DRIFT_PPM")) drift = 1e-6 * std::atof(d);
    epoch_ns = monotonic_ns();
  }
  std::int64_t apply(std::int64_t mono_ns) const {
    if (drift == 0.0) return mono_ns + offset_ns;
    return mono_ns + offset_ns + std::llround(drift * static_cast<double>(mono_ns - epoch_ns));
  }
  std::int64_t invert(std::int64_t wall_ns) const {
    if (drift == 0.0) return wall_ns - offset_ns;
    return epoch_ns +
           std::llround(static_cast<double>(wall_ns - offset_ns - epoch_ns) / (1.0 + drift));
  }
};

const Skew& skew() {
  static const Skew kSkew;
  return kSkew;
}

}  // namespace

std::int64_t WallClock::now_ns() const { return skew().apply(monotonic_ns()); }

std::chrono::steady_clock::time_point WallClock::to_steady(std::int64_t wall_ns) {
  // CLOCK_MONOTONIC is steady_clock on Linux.
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(skew().invert(wall_ns)));
}

bool SimClock::set(std::int64_t t_ns) {
  std::int64_t cur = now_ns_.load(std::memory_order_relaxed);
  while (t_ns >= cur) {
    if (now_ns_.compare_exchange_weak(cur, t_ns, std::memory_order_release)) return true;
  }
  return false;
}

}  // namespace coflow::runtime
