#include "coflow/runtime/clock.hpp"

#include <ctime>
#include <stdexcept>

namespace coflow::runtime {

ClockMode parse_clock_mode(const std::string& s) {
  if (s == "wall") return ClockMode::kWall;
  if (s == "lockstep") return ClockMode::kLockstep;
  throw std::invalid_argument("clock must be wall or lockstep, not '" + s + "'");
}

const char* to_string(ClockMode m) { return m == ClockMode::kWall ? "wall" : "lockstep"; }

std::int64_t WallClock::now_ns() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

bool SimClock::set(std::int64_t t_ns) {
  std::int64_t cur = now_ns_.load(std::memory_order_relaxed);
  while (t_ns >= cur) {
    if (now_ns_.compare_exchange_weak(cur, t_ns, std::memory_order_release)) return true;
  }
  return false;
}

}  // namespace coflow::runtime
