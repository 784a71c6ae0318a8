// Planner: degenerate cases, arrival, online == offline, no allocation per step, filter.

#include "coflow/planner/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "coflow/planner/activation.hpp"
#include "coflow/planner/filter.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/testing/malloc_counter.hpp"

namespace coflow::planner {
namespace {

// The contracts.md example: one obstacle of 0.3 m at (3, 0.1), N = 2, grasp 1.2 m,
// robot 0.3 m, margin 0.1 m -> inflated radius 1.3 m.
scenario::Scenario single_obstacle() {
  scenario::Scenario s;
  s.start_m = {0.0, 0.0};
  s.goal_m = {6.0, 0.0};
  s.constraints.v_max_mps = 0.8;
  s.constraints.kappa_max_per_m = 2.5;
  s.obstacles.push_back({{3.0, 0.1}, 0.3});
  return s;
}

PlanResult plan(const scenario::Scenario& s, const PlannerConfig& base = {}) {
  return plan_offline(planner_config_from(s, base), world_obstacles_from(s), s.sensing_range_m,
                      300.0);
}

void expect_constraints(const scenario::Scenario& s, const PlanResult& r) {
  EXPECT_TRUE(r.reached) << r.failure;
  EXPECT_LE(r.max_speed_mps, s.constraints.v_max_mps * (1.0 + 1e-9));
  EXPECT_LE(r.max_kappa_per_m, s.constraints.kappa_max_per_m);
  EXPECT_GE(r.min_clearance_m, 0.0);
  EXPECT_GE(r.raw_min_clearance_m, 0.0);
}

TEST(Planner, GivenNoObstacleThenPathIsStraightAndArrivesAtRestInFiniteTime) {
  scenario::Scenario s = single_obstacle();
  s.obstacles.clear();
  const PlannerConfig c = planner_config_from(s);
  const PlanResult r = plan(s);
  expect_constraints(s, r);
  for (const PlanRow& row : r.rows) ASSERT_EQ(row.y_m, 0.0);
  EXPECT_EQ(r.replans, 0);
  EXPECT_LE(r.final_distance_m, c.arrival_tolerance_m);
  EXPECT_LE(r.final_speed_mps, c.arrival_speed_tolerance_mps);
  // Upper bound on the time: start region at the h_s(0) speed, cruise, the arrival
  // profile's exact duration, and the filter settling (the window plus the low-pass
  // decaying from at most the 6 m run to the tolerance).
  const double d = Planner(c).arrival_distance_m();
  const double v0 = c.c_s_mps * h_s(0.0, c.epsilon);
  const double bound = c.start_activation_radius_m / v0 + 6.0 / c.v_max_mps +
                       arrival_duration_s(c.v_max_mps, d) + c.filter_window_s +
                       c.filter_alpha_s * std::log(6.0 / c.arrival_tolerance_m);
  EXPECT_LT(r.arrival_time_s, bound);
}

TEST(Planner, GivenContractScenarioThenItBendsRoundTheObstacleWithinAllLimits) {
  const scenario::Scenario s = single_obstacle();
  const PlanResult r = plan(s);
  expect_constraints(s, r);
  EXPECT_EQ(r.replans, 1);
  EXPECT_EQ(r.streamline_changes, 1);  // the straight streamline is too sharp
  // The start lies right of the obstacle-goal axis (the obstacle is 0.1 m up), so
  // PlaneCheck sends it round the right: below 0.1 - 1.3 m where it passes x = 3.
  double y_at_obstacle = 0.0;
  for (const PlanRow& row : r.rows)
    if (std::fabs(row.x_m - 3.0) < 0.01) y_at_obstacle = row.y_m;
  EXPECT_LT(y_at_obstacle, 0.1 - 1.3);
}

TEST(Planner, GivenHeadOnObstacleThenTieBreaksToTheLeftInsteadOfStoppingOnStagnation) {
  scenario::Scenario s = single_obstacle();
  s.obstacles[0].center_m = {3.0, 0.0};  // on the start-goal line (erratum 6)
  const PlanResult r = plan(s);
  expect_constraints(s, r);
  double y_at_obstacle = 0.0;
  for (const PlanRow& row : r.rows)
    if (std::fabs(row.x_m - 3.0) < 0.01) y_at_obstacle = row.y_m;
  EXPECT_GT(y_at_obstacle, 1.3);  // passed on the left (+y)
}

TEST(Planner, GivenObstacleSensedAtTheStartThenItPlansFromRest) {
  scenario::Scenario s = single_obstacle();
  s.obstacles[0].center_m = {2.3, -0.2};  // 0.9 m from the inflated surface at t = 0
  ASSERT_FALSE(scenario::validate(s).has_value());
  const PlanResult r = plan(s);
  expect_constraints(s, r);
  EXPECT_EQ(r.replans, 1);
}

TEST(Planner, GivenObstacleNearTheGoalThenItStillArrives) {
  scenario::Scenario s = single_obstacle();
  s.obstacles[0].center_m = {5.0, 1.8};  // 0.76 m from the goal to the inflated surface
  ASSERT_FALSE(scenario::validate(s).has_value());
  const PlanResult r = plan(s);
  expect_constraints(s, r);
}

TEST(Planner, GivenGoalInsideARingOfObstaclesThenPlanningFailsWithAReason) {
  scenario::Scenario s = single_obstacle();
  s.obstacles.clear();
  s.team.robot_radius_m = 0.2;
  for (int i = 0; i < 8; ++i) {  // ring of radius 2.2 m round the goal, no gap to pass
    const double th = i * M_PI / 4.0;
    s.obstacles.push_back({s.goal_m + 2.2 * Eigen::Vector2d(std::cos(th), std::sin(th)), 0.1});
  }
  ASSERT_FALSE(scenario::validate(s).has_value());
  const PlanResult r = plan(s);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.status, Status::kFailed);
  EXPECT_FALSE(r.failure.empty());
  EXPECT_GE(r.min_clearance_m, 0.0);  // it stops before entering any
}

TEST(Planner, GivenSameMissionWhenSteppedOnlineThenPathEqualsOffline) {
  scenario::Scenario s = single_obstacle();
  s.obstacles.push_back({{7.5, -0.5}, 0.25});
  s.goal_m = {10.0, 0.0};
  const PlannerConfig c = planner_config_from(s);
  const std::vector<WorldObstacle> world = world_obstacles_from(s);
  const PlanResult offline = plan_offline(c, world, s.sensing_range_m, 300.0);
  ASSERT_TRUE(offline.reached);
  // Online: a separate "sensor" reports obstacles to the planner as a node would.
  Planner online(c);
  std::vector<bool> reported(world.size(), false);
  std::size_t k = 0;
  Eigen::Vector2d accel_before_mps2 = Eigen::Vector2d::Zero();
  for (; k < offline.rows.size(); ++k) {
    for (std::size_t i = 0; i < world.size(); ++i) {
      const double gap =
          (online.desired_position_m() - world[i].center_m).norm() - world[i].radius_m;
      if (!reported[i] && gap <= s.sensing_range_m) {
        reported[i] = true;
        EXPECT_TRUE(
            online.add_obstacle(world[i].id, world[i].center_m, world[i].inflated_radius_m));
      }
    }
    const Setpoint sp = online.step(c.dt_s);
    const PlanRow& row = offline.rows[k];
    ASSERT_EQ(sp.position_m.x(), row.x_m) << "tick " << k;
    ASSERT_EQ(sp.position_m.y(), row.y_m) << "tick " << k;
    ASSERT_EQ(sp.velocity_mps.x(), row.vx_mps) << "tick " << k;
    ASSERT_EQ(sp.kappa_per_m, row.kappa_per_m) << "tick " << k;
    // The jerk the agents feed forward: the backward difference of the acceleration.
    ASSERT_EQ(sp.jerk_mps3, (sp.acceleration_mps2 - accel_before_mps2) / c.dt_s) << "tick " << k;
    accel_before_mps2 = sp.acceleration_mps2;
  }
  EXPECT_EQ(online.status(), Status::kArrived);
}

TEST(Planner, GivenAKnownObstacleWhenSteppingThenNoHeapAllocation) {
  if (!coflow::testing::malloc_counter_available())
    GTEST_SKIP() << "no allocation counter in sanitizer builds";
  const scenario::Scenario s = single_obstacle();
  const PlannerConfig c = planner_config_from(s);
  Planner p(c);
  ASSERT_TRUE(p.add_obstacle(0, {3.0, 0.1}, 1.3));
  coflow::testing::arm_malloc_counter();
  for (int k = 0; k < 3000; ++k) p.step(c.dt_s);
  EXPECT_EQ(coflow::testing::disarm_malloc_counter(), 0);
  EXPECT_FALSE(p.add_obstacle(0, {3.0, 0.1}, 1.3));  // known id: not new
}

TEST(Planner, GivenBadInputsThenItFailsSafely) {
  PlannerConfig c;
  c.v_max_mps = -1.0;
  Planner bad(c);
  EXPECT_EQ(bad.status(), Status::kFailed);
  EXPECT_EQ(bad.failure(), FailureReason::kBadConfig);
  EXPECT_EQ(bad.step(0.01).status, Status::kFailed);

  Planner p(PlannerConfig{});
  const Setpoint first = p.step(0.01);
  const Setpoint again = p.step(std::nan(""));  // ignored: returns the last setpoint
  EXPECT_EQ(again.t_s, first.t_s);
  EXPECT_EQ(p.step(-0.01).t_s, first.t_s);
  EXPECT_FALSE(p.add_obstacle(5, {1.0, std::nan("")}, 1.0));
}

TEST(Planner, GivenArrivalThenBrakingKeepsAccelerationAndJerkBounds) {
  scenario::Scenario s = single_obstacle();
  s.obstacles.clear();
  PlannerConfig base;
  base.max_accel_mps2 = 0.4;
  base.max_jerk_mps3 = 0.6;
  const PlannerConfig c = planner_config_from(s, base);
  Planner p(c);
  Eigen::Vector2d a_prev = Eigen::Vector2d::Zero();
  double a_max = 0.0;
  double j_max = 0.0;
  bool braking = false;
  for (int k = 0; k < 30000 && p.status() != Status::kArrived; ++k) {
    const Setpoint sp = p.step(c.dt_s);
    if (sp.status == Status::kArriving) {
      if (braking) j_max = std::max(j_max, (sp.acceleration_mps2 - a_prev).norm() / c.dt_s);
      a_max = std::max(a_max, sp.acceleration_mps2.norm());
      braking = true;
    }
    a_prev = sp.acceleration_mps2;
  }
  ASSERT_EQ(p.status(), Status::kArrived);
  // The filter is a convex combination of raw steps, so it keeps the raw profile's
  // bounds; the raw profile meets them by the choice of the braking distance.
  EXPECT_LE(a_max, c.max_accel_mps2);
  EXPECT_LE(j_max, c.max_jerk_mps3);
  EXPECT_GT(a_max, 0.3 * c.max_accel_mps2);  // it did brake
}

TEST(Filter, GivenStepsWithinASpeedThenFilteredStepsStayWithinIt) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TrajectoryFilter f;
  f.reset({0.0, 0.0}, 50, 0.5);
  Eigen::Vector2d x(0.0, 0.0);
  Eigen::Vector2d prev = f.output();
  const double step = 0.008;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector2d d(u(rng), u(rng));
    x += step * d.normalized();
    const Eigen::Vector2d out = f.push(x, 0.01);
    ASSERT_LE((out - prev).norm(), step * (1.0 + 1e-9));
    prev = out;
  }
}

TEST(Filter, GivenAStepInputThenMovingAverageThenLowPassResponse) {
  TrajectoryFilter f;
  const int window = 10;
  const double dt = 0.01;
  const double alpha = 0.05;
  f.reset({0.0, 0.0}, window, alpha);
  const double beta = dt / (alpha + dt);
  double expected = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const double mean = std::min(k, window) / static_cast<double>(window);
    expected += beta * (mean - expected);
    EXPECT_NEAR(f.push({1.0, 0.0}, dt).x(), expected, 1e-12);
  }
}

// GIVEN a cruising leader WHEN the team asks it to hold THEN it brakes to rest on its path
// within max_accel, rests there (a hold is not a stall) as long as asked, and on release
// goes on to arrive.
TEST(Planner, GivenAHoldWhileCruisingThenItBrakesToRestAndResumesToArrive) {
  scenario::Scenario s = single_obstacle();
  s.obstacles.clear();
  const PlannerConfig c = planner_config_from(s, PlannerConfig{});
  Planner p(c);
  for (int k = 0; k < 2000 && p.status() != Status::kCruising; ++k) p.step(c.dt_s);
  for (int k = 0; k < 100; ++k) p.step(c.dt_s);
  ASSERT_EQ(p.status(), Status::kCruising);
  p.set_hold(true);
  double a_max = 0.0;
  Setpoint sp;
  const int ramp_ticks = static_cast<int>(std::ceil(1.5 * c.v_max_mps / c.max_accel_mps2 / c.dt_s));
  // The raw point rests after the ramp; the filter's moving average then its low pass
  // (time constant alpha) settle: 10 alpha leave e^-10 of the speed.
  const int settle_ticks =
      ramp_ticks +
      static_cast<int>(std::ceil((c.filter_window_s + 10.0 * c.filter_alpha_s) / c.dt_s));
  for (int k = 0; k < settle_ticks; ++k) {
    sp = p.step(c.dt_s);
    a_max = std::max(a_max, sp.acceleration_mps2.norm());
    EXPECT_EQ(sp.status, Status::kHolding);
  }
  EXPECT_LT(sp.velocity_mps.norm(), 1e-4 * c.v_max_mps);
  EXPECT_LE(a_max, c.max_accel_mps2 * 1.01);  // the filter averages raw steps: no overshoot
  EXPECT_GT(a_max, 0.5 * c.max_accel_mps2);   // it did brake
  const Eigen::Vector2d rest = sp.position_m;
  for (int k = 0; k < static_cast<int>(3.0 * c.stall_time_s / c.dt_s); ++k) sp = p.step(c.dt_s);
  EXPECT_EQ(p.status(), Status::kHolding);
  EXPECT_LT((sp.position_m - rest).norm(), 1e-4);
  p.set_hold(false);
  for (int k = 0; k < 30000 && p.status() != Status::kArrived; ++k) p.step(c.dt_s);
  EXPECT_EQ(p.status(), Status::kArrived);
  EXPECT_EQ(p.failure(), FailureReason::kNone);
}

}  // namespace
}  // namespace coflow::planner
