#pragma once
// Motion capture emulated from the truth: frames at a fixed rate, Gaussian position and
// rotation noise, latency (+ jitter), whole frames dropped and single bodies occluded,
// all from one seeded RNG stream. Frames in flight wait in a ring buffer sized at
// construction; poll() hands out those whose release time has come, in order.

#include <random>
#include <vector>

#include "coflow/sim/sim_config.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

class MocapEmulator {
 public:
  MocapEmulator(const MocapConfig& c, int agent_count, std::uint64_t seed);

  // Called after every integration step with the sim time and the truth; takes an
  // exposure when one is due (the first step at or after k / rate_hz).
  void on_step(std::int64_t time_ns, const SimState& truth);
  // Next frame released at or before now_ns; false when none is ready.
  bool poll(std::int64_t now_ns, MocapFrame& out);

  std::uint64_t frames_exposed() const { return exposed_; }
  std::uint64_t frames_dropped() const { return dropped_; }
  std::uint64_t frames_overwritten() const { return overwritten_; }  // poll() not called in time

 private:
  MocapConfig c_;
  int body_count_;
  std::int64_t period_ns_;
  std::int64_t latency_ns_;
  std::uint64_t next_frame_{0};
  std::int64_t last_release_ns_{0};
  std::vector<MocapFrame> ring_;
  std::size_t head_{0};
  std::size_t size_{0};
  std::array<MocapSample, kMaxAgents + 1> last_valid_;
  std::uint64_t exposed_{0};
  std::uint64_t dropped_{0};
  std::uint64_t overwritten_{0};
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace coflow::sim
