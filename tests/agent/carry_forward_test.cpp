// Wall clock: inputs as of now, and the interval each cycle steps the core by.
#include "coflow/agent/carry_forward.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace {
using coflow::agent::carry_forward;

// Wall clock: a peer's target (or the leader's setpoint) heard a while ago, as of now.
TEST(CarryForward, GivenAnAgeThenThePositionMovesAlongItsVelocityForAtMostTheTimeout) {
  const Eigen::Vector3d p(1.0, -2.0, 1.0);
  const Eigen::Vector3d v(0.8, 0.1, 0.0);
  EXPECT_NEAR((carry_forward(p, v, 0.005, 0.05) - (p + 0.005 * v)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((carry_forward(p, v, 3.0, 0.05) - (p + 0.05 * v)).norm(), 0.0, 1e-15);
  EXPECT_EQ(carry_forward(p, v, 0.0, 0.05), p);
  EXPECT_EQ(carry_forward(p, v, -0.01, 0.05), p);  // a clock step backwards: nothing
  EXPECT_EQ(carry_forward(p, v, std::nan(""), 0.05), p);
  EXPECT_EQ(carry_forward(p, Eigen::Vector3d(std::nan(""), 0.0, 0.0), 0.01, 0.05), p);
  EXPECT_EQ(carry_forward(p, v, 0.01, -1.0), p);  // no timeout: nothing counts
}

// A timer cycle's state, as of now: the attitude turned by the body rates (in the body
// frame), the joints and the position moved at their rates, for at most the time-out.
// An input settled 15 ms before its receipt is still fresh 100 ms after that receipt, that is
// 115 ms after its settled receipt: carried so far, it never stands still while fresh.
TEST(FreshCarry, GivenASettledReceiptThenTheBoundIsTheTimeoutPlusItsLeadOverTheReceipt) {
  using coflow::agent::fresh_carry_s;
  EXPECT_DOUBLE_EQ(fresh_carry_s(0.1, 1'000'000'000, 985'000'000), 0.115);
  EXPECT_DOUBLE_EQ(fresh_carry_s(0.1, 1'000'000'000, 1'000'000'000), 0.1);
  EXPECT_DOUBLE_EQ(fresh_carry_s(0.1, 1'000'000'000, 1'010'000'000), 0.1);  // never less
  // A pose: plus its latency, which a bad bridge clock cannot make negative or unbounded.
  using coflow::agent::pose_carry_s;
  EXPECT_DOUBLE_EQ(pose_carry_s(0.005, 0.1, 1'000'000'000, 985'000'000), 0.12);
  EXPECT_DOUBLE_EQ(pose_carry_s(-3.0, 0.1, 1'000'000'000, 1'000'000'000), 0.1);
  EXPECT_DOUBLE_EQ(pose_carry_s(50.0, 0.1, 1'000'000'000, 1'000'000'000), 0.2);
  EXPECT_DOUBLE_EQ(pose_carry_s(std::nan(""), 0.1, 1'000'000'000, 1'000'000'000), 0.1);
  const Eigen::Vector3d p(0.0, 0.0, 1.0);
  const Eigen::Vector3d v(0.8, 0.0, 0.0);
  const double age_at_silence_s = 0.1 + 0.015;
  EXPECT_NEAR(
      (carry_forward(p, v, age_at_silence_s, fresh_carry_s(0.1, 1'000'000'000, 985'000'000)) -
       (p + age_at_silence_s * v))
          .norm(),
      0.0, 1e-12);
}

TEST(CarryState, GivenAnAgeThenAttitudeJointsAndPositionMoveAtTheirRates) {
  coflow::agent::ControlState s;
  s.position_m = Eigen::Vector3d(1.0, 2.0, 1.0);
  s.velocity_mps = Eigen::Vector3d(0.8, 0.0, 0.0);
  s.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // yawed
  s.angular_velocity_rad_s = Eigen::Vector3d(0.5, 0.0, 0.0);  // rolling, body x
  s.joints_rad = coflow::agent::VectorJ::Constant(2, 0.2);
  s.joint_rates_rad_s = coflow::agent::VectorJ::Constant(2, -1.0);
  coflow::agent::ControlState c = s;
  coflow::agent::carry_state(c, 0.02, 0.05);
  EXPECT_NEAR((c.position_m - Eigen::Vector3d(1.016, 2.0, 1.0)).norm(), 0.0, 1e-12);
  // Rolled 10 mrad about the body's own x axis, which the yaw turned in the world.
  const Eigen::Matrix3d expected = s.rotation * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX());
  EXPECT_NEAR((c.rotation - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.joints_rad[0], 0.18, 1e-12);
  EXPECT_NEAR(c.joints_rad[1], 0.18, 1e-12);
  EXPECT_EQ(c.velocity_mps, s.velocity_mps);  // its change is the controller's business
  EXPECT_EQ(c.angular_velocity_rad_s, s.angular_velocity_rad_s);

  coflow::agent::ControlState capped = s;
  coflow::agent::carry_state(capped, 1.0, 0.05);  // no more than the time-out
  EXPECT_NEAR(capped.position_m.x(), 1.04, 1e-12);
  for (const double age : {0.0, -0.01, std::nan("")}) {
    coflow::agent::ControlState same = s;
    coflow::agent::carry_state(same, age, 0.05);
    EXPECT_EQ(same.position_m, s.position_m) << age;
    EXPECT_EQ(same.rotation, s.rotation) << age;
    EXPECT_EQ(same.joints_rad, s.joints_rad) << age;
  }
}

TEST(PoseAge, GivenTheBridgesLatencyAndOurTimeSinceThePoseCameThenItIsTheirSum) {
  // Stamped by a bridge whose clock is 1000 s ahead of ours: only differences count.
  const std::uint64_t exposure_ns = 1'000'000'000'000ull;
  const std::uint64_t published_ns = exposure_ns + 5'000'000;  // 5 ms of camera latency
  const std::int64_t heard_ns = 42'000'000;
  EXPECT_NEAR(coflow::agent::pose_age_s(exposure_ns, published_ns, heard_ns, heard_ns + 3'000'000),
              0.008, 1e-12);
}

TEST(EstimatorClock, GivenCyclesThatWakeUnevenlyThenEachStepsByTheEstimatorsInterval) {
  coflow::agent::EstimatorClock c;
  // Samples every 5 ms on the estimator's clock; our cycles wake 0.1 ms, then 0.9 ms after
  // the sample came: the first step is the caller's, then the estimator's 5 ms plus the
  // difference of our delays since each sample.
  EXPECT_EQ(c.step(1'000'000'000, 10'000'000, 10'100'000, 0.005, 0.02), 0.005);
  EXPECT_NEAR(c.step(1'005'000'000, 15'300'000, 15'400'000, 0.005, 0.02), 0.005, 1e-12);
  EXPECT_NEAR(c.step(1'010'000'000, 20'000'000, 20'900'000, 0.005, 0.02), 0.0058, 1e-12);
  // A timer cycle with no new sample: our time since the last one.
  EXPECT_NEAR(c.step(1'010'000'000, 20'000'000, 27'900'000, 0.005, 0.02), 0.007, 1e-12);
  // The next sample came late (at 32.9 ms; the timer cycle had carried the estimate to
  // 1'017.9 ms): it puts the estimator at 1'015.0 ms, behind: no step, and the next cycle
  // steps from the furthest mark only (the 2.9 ms are not counted twice).
  EXPECT_EQ(c.step(1'015'000'000, 32'900'000, 32'900'000, 0.005, 0.02), 0.0);
  EXPECT_NEAR(c.step(1'020'000'000, 35'000'000, 35'100'000, 0.005, 0.02), 0.0022, 1e-12);
  // The estimator restarted its clock (backwards): no step; a long stall: at most max.
  EXPECT_EQ(c.step(5'000'000, 30'000'000, 30'000'000, 0.005, 0.02), 0.0);
  EXPECT_EQ(c.step(905'000'000, 31'000'000, 31'000'000, 0.005, 0.02), 0.02);
}

// Wall clock: a sample that took longer to come than the stream's fastest delivery is that
// much older than the time since it came. The sender's clock is 1000 s ahead of ours, as
// another computer's would be; only (receipt - stamp) and its minimum are used.
TEST(ArrivalClock, GivenDeliveriesOfVaryingLatencyThenEachReceiptIsSettledToTheFastest) {
  coflow::agent::ArrivalClock c;
  const std::uint64_t base_ns = 1'000'000'000'000ull;
  // The first sample is its own fastest: its receipt as it came.
  EXPECT_EQ(c.settle(base_ns, 10'000'000), 10'000'000);
  // 5 ms later on the sender's clock, delivered 0.4 ms slower: settled back by 0.4 ms.
  EXPECT_EQ(c.settle(base_ns + 5'000'000, 15'400'000), 15'000'000);
  // Delivered 0.1 ms faster than the first: the new fastest, as it came.
  EXPECT_EQ(c.settle(base_ns + 10'000'000, 19'900'000), 19'900'000);
  EXPECT_EQ(c.settle(base_ns + 15'000'000, 25'000'000), 24'900'000);
  // The window forgets: after two blocks of slower deliveries (say the route changed, or
  // the clocks drifted) the fastest is one of those.
  std::int64_t settled = 0;
  for (int k = 0; k < 2 * coflow::agent::ArrivalClock::kBlock; ++k) {
    const std::uint64_t stamp = base_ns + 20'000'000 + 5'000'000ull * static_cast<unsigned>(k);
    settled = c.settle(stamp, static_cast<std::int64_t>(stamp - base_ns) + 10'000'000 + 300'000);
  }
  const std::uint64_t last =
      base_ns + 20'000'000 +
      5'000'000ull * static_cast<unsigned>(2 * coflow::agent::ArrivalClock::kBlock - 1);
  EXPECT_EQ(settled, static_cast<std::int64_t>(last - base_ns) + 10'000'000 + 300'000);
  // Never later than the receipt itself.
  EXPECT_LE(c.settle(last + 5'000'000, 1), 1);
}

// A sender whose stamps stop moving (an estimator that froze) or that does not stamp: the
// receipts are settled back by at most kMaxLate_ns, and an unstamped sample is as it came.
TEST(ArrivalClock, GivenStampsThatStopMovingThenReceiptsAreSettledBackAtMostTheBound) {
  coflow::agent::ArrivalClock c;
  const std::uint64_t frozen_ns = 7'000'000'000ull;
  EXPECT_EQ(c.settle(frozen_ns, 1'000'000), 1'000'000);
  std::int64_t heard = 1'000'000;
  for (int k = 0; k < 100; ++k) {
    heard += 5'000'000;  // 0.5 s of samples, every one with the same stamp
    const std::int64_t settled = c.settle(frozen_ns, heard);
    EXPECT_LE(settled, heard);
    EXPECT_GE(settled, heard - coflow::agent::ArrivalClock::kMaxLate_ns);
  }
  EXPECT_EQ(c.settle(frozen_ns, heard + 5'000'000),
            heard + 5'000'000 - coflow::agent::ArrivalClock::kMaxLate_ns);
  EXPECT_EQ(c.settle(0, 123'456'789), 123'456'789);
}

}  // namespace
