#pragma once
// The run's clock as a replay keeps pace with it, picked once from the run layout
// (run_layout.hpp), so that the bridge's replay loop is the same on either clock:
//   TickTime (lockstep): the simulator's ticks' time (0 before the first); the replay starts
//     at run time 0 at once, and the next tick wakes the loop.
//   WallTime (wall clock): CLOCK_MONOTONIC; the replay waits up to 2 s for the simulator's
//     clock (without one, a rehearsal on hardware, it starts then), starts at the first tick
//     seen (or now), and the loop sleeps until its next frame is due.
#include <cstdint>
#include <memory>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"

namespace coflow::mocap {

using ClockReader = dds::Reader<decltype(dds::kClockTopic)>;

class ReplayClock {
 public:
  virtual ~ReplayClock() = default;
  // Before the replay: until the simulator's clock writer `r` matched, while that is worth it.
  virtual void await_simulator(node::NodeContext& ctx, const ClockReader& r) const = 0;
  // [ns] the run's time now; `tick`: the newest tick, if `have_tick`.
  virtual std::int64_t now_ns(bool have_tick, const msg::Clock& tick) const = 0;
  // [ns] the run time the replay starts at; `first_tick_wall_ns`: when the first tick came
  // (CLOCK_MONOTONIC), if `have_tick`.
  virtual std::int64_t start_ns(bool have_tick, std::int64_t first_tick_wall_ns) const = 0;
  // Sleeps until new data (generation `seen`), or `due_ns` of a frame `pending` to publish.
  virtual void wait(dds::Waiter& w, std::uint64_t seen, bool pending,
                    std::int64_t due_ns) const = 0;
};

std::unique_ptr<ReplayClock> make_replay_clock(const node::NodeContext& ctx);

}  // namespace coflow::mocap
