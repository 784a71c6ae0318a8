#include "bridge_clock.hpp"

#include <chrono>

namespace coflow::px4::node {

namespace {

class TickStamps final : public BridgeClock {
 public:
  std::uint64_t stamp_us(const coflow::node::Tick& t) const override {
    return static_cast<std::uint64_t>(t.now_ns / 1000);
  }
  std::int64_t issued_ns(std::int64_t now_ns, double /*age_s*/) const override { return now_ns; }
  bool arm_state_stale(std::int64_t /*now_ns*/, std::int64_t /*rx_ns*/) const override {
    return false;
  }
};

class HostStamps final : public BridgeClock {
 public:
  std::uint64_t stamp_us(const coflow::node::Tick& /*t*/) const override {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count());
  }
  std::int64_t issued_ns(std::int64_t now_ns, double age_s) const override {
    return now_ns - static_cast<std::int64_t>(age_s * 1e9);
  }
  bool arm_state_stale(std::int64_t now_ns, std::int64_t rx_ns) const override {
    return now_ns - rx_ns > kArmStateTimeout_ns;
  }

 private:
  // A wall-clock arm state older than this: the arm bridge is gone.
  static constexpr std::int64_t kArmStateTimeout_ns = 250'000'000;
};

}  // namespace

std::unique_ptr<BridgeClock> make_bridge_clock(const coflow::node::NodeContext& ctx) {
  if (ctx.layout().lockstep()) return std::make_unique<TickStamps>();
  return std::make_unique<HostStamps>();
}

}  // namespace coflow::px4::node
