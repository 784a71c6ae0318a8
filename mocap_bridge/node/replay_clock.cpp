#include "coflow/mocap/node/replay_clock.hpp"

#include <chrono>

#include "coflow/runtime/clock.hpp"

namespace coflow::mocap {

namespace {

class TickTime final : public ReplayClock {
 public:
  void await_simulator(node::NodeContext& /*ctx*/, const ClockReader& /*r*/) const override {}
  std::int64_t now_ns(bool have_tick, const msg::Clock& tick) const override {
    return have_tick ? static_cast<std::int64_t>(tick.sample_time_ns()) : 0;
  }
  std::int64_t start_ns(bool /*have_tick*/, std::int64_t /*first_tick_wall_ns*/) const override {
    return 0;
  }
  void wait(dds::Waiter& w, std::uint64_t seen, bool /*pending*/,
            std::int64_t /*due_ns*/) const override {
    w.wait_for(seen, std::chrono::milliseconds(100));  // the next tick wakes us
  }
};

class WallTime final : public ReplayClock {
 public:
  void await_simulator(node::NodeContext& ctx, const ClockReader& r) const override {
    dds::Waiter& w = ctx.waiter();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (r.matched() == 0 && !ctx.stop_requested()) {
      const auto seen = w.generation();
      if (!w.wait_until(seen, until) && std::chrono::steady_clock::now() >= until) break;
    }
  }
  std::int64_t now_ns(bool /*have_tick*/, const msg::Clock& /*tick*/) const override {
    return clock_.now_ns();
  }
  std::int64_t start_ns(bool have_tick, std::int64_t first_tick_wall_ns) const override {
    return have_tick ? first_tick_wall_ns : clock_.now_ns();
  }
  void wait(dds::Waiter& w, std::uint64_t seen, bool pending, std::int64_t due_ns) const override {
    if (pending) {
      w.wait_until(seen, runtime::WallClock::to_steady(due_ns));
    } else {
      w.wait_for(seen, std::chrono::milliseconds(100));
    }
  }

 private:
  runtime::WallClock clock_;
};

}  // namespace

std::unique_ptr<ReplayClock> make_replay_clock(const node::NodeContext& ctx) {
  if (ctx.layout().lockstep()) return std::make_unique<TickTime>();
  return std::make_unique<WallTime>();
}

}  // namespace coflow::mocap
