#pragma once
// The run's clock as coflow_px4_bridge stamps what it sends PX4 and ages what it hears,
// picked once from the run layout (run_layout.hpp), so that its tick is the same on either
// clock:
//   TickStamps (lockstep): the tick's time, so that the stand-in knows which tick a sample
//     answers; an operator's request is issued when it arrived; an arm state is never stale
//     by time (the tick waits for the arm state of its own step).
//   HostStamps (wall clock): the host's system clock in microseconds, as ROS 2 nodes stamp
//     for PX4; a request is as old as its stamp says; an arm state older than 250 ms means
//     the arm bridge is gone.
#include <cstdint>
#include <memory>

#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"

namespace coflow::px4::node {

class BridgeClock {
 public:
  virtual ~BridgeClock() = default;
  // [us] the stamp of what goes to PX4 in tick `t`.
  virtual std::uint64_t stamp_us(const coflow::node::Tick& t) const = 0;
  // [ns, run clock] when an operator's request received at `now_ns`, `age_s` old on the
  // host's monotonic clock, was issued.
  virtual std::int64_t issued_ns(std::int64_t now_ns, double age_s) const = 0;
  // Whether an arm state received at `rx_ns` is too old at `now_ns`.
  virtual bool arm_state_stale(std::int64_t now_ns, std::int64_t rx_ns) const = 0;
};

std::unique_ptr<BridgeClock> make_bridge_clock(const coflow::node::NodeContext& ctx);

}  // namespace coflow::px4::node
