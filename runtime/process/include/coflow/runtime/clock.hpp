#pragma once
// The run's clock, chosen at launch: wall (monotonic) or lockstep simulation time
// (set from the simulator's clock topic). Cores never read it; nodes pass times in.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace coflow::runtime {

enum class ClockMode { kWall, kLockstep };

// "wall" or "lockstep"; throws std::invalid_argument otherwise.
ClockMode parse_clock_mode(const std::string& s);
const char* to_string(ClockMode m);

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const = 0;
};

// CLOCK_MONOTONIC: immune to wall-time steps (NTP, GPS). Two computers' monotonic clocks
// differ by their boot times and drift apart: nothing in coflow may compare one computer's
// stamps with another's readings (docs/deployment.md, "Wi-Fi"). So that tests of several
// computers on one machine (which share one CLOCK_MONOTONIC) can prove it, a process reads
// COFLOW_CLOCK_OFFSET_NS (added) and COFLOW_CLOCK_DRIFT_PPM (its clock runs that much fast)
// once; both are 0 when unset.
class WallClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
  // The steady_clock instant (what condition variables and sleeps wait for) at which this
  // clock reads `wall_ns`.
  static std::chrono::steady_clock::time_point to_steady(std::int64_t wall_ns);
};

// Simulation time: advanced only by the simulator's ticks; never goes backwards.
class SimClock final : public Clock {
 public:
  std::int64_t now_ns() const override { return now_ns_.load(std::memory_order_acquire); }
  // Returns false (and keeps the old time) for a tick older than the current one.
  bool set(std::int64_t t_ns);

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

}  // namespace coflow::runtime
