// DecidedPlanner and Follower: a standby that applies the leader's decisions at their ticks
// computes the leader's setpoints bit for bit, whatever order the decisions and the
// setpoints arrive in, and goes on from the leader's plan when it takes over.

#include "coflow/planner/decided_planner.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "coflow/planner/offline.hpp"

namespace coflow::planner {
namespace {

scenario::Scenario course() {
  scenario::Scenario s;
  s.start_m = {0.0, 0.0};
  s.goal_m = {12.0, 0.0};
  s.constraints.v_max_mps = 0.8;
  s.constraints.kappa_max_per_m = 3.5;
  s.obstacles = {{{3.0, 0.1}, 0.3}, {{7.0, -0.6}, 0.35}};
  return s;
}

PlanFactory hpf(const scenario::Scenario& s) {
  PlannerConfig c = planner_config_from(s);
  c.dt_s = 0.01;
  return [c](const Eigen::Vector2d& start_m) {
    PlannerConfig from = c;
    from.start_m = start_m;
    return std::make_unique<HpfPlanner>(from);
  };
}

void expect_same(const Setpoint& a, const Setpoint& b) {
  ASSERT_EQ(a.t_s, b.t_s);
  ASSERT_EQ(a.position_m, b.position_m);
  ASSERT_EQ(a.velocity_mps, b.velocity_mps);
  ASSERT_EQ(a.acceleration_mps2, b.acceleration_mps2);
  ASSERT_EQ(a.kappa_per_m, b.kappa_per_m);
  ASSERT_EQ(a.status, b.status);
}

Decision obstacle(int id, const scenario::Scenario& s) {
  Decision d;
  d.kind = DecisionKind::kObstacle;
  d.obstacle_id = id;
  d.point_m = s.obstacles[static_cast<std::size_t>(id)].center_m;
  d.radius_m = scenario::inflated_radius_m(s, s.obstacles[static_cast<std::size_t>(id)]);
  return d;
}

Decision of(DecisionKind k, const Eigen::Vector2d& p = Eigen::Vector2d::Zero()) {
  Decision d;
  d.kind = k;
  d.point_m = p;
  return d;
}

// The leader: decisions at chosen ticks (an obstacle each, a hold and its release, a new
// plan from a point off the path), its setpoint of every tick and its log.
struct Flight {
  std::vector<Setpoint> setpoints;
  std::vector<std::uint32_t> applied;  // decisions applied by each tick's setpoint
  std::vector<Decision> log;
};

Flight lead(const scenario::Scenario& s, int ticks) {
  DecidedPlanner p(hpf(s), s.start_m);
  Flight f;
  for (int k = 0; k < ticks; ++k) {
    if (k == 40) p.apply(obstacle(0, s));
    if (k == 300) p.apply(of(DecisionKind::kHold));
    if (k == 420)
      p.apply(of(DecisionKind::kRestart,
                 p.plan().desired_position_m() + Eigen::Vector2d(0.004, -0.003)));
    if (k == 450) p.apply(of(DecisionKind::kRelease));
    if (k == 700) p.apply(obstacle(1, s));
    f.setpoints.push_back(p.step(0.01));
    f.applied.push_back(static_cast<std::uint32_t>(p.log().size()));
  }
  f.log = p.log();
  return f;
}

TEST(Follower, GivenTheLeadersDecisionsLateAndOutOfOrderThenItsPlanIsTheLeadersBitForBit) {
  const scenario::Scenario s = course();
  const Flight f = lead(s, 1500);
  ASSERT_EQ(f.log.size(), 5u);
  Follower follower(hpf(s), s.start_m, 0.01);
  EXPECT_FALSE(follower.forecast(0).has_value());
  // Each decision reaches the standby 0-12 ticks after the setpoint that confirms it, in a
  // seeded order; each setpoint is its copy's check.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> late(0, 12);
  std::vector<int> arrives;
  for (const Decision& d : f.log) arrives.push_back(static_cast<int>(d.plan_tick) + late(rng));
  for (int k = 0; k < static_cast<int>(f.setpoints.size()); ++k) {
    for (std::size_t i = f.log.size(); i-- > 0;) {
      if (arrives[i] == k) {
        ASSERT_TRUE(follower.take(f.log[i]));
      }
    }
    follower.confirmed(static_cast<std::uint64_t>(k), f.applied[static_cast<std::size_t>(k)]);
    if (follower.confirmed_tick() == static_cast<std::uint64_t>(k) + 1) {
      ASSERT_TRUE(follower.forecast(static_cast<std::uint64_t>(k)).has_value());
      expect_same(*follower.forecast(static_cast<std::uint64_t>(k)),
                  f.setpoints[static_cast<std::size_t>(k)]);
    }
  }
  EXPECT_EQ(follower.confirmed_tick(), f.setpoints.size());
  EXPECT_EQ(follower.applied(), 5u);
  EXPECT_GT(follower.waits(), 0u);  // some decisions did come after their setpoint
}

TEST(Follower, GivenNoNewDecisionThenItsForecastIsTheLeadersPlanAhead) {
  const scenario::Scenario s = course();
  const Flight f = lead(s, 1000);
  Follower follower(hpf(s), s.start_m, 0.01);
  for (const Decision& d : f.log) follower.take(d);
  follower.confirmed(500, f.applied[500]);
  // Ticks 501-600 decide nothing: the forecast steps a copy ahead, and the copy itself stays.
  for (std::uint64_t k : {501u, 537u, 600u}) expect_same(*follower.forecast(k), f.setpoints[k]);
  EXPECT_EQ(follower.confirmed_tick(), 501u);
  // Bounded: never more than kMaxAhead ticks past what was confirmed.
  expect_same(*follower.forecast(501 + 5 * Follower::kMaxAhead),
              f.setpoints[501 + Follower::kMaxAhead]);
}

// GIVEN the leader's decision of tick 700 (an obstacle taken in) here but every setpoint from
// tick 690 on lost WHEN the standby forecasts past it THEN the forecast has the obstacle, as
// the leader's plan had (a forecast without it would turn the team late).
TEST(Follower, GivenADecisionHereButItsSetpointsLostThenTheForecastAppliesItAtItsTick) {
  const scenario::Scenario s = course();
  const Flight f = lead(s, 1000);
  ASSERT_EQ(f.log.back().plan_tick, 700u);
  Follower follower(hpf(s), s.start_m, 0.01);
  for (const Decision& d : f.log) follower.take(d);
  follower.confirmed(689, f.applied[689]);
  EXPECT_EQ(follower.confirmed_tick(), 690u);
  EXPECT_EQ(follower.pending(), 1u);
  for (std::uint64_t k : {700u, 731u, 789u}) expect_same(*follower.forecast(k), f.setpoints[k]);
  // The copy itself stays where it was confirmed, the decision still pending.
  EXPECT_EQ(follower.confirmed_tick(), 690u);
  EXPECT_EQ(follower.pending(), 1u);
}

TEST(Follower, GivenATakeoverThenThePlanGoesOnAsTheLeadersWould) {
  const scenario::Scenario s = course();
  const Flight f = lead(s, 1400);
  Follower follower(hpf(s), s.start_m, 0.01);
  for (const Decision& d : f.log) {
    if (d.plan_tick <= 700) follower.take(d);
  }
  follower.confirmed(650, f.applied[650]);
  // The leader fell silent after tick 650; its decision of tick 700 had come, no setpoint
  // after 650 did. Taken over at tick 760: the plan is the leader's through the end.
  DecidedPlanner own = follower.take_over(760);
  EXPECT_EQ(own.tick(), 760u);
  EXPECT_EQ(own.log().size(), 5u);
  for (std::size_t k = 760; k < f.setpoints.size(); ++k)
    expect_same(own.step(0.01), f.setpoints[k]);
}

TEST(Follower, GivenAnotherLogUnderTheSameNumbersThenItIsRefused) {
  const scenario::Scenario s = course();
  Follower follower(hpf(s), s.start_m, 0.01);
  Decision d = obstacle(0, s);
  d.plan_tick = 10;
  ASSERT_TRUE(follower.take(d));
  EXPECT_TRUE(follower.take(d));  // a repeat
  Decision other = d;
  other.plan_tick = 11;
  EXPECT_FALSE(follower.take(other));
}

TEST(DecidedPlanner, GivenRepeatedDecisionsThenOnlyChangesAreLogged) {
  const scenario::Scenario s = course();
  DecidedPlanner p(hpf(s), s.start_m);
  EXPECT_TRUE(p.apply(obstacle(0, s)));
  EXPECT_FALSE(p.apply(obstacle(0, s)));  // known already
  EXPECT_FALSE(p.apply(of(DecisionKind::kRelease)));
  p.step(0.01);
  EXPECT_TRUE(p.apply(of(DecisionKind::kHold)));
  EXPECT_FALSE(p.apply(of(DecisionKind::kHold)));
  ASSERT_EQ(p.log().size(), 2u);
  EXPECT_EQ(p.log()[1].sequence, 1u);
  EXPECT_EQ(p.log()[1].plan_tick, 1u);
  ASSERT_TRUE(p.copy().has_value());
}

}  // namespace
}  // namespace coflow::planner
