#pragma once
// The run's clock, chosen at launch: wall (monotonic) or lockstep simulation time
// (set from the simulator's clock topic). Cores never read it; nodes pass times in.

#include <atomic>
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

// CLOCK_MONOTONIC: immune to wall-time steps (NTP, GPS).
class WallClock final : public Clock {
 public:
  std::int64_t now_ns() const override;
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
