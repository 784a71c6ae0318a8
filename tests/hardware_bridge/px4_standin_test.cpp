// The PX4 stand-in model alone, and the bridge's arming state machine flying against it
// (both pure, in simulated time: every duration below is exact, not a wall-clock measurement).
#include "coflow/px4_standin/px4_standin.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "coflow/px4/offboard_arming.hpp"
#include "coflow/px4/setpoints.hpp"

namespace {

using namespace coflow::px4;
using coflow::sim::OffboardLossAction;
using coflow::sim::Px4CommandResult;
using coflow::sim::Px4StandIn;
using coflow::sim::Px4StandInParams;
using coflow::sim::StandInControl;

constexpr std::int64_t kMs = 1000000;

Px4Command set_mode(float main, float sub = 0.0F) {
  Px4Command c;
  c.command = cmd::kDoSetMode;
  c.param1 = cmd::kBaseModeCustomEnabled;
  c.param2 = main;
  c.param3 = sub;
  return c;
}

Px4Command arm(bool on, float param2 = 0.0F) {
  Px4Command c;
  c.command = cmd::kComponentArmDisarm;
  c.param1 = on ? 1.0F : 0.0F;
  c.param2 = param2;
  return c;
}

const OffboardModeFlags kMotors = offboard_flags(ControlMode::kDirectActuator);

// Streams OffboardControlMode every 10 ms from `from_ns` for `seconds`; returns the end time.
std::int64_t stream(Px4StandIn& px4, std::int64_t from_ns, double seconds, bool landed = true) {
  std::int64_t t = from_ns;
  for (int i = 0; i < static_cast<int>(seconds * 100.0 + 0.5); ++i) {
    t += 10 * kMs;
    px4.on_offboard_control_mode(t, kMotors);
    px4.step(t, landed);
  }
  return t;
}

TEST(Px4StandIn, OffboardIsAcceptedOnlyAfterMoreThanOneSecondOfSignal) {
  Px4StandIn px4;
  std::int64_t t = stream(px4, 0, 0.5);
  EXPECT_EQ(px4.on_vehicle_command(t, set_mode(cmd::kMainModeOffboard)),
            Px4CommandResult::kTemporarilyRejected);
  EXPECT_EQ(px4.nav_state(), nav::kAutoLoiter);  // real PX4 without RC boots in Hold
  t = stream(px4, t, 0.6);
  EXPECT_EQ(px4.on_vehicle_command(t, set_mode(cmd::kMainModeOffboard)),
            Px4CommandResult::kAccepted);
  EXPECT_EQ(px4.nav_state(), nav::kOffboard);
  EXPECT_FALSE(px4.armed()) << "a mode switch never arms";
}

TEST(Px4StandIn, ArmsOnlyOnCommandAndOnlyWhenChecksPass) {
  Px4StandIn px4;
  std::int64_t t = stream(px4, 0, 20.0);
  EXPECT_FALSE(px4.armed());
  EXPECT_EQ(px4.control(t), StandInControl::kStopped);
  Px4StandInParams bad;
  bad.pre_flight_checks_pass = false;
  Px4StandIn failing(bad);
  EXPECT_EQ(failing.on_vehicle_command(t, arm(true)), Px4CommandResult::kDenied);
  EXPECT_EQ(px4.on_vehicle_command(t, arm(true)), Px4CommandResult::kAccepted);
  EXPECT_TRUE(px4.armed());
  Px4Command other = arm(true);
  other.target_system = 7;
  EXPECT_EQ(failing.on_vehicle_command(t, other), Px4CommandResult::kNotForUs);
}

TEST(Px4StandIn, OffboardLossFailsafeAfterComOfLossT) {
  for (OffboardLossAction action :
       {OffboardLossAction::kPosition, OffboardLossAction::kLand, OffboardLossAction::kHold}) {
    Px4StandInParams p;
    p.loss_action = action;
    Px4StandIn px4(p);
    std::int64_t t = stream(px4, 0, 1.5);
    ASSERT_EQ(px4.on_vehicle_command(t, set_mode(cmd::kMainModeOffboard)),
              Px4CommandResult::kAccepted);
    ASSERT_EQ(px4.on_vehicle_command(t, arm(true)), Px4CommandResult::kAccepted);
    t = stream(px4, t, 1.0, false);  // flying
    EXPECT_EQ(px4.control(t), StandInControl::kOffboardMotors);
    const std::int64_t last_signal = t;
    while (!px4.failsafe() && t < last_signal + 5000 * kMs) {
      t += 10 * kMs;
      px4.step(t, false);
    }
    ASSERT_TRUE(px4.failsafe());
    // One step after COM_OF_LOSS_T (1.0 s, PX4's default) without a signal.
    EXPECT_EQ(px4.last_failsafe_ns() - last_signal, 1010 * kMs);
    EXPECT_TRUE(px4.armed());
    const std::uint8_t expected = action == OffboardLossAction::kLand   ? nav::kAutoLand
                                  : action == OffboardLossAction::kHold ? nav::kAutoLoiter
                                                                        : nav::kPosition;
    EXPECT_EQ(px4.nav_state(), expected);
    EXPECT_EQ(px4.status(t).nav_state_user_intention, nav::kOffboard);
    EXPECT_EQ(px4.control(t),
              action == OffboardLossAction::kLand ? StandInControl::kLand : StandInControl::kHold);
    // The signal coming back (the Agent restarted) ends the failsafe: OFFBOARD again, as
    // real PX4 1.16 did (px4_sitl_test.cpp).
    t = stream(px4, t, 0.1, false);
    EXPECT_EQ(px4.nav_state(), nav::kOffboard);
    EXPECT_FALSE(px4.failsafe());
    EXPECT_EQ(px4.offboard_losses(), 1U);
  }
}

// As real PX4 1.14-1.16 did (px4_sitl_test.cpp): offboard lost in the air -> Land, landed,
// auto-disarmed -> the failsafe ends, the mode is the chosen one (offboard) again, and the
// checks fail until a proof of life runs again, then pass: a new bridge can arm it.
TEST(Px4StandIn, TheDisarmAfterAFailsafeLandingEndsTheFailsafe) {
  Px4StandInParams p;
  p.loss_action = OffboardLossAction::kLand;
  Px4StandIn px4(p);
  std::int64_t t = stream(px4, 0, 1.5);
  ASSERT_EQ(px4.on_vehicle_command(t, set_mode(cmd::kMainModeOffboard)),
            Px4CommandResult::kAccepted);
  ASSERT_EQ(px4.on_vehicle_command(t, arm(true)), Px4CommandResult::kAccepted);
  t = stream(px4, t, 1.0, false);
  for (int i = 0; i < 150; ++i) px4.step(t += 10 * kMs, false);  // the bridge died
  ASSERT_TRUE(px4.failsafe());
  EXPECT_FALSE(px4.status(t).pre_flight_checks_pass) << "offboard chosen, no signal";
  for (int i = 0; i < 300 && px4.armed(); ++i) px4.step(t += 10 * kMs, true);  // landed
  ASSERT_FALSE(px4.armed());
  EXPECT_FALSE(px4.failsafe());
  EXPECT_EQ(px4.nav_state(), nav::kOffboard);
  EXPECT_FALSE(px4.status(t).pre_flight_checks_pass);
  EXPECT_EQ(px4.on_vehicle_command(t, arm(true)), Px4CommandResult::kDenied);
  t = stream(px4, t, 0.1);  // a new bridge's proof of life
  EXPECT_TRUE(px4.status(t).pre_flight_checks_pass);
  EXPECT_EQ(px4.on_vehicle_command(t, arm(true)), Px4CommandResult::kAccepted);
}

TEST(Px4StandIn, DisarmOnlyWhenLandedUnlessForced) {
  Px4StandIn px4;
  std::int64_t t = stream(px4, 0, 1.5);
  px4.on_vehicle_command(t, arm(true));
  t = stream(px4, t, 0.5, false);
  EXPECT_EQ(px4.on_vehicle_command(t, arm(false)), Px4CommandResult::kDenied);
  EXPECT_TRUE(px4.armed());
  EXPECT_EQ(px4.on_vehicle_command(t, arm(false, cmd::kForceDisarmMagic)),
            Px4CommandResult::kAccepted);
  EXPECT_FALSE(px4.armed());
}

TEST(Px4StandIn, AutoDisarmsAfterLandingOrWithoutTakeOff) {
  Px4StandIn px4;
  std::int64_t t = stream(px4, 0, 1.5);
  px4.on_vehicle_command(t, arm(true));
  t = stream(px4, t, 9.8);  // never took off
  EXPECT_TRUE(px4.armed());
  t = stream(px4, t, 0.3);  // COM_DISARM_PRFLT 10 s reached
  EXPECT_FALSE(px4.armed());
  px4.on_vehicle_command(t, arm(true));
  t = stream(px4, t, 3.0, false);  // flew
  t = stream(px4, t, 1.9, true);   // landed, < COM_DISARM_LAND
  EXPECT_TRUE(px4.armed());
  t = stream(px4, t, 0.2, true);
  EXPECT_FALSE(px4.armed());
}

// --- The bridge's state machine against the stand-in.

struct Loop {
  OffboardArming bridge;
  Px4StandIn px4;
  ArmingInputs in;
  std::int64_t t{0};
  bool agent_alive{true};
  bool landed{true};
  std::uint32_t seq{0};
  std::vector<Refusal> refusals;
  std::vector<Px4CommandResult> results;

  explicit Loop(const ArmingParams& bp = {}, const Px4StandInParams& sp = {})
      : bridge(bp), px4(sp) {
    in.odometry_seen = true;
    in.command_seen = true;
  }
  ArmingOutput tick() {
    t += 10 * kMs;
    in.now_ns = t;
    in.status = px4.status(t);  // PX4 publishes, the bridge receives at once
    in.status_seen = true;
    in.status_rx_ns = t;
    in.odometry_rx_ns = t;
    if (agent_alive) in.command_rx_ns = t;
    in.landed = landed;
    const ArmingOutput out = bridge.step(in);
    if (out.refusal != Refusal::kNone) refusals.push_back(out.refusal);
    if (out.stream_offboard_mode)
      px4.on_offboard_control_mode(t, offboard_flags(ControlMode::kDirectActuator));
    if (out.send == Px4Request::kSetOffboard) {
      Px4Command c;
      c.command = cmd::kDoSetMode;
      c.param1 = cmd::kBaseModeCustomEnabled;
      c.param2 = cmd::kMainModeOffboard;
      results.push_back(px4.on_vehicle_command(t, c));
    } else if (out.send == Px4Request::kArm || out.send == Px4Request::kDisarm) {
      Px4Command c;
      c.command = cmd::kComponentArmDisarm;
      c.param1 = out.send == Px4Request::kArm ? 1.0F : 0.0F;
      results.push_back(px4.on_vehicle_command(t, c));
    }
    px4.step(t, landed);
    return out;
  }
  ArmingOutput run(double seconds) {
    ArmingOutput out;
    for (int i = 0; i < static_cast<int>(seconds * 100.0 + 0.5); ++i) out = tick();
    return out;
  }
  void request(OperatorCommand c) { in.request = {true, ++seq, c, t}; }
};

TEST(Px4BridgeAgainstStandIn, ArmsOnlyOnRequestAndFliesInOffboard) {
  Loop loop;
  loop.run(10.0);
  EXPECT_FALSE(loop.px4.armed());
  EXPECT_TRUE(loop.results.empty());
  loop.request(OperatorCommand::kArm);
  ArmingOutput out = loop.run(0.1);
  EXPECT_TRUE(loop.px4.armed());
  EXPECT_EQ(loop.px4.nav_state(), nav::kOffboard);
  EXPECT_EQ(out.phase, ArmingPhase::kFlying);
  EXPECT_TRUE(out.publish_setpoints);
  EXPECT_EQ(loop.px4.control(loop.t), StandInControl::kOffboardMotors);
  EXPECT_EQ(loop.results, (std::vector<Px4CommandResult>{Px4CommandResult::kAccepted,
                                                         Px4CommandResult::kAccepted}));
}

TEST(Px4BridgeAgainstStandIn, AShortWarmupIsRejectedByPx4AndRetriedUntilAccepted) {
  ArmingParams bp;
  bp.offboard_warmup_s = 0.5;  // shorter than PX4's 1 s: the stand-in must say "not yet"
  Loop loop(bp);
  loop.run(0.6);
  loop.request(OperatorCommand::kArm);
  loop.run(1.5);
  ASSERT_FALSE(loop.results.empty());
  EXPECT_EQ(loop.results.front(), Px4CommandResult::kTemporarilyRejected);
  EXPECT_TRUE(loop.px4.armed()) << "the re-sends within the attempt got through once PX4 was ready";
  EXPECT_EQ(loop.bridge.phase(), ArmingPhase::kFlying);
}

TEST(Px4BridgeAgainstStandIn, AgentLossStopsTheStreamAndPx4FailsSafeIntoHold) {
  Loop loop;
  loop.run(2.0);
  loop.request(OperatorCommand::kArm);
  loop.run(0.1);
  loop.landed = false;
  loop.run(3.0);
  ASSERT_EQ(loop.bridge.phase(), ArmingPhase::kFlying);
  loop.agent_alive = false;  // coflow's agent (or the bridge's input) dies
  const std::int64_t died = loop.t;
  ArmingOutput out;
  while (!loop.px4.failsafe() && loop.t < died + 5000 * kMs) out = loop.tick();
  ASSERT_TRUE(loop.px4.failsafe());
  // The bridge stops the stream once the command is older than command_timeout_s (0.1 s), so
  // PX4 fails safe COM_OF_LOSS_T after the last proof of life: 0.1 + 1.0 s (+ one 10 ms step).
  EXPECT_EQ(loop.px4.last_failsafe_ns() - died, 1110 * kMs);
  out = loop.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kPx4Flying);
  EXPECT_EQ(out.health, health::kHold);
  EXPECT_FALSE(out.publish_setpoints);
}

TEST(Px4BridgeAgainstStandIn, LandingThenDisarm) {
  Loop loop;
  loop.run(2.0);
  loop.request(OperatorCommand::kArm);
  loop.run(0.1);
  loop.landed = false;
  loop.run(2.0);
  loop.request(OperatorCommand::kLand);
  loop.run(2.0);  // descending
  EXPECT_TRUE(loop.px4.armed());
  loop.landed = true;
  loop.run(0.5);  // the first DISARM can meet PX4 a step before its land detector agrees
  EXPECT_FALSE(loop.px4.armed()) << "the bridge disarms once landed after a land request";
  EXPECT_EQ(loop.bridge.phase(), ArmingPhase::kDisarmed);
}

}  // namespace
