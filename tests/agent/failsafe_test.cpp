// The failsafe supervisor: which faults it sees, when it changes mode, and what it flies.
#include "coflow/agent/failsafe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

namespace coflow::agent {
namespace {

constexpr double kDt = 0.005;
constexpr std::int64_t kDtNs = 5000000;

// Two agents; this is agent index 0. Every input is fresh unless a test stops it.
struct Bench {
  explicit Bench(FailsafeParams p = {}) : fs(p, 2, 0) {
    in.setpoint.position_m = {0.0, 0.0, 1.0};
    in.setpoint.velocity_mps = {0.8, 0.0, 0.0};
  }
  // One cycle; `leader`, `pose`, `peer` say which inputs arrived during it.
  const FailsafeOutput& cycle(bool leader = true, bool pose = true, bool peer = true) {
    in.now_ns += kDtNs;
    if (leader) {
      in.setpoint.position_m.x() += in.setpoint.velocity_mps.x() * kDt;
      in.setpoint_heard_ns = in.now_ns;
      ++in.setpoint_step;
    }
    if (pose) in.mocap_heard_ns = in.now_ns;
    if (peer) in.peer_heard_ns[1] = in.now_ns;
    return fs.step(in, kDt);
  }
  double t_s() const { return 1e-9 * static_cast<double>(in.now_ns); }
  Failsafe fs;
  FailsafeInputs in;
};

// Cycles from an input's last sample to the first cycle past its time-out.
int cycles_to_notice(double timeout_s) {
  return static_cast<int>(std::lround(timeout_s / kDt)) + 1;
}

// Wall clock: GIVEN two agents cruising on the same setpoints WHEN the leader goes silent
// and one agent notices 50 ms after the other (its process stalled) THEN both fly the same
// braking setpoint at every instant after, and brake to rest 3 v^2 / 4a beyond the last
// setpoint. Braking from the cycle each last flew the setpoint in (lockstep's rule), they
// stand apart by what a flew on after b stalled.
std::pair<double, double> braking_disagreement_and_travel(bool from_receipt) {
  FailsafeParams p;
  p.brake_from_receipt = from_receipt;
  Bench a(p);
  Bench b(p);
  for (int i = 0; i < 20; ++i) {
    a.cycle();
    b.cycle();
  }
  const Eigen::Vector3d last = a.in.setpoint.position_m;
  // a notices at the 21st cycle past the last setpoint (the 100 ms time-out); b stalls from
  // the 5th to the 30th (no cycle: nothing noticed) and notices at the 31st, 50 ms later.
  for (int i = 0; i < 30; ++i) a.cycle(false, true, true);
  for (int i = 0; i < 4; ++i) b.cycle(false, true, true);
  b.in.now_ns += 26 * kDtNs;
  double worst_m = 0.0;
  for (int i = 0; i < 400; ++i) {
    const auto& oa = a.cycle(false, true, true);
    const auto& ob = b.cycle(false, true, true);
    if (oa.self_braking && ob.self_braking)
      worst_m = std::max(worst_m, (oa.setpoint.position_m - ob.setpoint.position_m).norm());
  }
  EXPECT_EQ(a.fs.output().setpoint.velocity_mps.norm(), 0.0);
  return {worst_m, (a.fs.output().setpoint.position_m - last).norm()};
}

// (Wall clock: carried on for the setpoint's time-out, when the silence is noticed, then
// braked: v timeout + 3 v^2 / 4a beyond the last setpoint, the smoothstep ramp's distance.)
TEST(Failsafe, GivenAgentsNoticingASilentLeaderAtDifferentCyclesThenTheyBrakeAsOne) {
  const auto [apart_m, travel_m] = braking_disagreement_and_travel(true);
  EXPECT_LT(apart_m, 1e-12);
  const FailsafeParams p;
  EXPECT_NEAR(travel_m, 0.8 * p.setpoint_timeout_s + 0.75 * 0.8 * 0.8 / p.brake_decel_mps2, 1e-9);
  // Lockstep's rule, where every agent notices in the same tick: from the cycle each last
  // flew the setpoint in. a flew it 16 cycles (80 ms) longer than b, so their brakings run
  // up to ~0.8 m/s x 80 ms = 64 mm apart, less what braking takes off that.
  const auto [apart_per_cycle_m, travel_per_cycle_m] = braking_disagreement_and_travel(false);
  EXPECT_GT(apart_per_cycle_m, 0.015);
}

TEST(Failsafe, GivenNoInputsYetThenItHoldsWithNothingToFly) {
  Bench b;
  const auto& o = b.cycle(false, false, false);
  EXPECT_EQ(o.mode, FlightMode::kHold);
  EXPECT_EQ(o.faults, kFaultSetpoint | kFaultMocap | kFaultPeer);
  EXPECT_FALSE(o.have_setpoint);
}

TEST(Failsafe, GivenEveryInputAtStartupThenItIsNominalAtOnce) {
  Bench b;
  b.cycle(false, true, true);
  const auto& o = b.cycle();
  EXPECT_EQ(o.mode, FlightMode::kNominal);  // no resume delay before the first flight
  EXPECT_TRUE(o.changed);
  EXPECT_TRUE(o.have_setpoint);
  EXPECT_EQ(o.setpoint.position_m, b.in.setpoint.position_m);
}

TEST(Failsafe, GivenThePoseStreamNeverStartsThenItWaitsAndNeverLands) {
  FailsafeParams p;
  p.land_after_s = 0.5;
  Bench b(p);
  for (int i = 0; i < 400; ++i) b.cycle(true, false, true);
  EXPECT_EQ(b.fs.output().mode, FlightMode::kHold);
  EXPECT_EQ(b.fs.output().faults, kFaultMocap);
}

// GIVEN a team cruising at 0.8 m/s WHEN the leader's setpoints stop THEN the agent holds at
// the first cycle past the time-out and brakes to rest from the last setpoint.
TEST(Failsafe, GivenTheSetpointsStopThenItHoldsAfterTheTimeoutAndBrakesToRest) {
  Bench b;
  for (int i = 0; i < 20; ++i) b.cycle();
  const Eigen::Vector3d last = b.in.setpoint.position_m;
  const std::int64_t stopped_ns = b.in.now_ns;
  std::int64_t held_ns = -1;
  double prev_speed = 0.8;
  for (int i = 0; i < 400; ++i) {
    const auto& o = b.cycle(false, true, true);
    if (o.mode == FlightMode::kHold && held_ns < 0) {
      held_ns = b.in.now_ns;
      EXPECT_TRUE(o.self_braking);
      EXPECT_EQ(o.faults, kFaultSetpoint);
    }
    if (held_ns < 0) {
      EXPECT_EQ(o.mode, FlightMode::kNominal);
      continue;
    }
    const double speed = o.setpoint.velocity_mps.norm();
    EXPECT_LE(prev_speed - speed, b.fs.params().brake_decel_mps2 * kDt + 1e-12);
    EXPECT_LE(o.setpoint.acceleration_mps2.norm(), b.fs.params().brake_decel_mps2 + 1e-12);
    prev_speed = speed;
  }
  ASSERT_GE(held_ns, 0);
  // The first cycle at which the newest setpoint is older than its time-out (100 ms).
  EXPECT_EQ(held_ns - stopped_ns, cycles_to_notice(b.fs.params().setpoint_timeout_s) * kDtNs);
  const auto& o = b.fs.output();
  EXPECT_EQ(o.setpoint.velocity_mps.norm(), 0.0);
  const double travel = (o.setpoint.position_m - last).norm();
  EXPECT_NEAR(travel, 0.75 * 0.8 * 0.8 / b.fs.params().brake_decel_mps2, 0.01);
  EXPECT_EQ(o.setpoint.position_m.z(), last.z());
  const Eigen::Vector3d rest = o.setpoint.position_m;
  b.cycle(false, true, true);
  EXPECT_EQ(b.fs.output().setpoint.position_m, rest);
}

// A lossy link (Wi-Fi): GIVEN every input losing a fifth of its samples at random WHEN a
// long flight goes on THEN no hold, since no input is ever silent past its time-out; and
// GIVEN a gap just short of the time-out again and again THEN no hold either (a hold is an
// input gone, not a few packets lost: no flip-flop).
TEST(Failsafe, GivenALossyLinkThenNoInputSilentPastItsTimeOutMeansNoHold) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  std::uint64_t state = 12345;  // a seeded LCG: each input lost in one cycle of five
  auto lost = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (state >> 33) % 5 == 0;
  };
  for (int i = 0; i < 20'000; ++i) {
    const auto& o = b.cycle(!lost(), !lost(), !lost());
    ASSERT_EQ(o.mode, FlightMode::kNominal) << "cycle " << i;
  }
  const int gap = cycles_to_notice(b.fs.params().setpoint_timeout_s) - 2;  // 95 ms silent
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < gap; ++i)
      ASSERT_EQ(b.cycle(false, false, false).mode, FlightMode::kNominal);
    ASSERT_EQ(b.cycle().mode, FlightMode::kNominal);
  }
  // Past the time-out: it holds.
  for (int i = 0; i < gap + 2; ++i) b.cycle(false, true, true);
  EXPECT_EQ(b.fs.output().mode, FlightMode::kHold);
}

TEST(Failsafe, GivenTheLeaderReturnsWhereWeHeldThenItResumesAfterTheResumeDelay) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  b.in.setpoint.velocity_mps.setZero();  // a leader that had stopped anyway
  for (int i = 0; i < cycles_to_notice(b.fs.params().setpoint_timeout_s); ++i)
    b.cycle(false, true, true);
  ASSERT_EQ(b.fs.output().mode, FlightMode::kHold);
  int cycles = 0;
  while (b.cycle().mode != FlightMode::kNominal && cycles < 1000) ++cycles;
  EXPECT_EQ(cycles, 40);  // 0.2 s of fresh inputs at 5 ms
  EXPECT_FALSE(b.fs.output().self_braking);
}

TEST(Failsafe, GivenTheLeaderReturnsFarFromWhereWeHeldThenItKeepsHolding) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  for (int i = 0; i < 200; ++i) b.cycle(false, true, true);  // braked 0.32 m ahead
  b.in.setpoint.velocity_mps.setZero();
  for (int i = 0; i < 200; ++i) {
    const auto& o = b.cycle();
    ASSERT_EQ(o.mode, FlightMode::kHold);
    ASSERT_EQ(o.faults, kFaultSetpointJump);
    ASSERT_TRUE(o.self_braking);
  }
}

// GIVEN a peer that goes silent WHEN it returns THEN the agent holds while it is gone,
// braking on its own from the last setpoint the peer reported flying (as the peer, cut off,
// does from the last one it had), and resumes 0.2 s after it is back once the leader's
// setpoint is where it stopped (the leader moves there: planner_node.cpp); while the
// leader's setpoint is elsewhere it keeps holding.
TEST(Failsafe, GivenAPeerIsLostThenItBrakesFromTheSetpointItLastReportedAndResumesWhereItStopped) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  const std::int64_t peer_last_step = b.in.setpoint_step;
  const Eigen::Vector3d peer_last_position = b.in.setpoint.position_m;
  const std::int64_t peer_last_heard_ns = b.in.now_ns;
  b.in.peer_setpoint_step[1] = peer_last_step;
  int to_hold = 0;
  while (b.cycle(true, true, false).mode != FlightMode::kHold) ++to_hold;
  EXPECT_EQ(to_hold, cycles_to_notice(b.fs.params().peer_timeout_s) - 1);
  EXPECT_EQ(b.fs.output().faults, kFaultPeer);
  EXPECT_TRUE(b.fs.output().self_braking);
  EXPECT_EQ(b.fs.output().setpoint_step, peer_last_step);
  // Braking from the peer's last setpoint as of its receipt: where that one would be after
  // the smoothstep ramp (T = 1.5 v / a = 1.2 s) for the time since.
  const double ramp_s = 1.5 * 0.8 / 1.0;
  const double x = 1e-9 * static_cast<double>(b.in.now_ns - peer_last_heard_ns) / ramp_s;
  EXPECT_NEAR(b.fs.output().setpoint.position_m.x(),
              peer_last_position.x() + 0.8 * ramp_s * (x - x * x * x + 0.5 * x * x * x * x), 1e-9);
  // 1.5 s silent (braking takes 0.8 s; past land_after_s, 2 s, it would land).
  for (int i = 0; i < 300; ++i) EXPECT_EQ(b.cycle(true, true, false).mode, FlightMode::kHold);
  const Eigen::Vector3d stopped = b.fs.output().setpoint.position_m;
  EXPECT_EQ(b.fs.output().setpoint.velocity_mps.norm(), 0.0);
  EXPECT_NEAR(stopped.x(), peer_last_position.x() + 0.75 * 0.8 * 0.8 / 1.0, 1e-9);
  // The peer is back, the leader still elsewhere: holding (the jump), at rest.
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(b.cycle().mode, FlightMode::kHold);
    ASSERT_EQ(b.fs.output().setpoint.position_m, stopped);
  }
  // The leader moves to where the team stopped: 0.2 s later, nominal.
  b.in.setpoint.position_m = stopped;
  b.in.setpoint.velocity_mps.setZero();
  int to_resume = 0;
  while (b.cycle().mode != FlightMode::kNominal && to_resume < 1000) ++to_resume;
  EXPECT_EQ(to_resume, 40);
  EXPECT_FALSE(b.fs.output().self_braking);
}

// GIVEN a team that stopped a few centimetres from where the leader's setpoint comes back
// WHEN it resumes THEN it takes the leader's setpoint up over resume_blend_s from where it
// stopped, without a step, and flies exactly the leader's after.
TEST(Failsafe, GivenAResumeThenTheLeadersSetpointIsTakenUpFromWhereItStopped) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  b.in.operator_hold = true;
  for (int i = 0; i < 400; ++i) b.cycle(false, true, true);  // braked to rest
  const Eigen::Vector3d stopped = b.fs.output().setpoint.position_m;
  b.in.operator_hold = false;
  b.in.setpoint.velocity_mps.setZero();
  b.in.setpoint.position_m = stopped + Eigen::Vector3d(0.03, -0.01, 0.0);
  int cycles = 0;
  while (b.cycle().mode != FlightMode::kNominal && cycles < 1000) ++cycles;
  ASSERT_EQ(b.fs.output().mode, FlightMode::kNominal);
  EXPECT_NEAR((b.fs.output().setpoint.position_m - stopped).norm(), 0.0, 1e-12);
  Eigen::Vector3d prev = stopped;
  const int blend_cycles = static_cast<int>(std::lround(b.fs.params().resume_blend_s / kDt));
  for (int i = 0; i < blend_cycles; ++i) {
    const Eigen::Vector3d p = b.cycle().setpoint.position_m;
    // A smoothstep over 0.5 s of a 3.2 cm offset moves at most 1.5 x 3.2 cm / 0.5 s per second.
    EXPECT_LE((p - prev).norm(), 1.5 * 0.0317 / 0.5 * kDt + 1e-12) << i;
    prev = p;
  }
  EXPECT_EQ(b.cycle().setpoint.position_m, b.in.setpoint.position_m);
}

// GIVEN a peer cut off from the team (its link down: it loses its poses too, and lands on
// its own failsafe after land_after_s) WHEN it stays silent that long THEN this agent lands
// with it instead of holding above a payload it is being pulled down by; a peer back
// within land_after_s is only a hold.
TEST(Failsafe, GivenAPeerSilentForLandAfterThenItLandsWithIt) {
  FailsafeParams p;
  p.land_after_s = 1.0;
  p.brake_decel_mps2 = 2.0;  // at rest 0.6 s into the hold, before its peer comes back
  Bench b(p);
  for (int i = 0; i < 5; ++i) b.cycle();
  const std::int64_t last_heard_ns = b.in.now_ns;
  std::int64_t land_ns = -1;
  for (int i = 0; i < 400 && land_ns < 0; ++i) {
    const auto& o = b.cycle(true, true, false);
    if (o.mode == FlightMode::kLand) land_ns = b.in.now_ns;
  }
  ASSERT_GE(land_ns, 0);
  EXPECT_EQ(land_ns - last_heard_ns, 200 * kDtNs);  // 1 s after its last state
  for (int i = 0; i < 100; ++i) EXPECT_EQ(b.cycle().mode, FlightMode::kLand);  // latched

  Bench c(p);
  for (int i = 0; i < 5; ++i) c.cycle();
  for (int i = 0; i < 150; ++i) ASSERT_NE(c.cycle(true, true, false).mode, FlightMode::kLand);
  int to_resume = 0;
  // Its peer back within land_after_s: the leader (here at rest) is where it stopped.
  c.in.setpoint.velocity_mps.setZero();
  c.in.setpoint.position_m = c.fs.output().setpoint.position_m;
  while (c.cycle().mode != FlightMode::kNominal && to_resume < 1000) ++to_resume;
  EXPECT_EQ(to_resume, 40);
}

// GIVEN the pose stream going stale WHEN it stays stale THEN hold, then land after
// land_after_s, descending within the speed and acceleration limits to land_altitude_m;
// landing is latched.
TEST(Failsafe, GivenThePoseStreamStaysStaleThenItHoldsThenLandsAndStaysLanded) {
  FailsafeParams p;
  p.land_after_s = 1.0;
  p.land_altitude_m = 0.2;
  Bench b(p);
  for (int i = 0; i < 5; ++i) b.cycle();
  const std::int64_t lost_ns = b.in.now_ns;
  std::int64_t hold_ns = -1, land_ns = -1;
  double vz_prev = 0.0, z_prev = 1.0;
  b.in.setpoint.velocity_mps.setZero();
  for (int i = 0; i < 2000 && !b.fs.output().landed; ++i) {
    const auto& o = b.cycle(true, false, true);
    if (o.mode == FlightMode::kHold && hold_ns < 0) hold_ns = b.in.now_ns;
    if (o.mode == FlightMode::kLand && land_ns < 0) land_ns = b.in.now_ns;
    if (land_ns < 0) continue;
    const double vz = o.setpoint.velocity_mps.z();
    EXPECT_GE(vz, -p.land_speed_mps - 1e-12);
    EXPECT_LE(std::fabs(vz - vz_prev), p.land_accel_mps2 * kDt + 1e-12)
        << "z " << o.setpoint.position_m.z() << " landed " << o.landed;
    EXPECT_LE(o.setpoint.position_m.z(), z_prev + 1e-12);
    vz_prev = vz;
    z_prev = o.setpoint.position_m.z();
  }
  ASSERT_TRUE(b.fs.output().landed);
  EXPECT_EQ(hold_ns - lost_ns, cycles_to_notice(p.mocap_timeout_s) * kDtNs);
  // Stale since the first stale cycle (hold), land 1 s after it.
  EXPECT_EQ(land_ns - hold_ns, 200 * kDtNs);
  EXPECT_EQ(b.fs.output().setpoint.position_m.z(), 0.2);
  EXPECT_EQ(b.fs.output().setpoint.velocity_mps.z(), 0.0);
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(b.cycle().mode, FlightMode::kLand);  // pose back: still landed
  EXPECT_EQ(b.fs.output().setpoint.position_m.z(), 0.2);
}

TEST(Failsafe, GivenAPeerLandsThenItLandsToo) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  b.in.peer_mode[1] = FlightMode::kLand;
  EXPECT_EQ(b.cycle().mode, FlightMode::kLand);
  EXPECT_EQ(b.fs.output().faults, kFaultPeerLanding);
  EXPECT_FALSE(b.fs.output().land_by_operator);
  EXPECT_EQ(b.fs.output().land_faults, kFaultPeerLanding);
}

// GIVEN a cruising team WHEN a person sends LAND THEN the cause kept is the operator's, though
// the faults of later cycles are the peers' landing (each agent sees the others land).
TEST(Failsafe, GivenOperatorLandThenTheLandingsCauseStaysTheOperators) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  b.in.operator_land = true;
  EXPECT_EQ(b.cycle().mode, FlightMode::kLand);
  b.in.peer_mode[1] = FlightMode::kLand;
  for (int i = 0; i < 5; ++i) b.cycle();
  EXPECT_EQ(b.fs.output().faults, kFaultPeerLanding);
  EXPECT_TRUE(b.fs.output().land_by_operator);
  EXPECT_EQ(b.fs.output().land_faults, 0u);
}

// Two agents that each see the other hold must not hold each other forever.
TEST(Failsafe, GivenTwoAgentsThatSeeEachOtherHoldThenBothResume) {
  Failsafe a(FailsafeParams{}, 2, 0), c(FailsafeParams{}, 2, 1);
  FailsafeInputs ia, ic;
  std::int64_t now = 0;
  for (int i = 0; i < 100; ++i) {
    now += kDtNs;
    ia.now_ns = ic.now_ns = now;
    ia.setpoint_heard_ns = ic.setpoint_heard_ns = now;
    ia.mocap_heard_ns = ic.mocap_heard_ns = now;
    // a's peer (c) is silent for the first 20 cycles; both report their modes.
    ia.peer_heard_ns[1] = i < 20 ? -1 : now;
    ic.peer_heard_ns[0] = now;
    ia.peer_mode[1] = c.output().mode;
    ic.peer_mode[0] = a.output().mode;
    a.step(ia, kDt);
    c.step(ic, kDt);
  }
  EXPECT_EQ(a.output().mode, FlightMode::kNominal);
  EXPECT_EQ(c.output().mode, FlightMode::kNominal);
}

TEST(Failsafe, GivenBadParametersOrABadStepThenTheyAreRejected) {
  FailsafeParams p;
  EXPECT_EQ(validate(p), nullptr);
  p.setpoint_timeout_s = 0.0;
  EXPECT_STREQ(validate(p), "setpoint_timeout_s");
  p = {};
  p.land_altitude_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(validate(p), "land_altitude_m");
  Bench b;
  b.cycle();
  const FlightMode m = b.fs.output().mode;
  b.fs.step(b.in, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(b.fs.output().mode, m);
  char buf[64];
  EXPECT_STREQ(fault_names(kFaultSetpoint | kFaultPeer, buf, sizeof buf), "setpoint,peer");
  EXPECT_STREQ(fault_names(0, buf, sizeof buf), "none");
}

// GIVEN a cruising team WHEN a person sends HOLD, then GO, then LAND THEN it holds, resumes
// after the resume delay, and lands (latched, GO or not).
TEST(Failsafe, GivenOperatorHoldGoAndLandThenItObeysEach) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  b.in.operator_hold = true;
  EXPECT_EQ(b.cycle().mode, FlightMode::kHold);
  EXPECT_EQ(b.fs.output().faults, kFaultOperator);
  // Every agent brakes on its own from the team's last common setpoint (the leader moves to
  // where the team stopped before GO takes it on).
  EXPECT_TRUE(b.fs.output().self_braking);
  b.in.operator_hold = false;
  int to_resume = 0;
  while (b.cycle().mode != FlightMode::kNominal && to_resume < 1000) ++to_resume;
  EXPECT_EQ(to_resume, 40);  // 0.2 s of fresh inputs at 5 ms
  b.in.operator_land = true;
  EXPECT_EQ(b.cycle().mode, FlightMode::kLand);
  b.in.operator_land = false;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(b.cycle().mode, FlightMode::kLand);
}

// GIVEN a cruising team WHEN the onboard hardware reports anything but OK (PX4 failing safe, a
// servo not answering, the flight-controller bridge gone) THEN the agent holds at once with the
// fault `hardware`, and resumes after the resume delay once the hardware is OK again.
TEST(Failsafe, GivenTheOnboardHardwareIsNotOkThenItHoldsAndResumesWhenItIs) {
  Bench b;
  for (int i = 0; i < 5; ++i) b.cycle();
  for (const std::uint8_t health : {std::uint8_t{1}, std::uint8_t{3}}) {
    b.in.onboard_health = health;
    EXPECT_EQ(b.cycle().mode, FlightMode::kHold);
    EXPECT_EQ(b.fs.output().faults, kFaultHardware);
    char names[96];
    EXPECT_STREQ(fault_names(b.fs.output().faults, names, sizeof names), "hardware");
    b.in.onboard_health = 0;
    int to_resume = 0;
    while (b.cycle().mode != FlightMode::kNominal && to_resume < 1000) ++to_resume;
    EXPECT_EQ(to_resume, 40);  // 0.2 s of fresh inputs at 5 ms
  }
}

TEST(Failsafe, GivenOperatorLandBeforeTheTeamFlewThenItLands) {
  Bench b;
  b.in.operator_land = true;
  EXPECT_EQ(b.cycle(true, false, false).mode, FlightMode::kLand);
}

// GIVEN an agent started again in flight (restart: on-failure) WHEN it rejoins at the team's
// centroid while the leader's setpoint is still braking 1 m away THEN it holds there (never
// follows the leader's setpoint, as a first flight's start-up hold would), and resumes only
// once the leader's setpoint comes within resume_max_jump_m of it and every input stayed fresh
// for resume_after_s; a peer landing after that is followed (the team has flown).
TEST(Failsafe, GivenARestartedAgentThenItHoldsAtTheTeamUntilTheLeadersSetpointComesToIt) {
  Bench b;
  CentroidSetpoint team;
  team.position_m = {3.0, -1.0, 1.0};
  b.fs.rejoin(team, b.in.now_ns);
  b.in.setpoint.position_m = {4.0, -1.0, 1.0};
  b.in.setpoint.velocity_mps.setZero();
  for (int i = 0; i < 200; ++i) {
    const FailsafeOutput& o = b.cycle();
    ASSERT_EQ(o.mode, FlightMode::kHold) << i;
    ASSERT_TRUE(o.self_braking);
    ASSERT_EQ(o.setpoint.position_m, team.position_m) << i;
  }
  // The leader moved its setpoint to where the team stopped (within 3 cm of it).
  b.in.setpoint.position_m = {3.03, -1.0, 1.0};
  int nominal_after = -1;
  for (int i = 0; i < 200 && nominal_after < 0; ++i) {
    if (b.cycle().mode == FlightMode::kNominal) nominal_after = i;
  }
  EXPECT_EQ(nominal_after, cycles_to_notice(b.fs.params().resume_after_s) - 1);
  b.in.peer_mode[1] = FlightMode::kLand;
  EXPECT_EQ(b.cycle().mode, FlightMode::kLand);
}

}  // namespace
}  // namespace coflow::agent
