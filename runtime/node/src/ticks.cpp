#include "coflow/node/ticks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/clock.hpp"

namespace coflow::node {

namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;
using ClockReader = dds::Reader<decltype(dds::kClockTopic)>;

// Well within the shortest manual-liveliness lease (10 periods of the 5 ms agent topics).
// An answer's writes assert liveliness already: keep_alive() only after this long without
// one (each assertion is a heartbeat to every matched reader: asserting every 10 ms from
// every waiting agent of a team of 11 made 24 000 datagrams a second and slowed the run
// twentyfold).
constexpr auto kKeepAlivePeriod = 15ms;
// A lockstep tick that waits this long is said in the log (with what it waits for).
constexpr auto kSlowTick = 250ms;
// Wall clock: a cycle's dt is the time since the previous answer, at most this many periods
// (a stalled process resumes with a bounded step, not with the whole gap).
constexpr double kMaxWallDtPeriods = 4.0;

// Lockstep: one answer per tick of the simulator's clock.
class LockstepDriver {
 public:
  LockstepDriver(NodeContext& ctx, TickSteps& steps)
      : ctx_(ctx), steps_(steps), clock_r_(ctx.participant(), dds::kClockTopic, &ctx.waiter()) {}

  FollowStats run() {
    dds::Waiter& w = ctx_.waiter();
    while (!ctx_.stop_requested()) {
      const auto seen = w.generation();
      if (!clock_r_.take(tick_)) {
        if (clock_gone()) {
          stats_.end = "clock lost";
          spdlog::error("the simulator's clock writer is gone: ending");
          break;
        }
        keep_alive();
        w.wait_for(seen, kKeepAlivePeriod);
        if (last_answered_ >= 0 && !said_slow_ && SteadyClock::now() - answered_at_ >= kSlowTick) {
          said_slow_ = true;
          spdlog::info("no tick after {} for {} ms", last_answered_,
                       std::chrono::duration_cast<std::chrono::milliseconds>(kSlowTick).count());
        }
        continue;
      }
      said_slow_ = false;
      if (tick_.finished()) {
        stats_.end = "finished";
        break;
      }
      // A tick answered already (delivered again with the writer's history): nothing to do.
      if (static_cast<std::int64_t>(tick_.step()) <= last_answered_) continue;
      const double dt_s = tick_.dt_s() > 0.0 ? tick_.dt_s() : 1.0 / ctx_.run().control_rate_hz;
      steps_.take_tick(tick_);
      serve(Tick{tick_.step(), static_cast<std::int64_t>(tick_.sample_time_ns()), dt_s,
                 tick_.obstacles_known()});
    }
    return stats_;
  }

 private:
  // Waits (bounded) for tick k's inputs, then answers it.
  void serve(const Tick& t) {
    dds::Waiter& w = ctx_.waiter();
    const auto until =
        SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                 std::chrono::duration<double>(ctx_.run().lockstep_timeout_s));
    steps_.take_inputs(t.now_ns);
    const auto slow_at = SteadyClock::now() + kSlowTick;
    bool said_slow = false;
    while (!steps_.inputs_complete(t) && !ctx_.stop_requested()) {
      const auto seen = w.generation();
      steps_.take_inputs(t.now_ns);
      if (steps_.inputs_complete(t)) break;
      keep_alive();
      if (!said_slow && SteadyClock::now() >= slow_at) {
        said_slow = true;  // once a tick: a diagnosis, not a flood
        spdlog::info("tick {}: still waiting after {} ms for {}", t.step,
                     std::chrono::duration_cast<std::chrono::milliseconds>(kSlowTick).count(),
                     steps_.missing_inputs(t));
      }
      if (!w.wait_until(seen, std::min(until, SteadyClock::now() + kKeepAlivePeriod)) &&
          SteadyClock::now() >= until) {
        ++stats_.input_timeouts;
        spdlog::warn("tick {}: inputs incomplete after {} s ({}); answering with what is here",
                     t.step, ctx_.run().lockstep_timeout_s, steps_.missing_inputs(t));
        break;
      }
    }
    if (ctx_.stop_requested()) return;
    if (steps_.answer(t)) {
      answered_at_ = alive_at_ = SteadyClock::now();
      last_answered_ = static_cast<std::int64_t>(t.step);
      ++stats_.answered;
    }
  }
  void keep_alive() {
    const auto now = SteadyClock::now();
    if (now - alive_at_ < kKeepAlivePeriod) return;
    steps_.keep_alive();
    alive_at_ = now;
  }
  // The simulator was matched and is no more (killed, or its participant's lease ran out).
  bool clock_gone() {
    if (clock_r_.matched() > 0) matched_once_ = true;
    return matched_once_ && clock_r_.matched() == 0;
  }

  NodeContext& ctx_;
  TickSteps& steps_;
  ClockReader clock_r_;
  msg::Clock tick_;
  std::int64_t last_answered_{-1};
  SteadyClock::time_point answered_at_{};
  SteadyClock::time_point
      alive_at_{};  // the last liveliness assertion (an answer's writes, or keep_alive)
  bool said_slow_{false};
  bool matched_once_{false};
  FollowStats stats_;
};

// Wall clock: our own period on CLOCK_MONOTONIC, phase-locked to early cycles.
class WallDriver {
 public:
  WallDriver(NodeContext& ctx, TickSteps& steps)
      : ctx_(ctx),
        steps_(steps),
        clock_r_(ctx.participant(), dds::kClockTopic, &ctx.waiter()),
        period_ns_(static_cast<std::int64_t>(std::llround(1e9 / ctx.run().control_rate_hz))) {}

  FollowStats run() {
    dds::Waiter& w = ctx_.waiter();
    const double dt_s = 1.0 / ctx_.run().control_rate_hz;
    std::int64_t next_ns = wall_.now_ns();
    std::uint64_t step = 0;
    while (!ctx_.stop_requested()) {
      const auto seen = w.generation();
      // The simulator's clock says when a run is over; on hardware there is none.
      bool finished = false;
      while (clock_r_.take(tick_)) finished = finished || tick_.finished();
      if (finished) {
        stats_.end = "finished";
        break;
      }
      const std::int64_t now_ns = wall_.now_ns();
      steps_.take_inputs(now_ns);
      const bool early = steps_.due_early();
      if (!early && now_ns < next_ns) {
        w.wait_until(seen, runtime::WallClock::to_steady(next_ns));
        continue;
      }
      if (!early && now_ns >= next_ns + period_ns_) ++stats_.overruns;
      early ? ++stats_.early_cycles : ++stats_.timer_cycles;
      // The time since the previous answer, not the nominal period: early and timer cycles
      // are not evenly spaced, and what a process integrates over a cycle (an agent's
      // failsafe braking) must see the time that passed. (An agent steps its core by its
      // estimator's clock instead: agent_node.cpp, core_dt_s.)
      const double elapsed_s = answered_ns_ < 0
                                   ? dt_s
                                   : std::clamp(1e-9 * static_cast<double>(now_ns - answered_ns_),
                                                0.0, kMaxWallDtPeriods * dt_s);
      if (steps_.answer(Tick{step, now_ns, elapsed_s, 0})) {
        ++step;
        ++stats_.answered;
        answered_ns_ = now_ns;
      }
      // An early cycle restarts the period from itself, half a period long: the timer stands
      // in only when the stream that drives the loop misses a sample (at exactly one period
      // it raced that stream's next sample, and won a tenth of the time with the state
      // before it). A late timer cycle never bursts.
      next_ns = early ? now_ns + period_ns_ + period_ns_ / 2
                      : std::max(next_ns + period_ns_, now_ns + period_ns_ / 2);
    }
    return stats_;
  }

 private:
  NodeContext& ctx_;
  TickSteps& steps_;
  ClockReader clock_r_;
  msg::Clock tick_;
  runtime::WallClock wall_;
  std::int64_t period_ns_;
  std::int64_t answered_ns_{-1};  // CLOCK_MONOTONIC of the previous answer
  FollowStats stats_;
};

}  // namespace

void FollowStats::to_json(nlohmann::json& j) const {
  j["ticks"] = answered;
  j["input_timeouts"] = input_timeouts;
  j["end"] = end;
  if (early_cycles + timer_cycles > 0) {
    j["loop"] = {
        {"early_cycles", early_cycles}, {"timer_cycles", timer_cycles}, {"overruns", overruns}};
  }
}

FollowStats follow_ticks(NodeContext& ctx, TickSteps& steps) {
  if (ctx.lockstep()) return LockstepDriver(ctx, steps).run();
  return WallDriver(ctx, steps).run();
}

}  // namespace coflow::node
