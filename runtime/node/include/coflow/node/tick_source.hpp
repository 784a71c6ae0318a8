#pragma once
// The other side of the tick protocol (ticks.hpp): the process that owns time. The
// simulator and the lockstep test node both drive their runs with it.
//
//   discovery barrier   wait until every expected reader and writer is matched;
//   tick k              wall: wait for its absolute deadline; lockstep: at once;
//   publish tick k      the clock sample (after the process wrote tick k's inputs);
//   collect answers     lockstep: every expected id's command of tick k, each accepted one
//                       handed to the process; wall: whatever commands are there;
//   finish              a last tick marked finished, acknowledged by every reader.
//
// Which of those a tick does is picked once, in the constructor, from the run layout (a
// lockstep or a wall-clock timing object, tick_source.cpp): no tick asks.
//
// One timeout policy and one peer-loss detector: a lockstep tick ends the run when an
// expected writer's liveliness has been lost for run.peer_loss_s (a killed process; a
// live one waiting for a tick keeps asserting it) or when its answer has not come within
// run.lockstep_timeout_s.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/lockstep.hpp"
#include "coflow/runtime/loop_timing.hpp"

namespace coflow::node {

using ClockTopic = decltype(dds::kClockTopic);
using CommandTopic = decltype(dds::kCommandTopic);

enum class Collected { kComplete, kStopped, kPeerLost, kTimedOut };

struct SourceSettings {
  std::vector<std::uint32_t> ids;    // who answers every tick (agent ids)
  double tick_s{0.005};              // [s] tick period
  double timeout_s{5.0};             // [s] wall time a lockstep tick may wait for its answers
  double peer_loss_s{2.0};           // [s] an answerer's liveliness lost this long: it is gone
  double discovery_timeout_s{30.0};  // [s]
  // Wall clock: after publishing tick k, wait up to this long for every id's command computed
  // from tick k's onboard state (ActuatorCommand.onboard_step), then go on with what is there.
  // 0: take what is there at once. A command that misses it is the next tick's.
  double answer_window_s{0.0};
  // Wall clock: how far behind its deadlines (a stall of this process or of the machine) the
  // ticks may fall and all still run, back to back, so that the ticks' time keeps up with the
  // wall's; further behind they are dropped (runtime::LoopSchedule). 0: always drop.
  double catch_up_s{0.0};
  // Wall clock: the clock sample goes out once in this long, not every tick (nobody waits
  // for it there: it says the run goes on, and its last sample that the run is over).
  double wall_clock_period_s{0.1};
};

class TickSource {
 public:
  TickSource(NodeContext& ctx, SourceSettings settings);
  ~TickSource();
  // Not copied: its timing object refers to it.
  TickSource(const TickSource&) = delete;
  TickSource& operator=(const TickSource&) = delete;

  // Waits until every answerer's command writer and clock reader is matched and `ready()`
  // (the process's own conditions) holds. False on time-out (logged) or stop.
  bool wait_discovery(int clock_readers, const std::function<bool()>& ready,
                      const std::function<std::string()>& describe);
  // Wall clock: sleeps until tick k's deadline (data arriving or a stop wakes it early, and
  // it waits again). Lockstep: returns at once.
  void wait_for_tick();
  // Publishes tick `tick.step()` (lockstep flag, dt and time are the caller's); on the wall
  // clock only every wall_clock_period_s.
  void publish(const msg::Clock& tick);
  // Lockstep: every expected id's command of tick k; wall: the commands there now, or (with
  // an answer window) once every id answered tick k's state or the window ended. Each
  // accepted command goes to `on_command` (stale, duplicate and unknown ones do not).
  // `stream` (optional) is called every 100 ms while tick k waits: a process that also speaks
  // a best-effort protocol of someone else's (PX4's, which streams its topics) repeats tick
  // k's samples there, since one sent before a reader matched is lost. coflow's own lockstep
  // inputs are durable and never repeated.
  Collected collect(std::uint64_t k,
                    const std::function<void(const msg::ActuatorCommand&)>& on_command,
                    const std::function<void()>& stream = {});
  // Wall clock: the tick's work is done (loop timing statistics).
  void tick_done();
  // The last tick, marked finished; waits (bounded) until every reader acknowledged it.
  void finish(std::uint64_t k, std::uint64_t t_ns);

  // Who did not answer, after kPeerLost or kTimedOut ("1 3").
  std::string missing() const;
  const char* why(Collected c) const;
  std::uint64_t timeouts() const { return timeouts_; }
  std::uint64_t peers_lost() const { return peers_lost_; }
  std::uint64_t deadline_misses() const;
  std::uint64_t dropped_invalid() const;
  std::uint64_t unknown_ids() const { return barrier_.unknown(); }
  std::uint64_t stale_answers() const { return barrier_.stale(); }
  std::int64_t wall_start_ns() const { return wall_start_ns_; }
  // Wall clock, the current tick: when it started (CLOCK_MONOTONIC) and how long after its
  // deadline; and how many ticks old the state is that answerer i's command in force
  // answered (ActuatorCommand.onboard_step; 0: tick k's own; -1: no answer yet).
  std::int64_t tick_started_ns() const { return schedule_.started_ns(); }
  std::int64_t tick_lateness_ns() const { return schedule_.lateness_ns(); }
  std::int64_t answer_age(std::size_t i, std::uint64_t k) const;
  const runtime::LoopStats& loop_stats() const { return schedule_.stats(); }
  // Wall ticks whose answer window closed with every id's answer to it, or ran out.
  std::uint64_t answered_in_window() const { return answered_in_window_; }
  std::uint64_t window_expired() const { return window_expired_; }
  int clock_readers() const { return clock_w_.matched(); }

 private:
  NodeContext& ctx_;
  SourceSettings s_;
  dds::Writer<ClockTopic> clock_w_;
  // One per answerer (the command topic is per agent: topics.hpp), element i for ids[i].
  std::vector<std::unique_ptr<dds::Reader<CommandTopic>>> command_r_;
  // Takes the next command of any answerer; false when none is pending.
  bool take_command(msg::ActuatorCommand& out);
  int commands_matched() const;  // answerers whose command writer is matched
  int commands_alive() const;    // answerers whose command writer is alive
  std::uint64_t liveliness_lost() const;
  runtime::LockstepBarrier barrier_;
  runtime::WallClock wall_;
  std::int64_t wall_start_ns_;
  runtime::LoopSchedule schedule_;
  msg::ActuatorCommand cmd_;
  std::uint64_t timeouts_{0};
  std::uint64_t peers_lost_{0};
  std::vector<char> answered_;               // wall: id index answered this tick's state
  std::vector<std::int64_t> answered_step_;  // wall: onboard_step of each id's last command
  std::uint64_t answered_in_window_{0};
  std::uint64_t window_expired_{0};
  runtime::LoopSchedule make_schedule(std::int64_t start_ns) const;
  void wait_for_deadline();
  Collected collect_lockstep(std::uint64_t k,
                             const std::function<void(const msg::ActuatorCommand&)>& on_command,
                             const std::function<void()>& stream);
  Collected collect_wall(std::uint64_t k,
                         const std::function<void(const msg::ActuatorCommand&)>& on_command);
  // The clock's part (tick_source.cpp): LockstepTiming or WallTiming, from ctx.layout().
  class Timing;
  class LockstepTiming;
  class WallTiming;
  std::unique_ptr<Timing> timing_;  // last: it refers to the members above
  std::unique_ptr<Timing> make_timing(const NodeContext& ctx);
};

}  // namespace coflow::node
