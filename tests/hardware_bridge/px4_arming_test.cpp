// The bridge's offboard/arming state machine against a scripted PX4 (the test sets PX4's
// status by hand), and the land detector.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "coflow/px4/land_detector.hpp"
#include "coflow/px4/offboard_arming.hpp"

namespace {

using namespace coflow::px4;

constexpr std::int64_t kMs = 1000000;

struct Harness {
  OffboardArming arming;
  ArmingInputs in;
  std::int64_t t_ns{0};
  bool feed_status{true};
  bool feed_odometry{true};
  bool feed_command{true};
  std::uint32_t sequence{0};
  std::vector<Px4Request> sent;
  std::vector<Refusal> refusals;
  std::vector<RequestReply> replies;

  Harness() {
    in.status_seen = true;
    in.status.pre_flight_checks_pass = true;
    in.status.nav_state = nav::kPosition;
    in.odometry_seen = true;
    in.command_seen = true;
  }
  ArmingOutput tick(std::int64_t dt_ns = 10 * kMs) {
    t_ns += dt_ns;
    in.now_ns = t_ns;
    if (feed_status) in.status_rx_ns = t_ns;
    if (feed_odometry) in.odometry_rx_ns = t_ns;
    if (feed_command) in.command_rx_ns = t_ns;
    const ArmingOutput out = arming.step(in);
    if (out.send != Px4Request::kNone) sent.push_back(out.send);
    if (out.refusal != Refusal::kNone) refusals.push_back(out.refusal);
    for (int k = 0; k < out.reply_count; ++k)
      replies.push_back(out.replies[static_cast<std::size_t>(k)]);
    return out;
  }
  ArmingOutput run(double seconds) {
    ArmingOutput out;
    const int n = static_cast<int>(seconds * 100.0 + 0.5);
    for (int i = 0; i < n; ++i) out = tick();
    return out;
  }
  void request(OperatorCommand c, std::int64_t age_ns = 0) {
    in.request = {true, ++sequence, c, t_ns - age_ns};
  }
  // PX4 doing what it is told.
  void px4_follows(const ArmingOutput& out) {
    if (out.send == Px4Request::kSetOffboard) in.status.nav_state = nav::kOffboard;
    if (out.send == Px4Request::kArm) in.status.arming = ArmingState::kArmed;
    if (out.send == Px4Request::kDisarm) in.status.arming = ArmingState::kDisarmed;
  }
  // Warm up, request arming, let PX4 follow: ends flying.
  void take_off() {
    run(2.0);
    request(OperatorCommand::kArm);
    for (int i = 0; i < 100 && arming.phase() != ArmingPhase::kFlying; ++i) px4_follows(tick());
  }
};

TEST(Px4Arming, NeverCommandsPx4WithoutAnOperatorRequest) {
  Harness h;
  ArmingOutput out = h.run(30.0);
  EXPECT_TRUE(h.sent.empty());
  EXPECT_EQ(out.phase, ArmingPhase::kDisarmed);
  EXPECT_TRUE(out.stream_offboard_mode);  // proof of life flows ...
  EXPECT_FALSE(out.publish_setpoints);    // ... but no setpoints outside OFFBOARD
  EXPECT_EQ(out.health, health::kOk);
}

TEST(Px4Arming, ArmRequestSwitchesToOffboardThenArmsThenStreamsSetpoints) {
  Harness h;
  h.run(2.0);
  h.request(OperatorCommand::kArm);
  ArmingOutput out = h.tick();
  EXPECT_EQ(out.send, Px4Request::kSetOffboard);
  EXPECT_EQ(out.phase, ArmingPhase::kSwitchingToOffboard);
  EXPECT_FALSE(out.publish_setpoints);
  h.px4_follows(out);
  out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kArming);
  EXPECT_EQ(out.send, Px4Request::kArm);
  h.px4_follows(out);
  out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kFlying);
  EXPECT_TRUE(out.armed_event);
  EXPECT_TRUE(out.publish_setpoints);
  EXPECT_EQ(out.health, health::kOk);
  out = h.tick();
  EXPECT_FALSE(out.armed_event);  // once
  EXPECT_EQ(h.sent, (std::vector<Px4Request>{Px4Request::kSetOffboard, Px4Request::kArm}));
  EXPECT_EQ(h.arming.counters().requests_accepted, 1U);
}

TEST(Px4Arming, ArmRequestIsRefusedWithTheReason) {
  struct Case {
    const char* what;
    void (*setup)(Harness&);
    Refusal expected;
  };
  const Case cases[] = {
      {"odometry stale", [](Harness& h) { h.feed_odometry = false; }, Refusal::kOdometryStale},
      {"odometry never seen", [](Harness& h) { h.in.odometry_seen = false; },
       Refusal::kOdometryStale},
      {"PX4 silent", [](Harness& h) { h.feed_status = false; }, Refusal::kPx4StatusStale},
      {"pre-flight checks fail", [](Harness& h) { h.in.status.pre_flight_checks_pass = false; },
       Refusal::kPreflightChecksFail},
      {"1.14 standby error", [](Harness& h) { h.in.status.arming = ArmingState::kError; },
       Refusal::kPreflightChecksFail},
      {"PX4 failsafe", [](Harness& h) { h.in.status.failsafe = true; }, Refusal::kPx4Failsafe},
      {"agent not healthy", [](Harness& h) { h.in.agent_health = health::kHold; },
       Refusal::kAgentNotOk},
      // Real PX4 1.14's stock dds_topics.yaml has no thrust/torque reader: it armed in
      // OFFBOARD and sat there (tests/hardware_bridge/px4_sitl_test.cpp).
      {"PX4 reads no setpoints", [](Harness& h) { h.in.px4_reads_setpoints = false; },
       Refusal::kPx4ReadsNoSetpoints},
  };
  for (const Case& c : cases) {
    Harness h;
    c.setup(h);
    h.run(3.0);
    h.request(OperatorCommand::kArm);
    const ArmingOutput out = h.tick();
    EXPECT_EQ(out.refusal, c.expected) << c.what << ": " << to_string(out.refusal);
    EXPECT_EQ(out.send, Px4Request::kNone) << c.what;
    EXPECT_TRUE(h.sent.empty()) << c.what;
  }
}

TEST(Px4Arming, NoArmingBeforeTheProofOfLifeHasRunLongEnough) {
  Harness h;
  h.feed_command = false;
  h.run(3.0);
  h.feed_command = true;
  h.run(0.5);  // stream runs 0.5 s < offboard_warmup_s
  h.request(OperatorCommand::kArm);
  EXPECT_EQ(h.tick().refusal, Refusal::kStreamTooShort);
  h.run(1.5);
  h.request(OperatorCommand::kArm);
  EXPECT_EQ(h.tick().send, Px4Request::kSetOffboard);
}

TEST(Px4Arming, AnOldOrRepeatedRequestDoesNothing) {
  Harness h;
  h.run(3.0);
  h.request(OperatorCommand::kArm, 5000 * kMs);  // issued 5 s ago: a replay
  ArmingOutput out = h.tick();
  EXPECT_EQ(out.refusal, Refusal::kRequestTooOld);
  EXPECT_EQ(h.arming.counters().requests_too_old, 1U);
  h.run(1.0);
  EXPECT_TRUE(h.sent.empty());
  // The same sequence number seen again (the reader's next take) is not a new request.
  h.in.request.issued_ns = h.t_ns;
  h.run(1.0);
  EXPECT_TRUE(h.sent.empty());
}

TEST(Px4Arming, AFirstRequestNumberedZeroCounts) {
  Harness h;
  h.run(2.0);
  h.in.request = {true, 0, OperatorCommand::kArm, h.t_ns};  // Mission.sequence_number 0
  EXPECT_EQ(h.tick().send, Px4Request::kSetOffboard);
}

TEST(Px4Arming, UnansweredCommandsAreResentThenTheAttemptFails) {
  Harness h;
  h.run(2.0);
  h.request(OperatorCommand::kArm);
  const ArmingOutput last = h.run(4.0);  // PX4 never switches
  // resend every 0.25 s within the 3 s attempt: 12 or 13 sends, then nothing.
  EXPECT_GE(h.sent.size(), 12U);
  EXPECT_LE(h.sent.size(), 13U);
  for (Px4Request r : h.sent) EXPECT_EQ(r, Px4Request::kSetOffboard);
  EXPECT_EQ(h.refusals, (std::vector<Refusal>{Refusal::kPx4DidNotSwitch}));
  EXPECT_EQ(last.phase, ArmingPhase::kDisarmed);
  const std::size_t n = h.sent.size();
  h.run(2.0);
  EXPECT_EQ(h.sent.size(), n);
}

TEST(Px4Arming, StaleOdometryDuringTheAttemptAbortsItBeforeArming) {
  Harness h;
  h.run(2.0);
  h.request(OperatorCommand::kArm);
  ASSERT_EQ(h.tick().send, Px4Request::kSetOffboard);
  h.feed_odometry = false;  // the estimate stops while PX4 is slow to switch
  h.run(0.2);               // > odometry_timeout_s
  EXPECT_EQ(h.arming.phase(), ArmingPhase::kDisarmed);
  EXPECT_NE(std::find(h.refusals.begin(), h.refusals.end(), Refusal::kOdometryStale),
            h.refusals.end());
  h.in.status.nav_state = nav::kOffboard;  // PX4 switches late
  h.run(1.0);
  for (Px4Request r : h.sent) EXPECT_NE(r, Px4Request::kArm) << "armed with a stale estimate";
}

TEST(Px4Arming, WhenPx4TakesOverSetpointsStopAndHealthFollowsItsMode) {
  Harness h;
  h.take_off();
  ASSERT_EQ(h.arming.phase(), ArmingPhase::kFlying);
  h.in.status.nav_state = nav::kPosition;  // e.g. offboard-loss failsafe, or the pilot
  h.in.status.failsafe = true;
  ArmingOutput out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kPx4Flying);
  EXPECT_FALSE(out.publish_setpoints);
  EXPECT_EQ(out.health, health::kHold);
  EXPECT_NE(out.faults & fault::kPx4InControl, 0U);
  h.in.status.nav_state = nav::kAutoLand;
  EXPECT_EQ(h.tick().health, health::kLanding);
  h.in.status.nav_state = nav::kTermination;
  EXPECT_EQ(h.tick().health, health::kFault);
  // The pilot switches back to offboard: coflow flies again (no command from the bridge).
  h.in.status.nav_state = nav::kOffboard;
  h.in.status.failsafe = false;
  const std::size_t n = h.sent.size();
  out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kFlying);
  EXPECT_TRUE(out.publish_setpoints);
  EXPECT_EQ(h.sent.size(), n);
}

TEST(Px4Arming, WhenCoflowStopsTheProofOfLifeStopsSoPx4FailsSafe) {
  Harness h;
  h.take_off();
  h.feed_command = false;
  const ArmingOutput out = h.run(0.5);
  EXPECT_FALSE(out.stream_offboard_mode);
  EXPECT_FALSE(out.publish_setpoints);
  EXPECT_NE(out.faults & fault::kAgentCommandStale, 0U);
}

TEST(Px4Arming, StaleStatusInTheAirKeepsFlyingButReportsAFault) {
  Harness h;
  h.take_off();
  h.feed_status = false;
  const ArmingOutput out = h.run(3.0);
  EXPECT_EQ(out.phase, ArmingPhase::kFlying);
  EXPECT_TRUE(out.publish_setpoints);
  EXPECT_EQ(out.health, health::kFault);
  EXPECT_NE(out.faults & fault::kPx4StatusStale, 0U);
}

TEST(Px4Arming, DisarmOnlyWhenLanded) {
  Harness h;
  h.take_off();
  h.request(OperatorCommand::kDisarm);
  EXPECT_EQ(h.tick().refusal, Refusal::kNotLanded);
  h.run(1.0);
  for (Px4Request r : h.sent) EXPECT_NE(r, Px4Request::kDisarm);
  h.in.landed = true;
  h.request(OperatorCommand::kDisarm);
  ArmingOutput out = h.tick();
  EXPECT_EQ(out.send, Px4Request::kDisarm);
  h.px4_follows(out);
  out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kDisarmed);
  EXPECT_FALSE(out.publish_setpoints);
}

// Issue #26, item 5: the operator hears each request's end by its number: an arm taken then
// done, an arm refused with its reason, a disarm in the air refused (not landed), a disarm on
// the ground taken then done, a land taken (the disarm comes with the touchdown).
TEST(Px4Arming, EveryRequestIsAnsweredTakenDoneOrRefusedWithTheReason) {
  Harness h;
  h.run(0.5);
  h.request(OperatorCommand::kArm);  // before the proof of life has run long enough
  h.tick();
  ASSERT_EQ(h.replies.size(), 1U);
  EXPECT_EQ(h.replies[0].sequence, h.sequence);
  EXPECT_EQ(h.replies[0].outcome, ReplyOutcome::kRefused);
  EXPECT_EQ(h.replies[0].why, Refusal::kStreamTooShort);
  h.replies.clear();
  h.take_off();
  ASSERT_EQ(h.replies.size(), 2U);
  EXPECT_EQ(h.replies[0].outcome, ReplyOutcome::kAccepted);
  EXPECT_EQ(h.replies[1].outcome, ReplyOutcome::kDone);
  EXPECT_EQ(h.replies[1].sequence, h.sequence);
  EXPECT_EQ(h.replies[1].command, OperatorCommand::kArm);
  h.replies.clear();
  h.request(OperatorCommand::kDisarm);  // in the air
  h.tick();
  ASSERT_EQ(h.replies.size(), 1U);
  EXPECT_EQ(h.replies[0].outcome, ReplyOutcome::kRefused);
  EXPECT_EQ(h.replies[0].why, Refusal::kNotLanded);
  h.replies.clear();
  h.request(OperatorCommand::kLand);
  h.tick();
  ASSERT_EQ(h.replies.size(), 1U);
  EXPECT_EQ(h.replies[0].outcome, ReplyOutcome::kAccepted);
  h.replies.clear();
  h.in.landed = true;
  h.request(OperatorCommand::kDisarm);
  const std::uint32_t disarm = h.sequence;
  for (int i = 0; i < 10 && h.arming.phase() != ArmingPhase::kDisarmed; ++i)
    h.px4_follows(h.tick());
  ASSERT_GE(h.replies.size(), 2U);
  EXPECT_EQ(h.replies.front().sequence, disarm);
  EXPECT_EQ(h.replies.front().outcome, ReplyOutcome::kAccepted);
  EXPECT_EQ(h.replies.back().sequence, disarm);
  EXPECT_EQ(h.replies.back().outcome, ReplyOutcome::kDone);
}

// An arm taken but never followed by PX4 ends refused, with why.
TEST(Px4Arming, AnArmThatPx4NeverFollowsIsAnsweredRefused) {
  Harness h;
  h.run(2.0);
  h.request(OperatorCommand::kArm);
  h.run(5.0);  // PX4 ignores the commands
  ASSERT_EQ(h.replies.size(), 2U);
  EXPECT_EQ(h.replies[0].outcome, ReplyOutcome::kAccepted);
  EXPECT_EQ(h.replies[1].outcome, ReplyOutcome::kRefused);
  EXPECT_EQ(h.replies[1].why, Refusal::kPx4DidNotSwitch);
  EXPECT_EQ(h.replies[1].sequence, h.sequence);
}

TEST(Px4Arming, DisarmsByItselfOnlyAfterALandingIntentAndTouchdown) {
  Harness h;
  h.take_off();
  h.in.landed = true;  // low and slow, e.g. just after take-off: no intent, no disarm
  h.run(2.0);
  for (Px4Request r : h.sent) EXPECT_NE(r, Px4Request::kDisarm);
  h.in.landed = false;
  h.in.agent_health = health::kLanding;  // the agent lands (operator LAND or its failsafe)
  h.run(2.0);
  for (Px4Request r : h.sent) EXPECT_NE(r, Px4Request::kDisarm) << "disarmed in the air";
  h.in.landed = true;
  ArmingOutput out;
  for (int i = 0; i < 10 && out.send != Px4Request::kDisarm; ++i) out = h.tick();
  EXPECT_EQ(out.send, Px4Request::kDisarm);
  h.px4_follows(out);
  EXPECT_EQ(h.tick().phase, ArmingPhase::kDisarmed);
}

TEST(Px4Arming, ArmedByThePilotIsFollowedNotCommanded) {
  Harness h;
  h.run(2.0);
  h.in.status.arming = ArmingState::kArmed;
  h.in.status.nav_state = nav::kOffboard;
  const ArmingOutput out = h.tick();
  EXPECT_EQ(out.phase, ArmingPhase::kFlying);
  EXPECT_TRUE(out.armed_event);
  EXPECT_TRUE(h.sent.empty());
}

TEST(Px4Arming, NoPx4IsAFault) {
  Harness h;
  h.in.status_seen = false;
  const ArmingOutput out = h.run(1.0);
  EXPECT_EQ(out.phase, ArmingPhase::kNoPx4);
  EXPECT_EQ(out.health, health::kFault);
}

TEST(Px4LandDetector, LandedOnlyAfterBeingLowAndSlowForTheHoldTime) {
  LandDetector d;
  d.set_ground(0.2);
  std::int64_t t = 0;
  auto feed = [&](double z, double v, double seconds) {
    bool landed = false;
    for (int i = 0; i < static_cast<int>(seconds * 100.0); ++i) {
      t += 10 * kMs;
      landed = d.update(t, {0.0, 0.0, z}, {0.0, 0.0, v});
    }
    return landed;
  };
  EXPECT_FALSE(feed(1.0, 0.0, 2.0));   // hovering
  EXPECT_FALSE(feed(0.3, -0.5, 2.0));  // low, descending fast
  EXPECT_FALSE(feed(0.3, 0.0, 0.5));   // low and slow, not yet long enough
  EXPECT_TRUE(feed(0.3, 0.0, 0.6));
  EXPECT_FALSE(feed(0.6, 0.0, 0.01));  // bounced up: not landed any more
}

}  // namespace
