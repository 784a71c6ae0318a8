// Moving obstacles (issue #29, docs/planner.md "Moving obstacles"): the carrier velocity,
// the planner's flow relative to each moving obstacle, and the velocity estimate from
// sightings. The property test flies seeded crossings and checks, at every tick, that
// the raw centroid never enters the planner's moving circle, the flown one never enters
// the sensed inflated circle and v_max holds; and how many reach the goal within kappa_max.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "coflow/planner/activation.hpp"
#include "coflow/planner/flow_field.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/planner/planner.hpp"
#include "coflow/planner/sighting_velocity.hpp"

namespace coflow::planner {
namespace {

TEST(MovingFlowField, CarrierIsTheObstacleVelocityOnItsCircleAndZeroBeyondItsBand) {
  FlowField f({6.0, 0.0});
  ASSERT_TRUE(f.add_moving(0, {3.0, 0.0}, 1.0, {0.0, 0.4}, 0.2));
  EXPECT_TRUE(f.any_moving());
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * M_PI * k / 16.0;
    const Eigen::Vector2d n(std::cos(a), std::sin(a));
    const Eigen::Vector2d on = Eigen::Vector2d(3.0, 0.0) + 1.0 * n;
    EXPECT_NEAR((f.carrier_velocity(on) - Eigen::Vector2d(0.0, 0.4)).norm(), 0.0, 1e-12);
    // The field is tangent there, so s F/|F| + u moves with the circle: relative to it,
    // the motion has no normal component.
    const Eigen::Vector2d dir = f.direction(on);
    EXPECT_NEAR(dir.dot(n), 0.0, 1e-9 * dir.norm() + 1e-12) << a;
    EXPECT_EQ(f.carrier_velocity(Eigen::Vector2d(3.0, 0.0) + 2.01 * n), Eigen::Vector2d::Zero());
    // Half-way through the band: 1 - h_g(1/2) = 1/2 of it.
    EXPECT_NEAR(f.carrier_velocity(Eigen::Vector2d(3.0, 0.0) + 1.5 * n).y(), 0.2, 1e-12);
  }
}

TEST(MovingFlowField, CarrierIsEachObstacleVelocityOnItsCircleWhereBandsOverlap) {
  // Two moving circles 0.6 m apart (each in the other's band) and a static one close by:
  // on each circle the carrier is exactly that obstacle's velocity (0 on the static one),
  // which an average of the bands' velocities is not.
  FlowField f({8.0, 0.0});
  ASSERT_TRUE(f.add_moving(0, {3.0, 0.0}, 1.0, {0.0, 0.4}, 0.2));
  ASSERT_TRUE(f.add_moving(1, {5.6, 0.0}, 1.0, {-0.3, -0.1}, 0.2));
  ASSERT_TRUE(f.add(2, {4.3, 2.0}, 0.6));
  const Eigen::Vector2d u0(0.0, 0.4);
  const Eigen::Vector2d u1(-0.3, -0.1);
  int shared = 0;  // points of a circle inside another's band
  for (int k = 0; k < 64; ++k) {
    const double a = 2.0 * M_PI * k / 64.0;
    const Eigen::Vector2d n(std::cos(a), std::sin(a));
    const Eigen::Vector2d on0 = Eigen::Vector2d(3.0, 0.0) + 1.0 * n;
    const Eigen::Vector2d on1 = Eigen::Vector2d(5.6, 0.0) + 1.0 * n;
    const Eigen::Vector2d on2 = Eigen::Vector2d(4.3, 2.0) + 0.6 * n;
    if ((on0 - Eigen::Vector2d(5.6, 0.0)).norm() < 2.0) ++shared;
    EXPECT_LT((f.carrier_velocity(on0) - u0).norm(), 1e-9) << a;
    EXPECT_LT((f.carrier_velocity(on1) - u1).norm(), 1e-9) << a;
    EXPECT_LT(f.carrier_velocity(on2).norm(), 1e-9) << a;
    // Just off circle 0 (1 mm) the other obstacles' shares are small: u is within
    // a few mm/s of u0 (the flow point is carried with circle 0 as it nears it).
    const Eigen::Vector2d near0 = Eigen::Vector2d(3.0, 0.0) + 1.001 * n;
    EXPECT_LT((f.carrier_velocity(near0) - u0).norm(), 5e-3) << a;
  }
  EXPECT_GT(shared, 0);
  // Half-way between the two moving circles (0.3 m from each) both share equally.
  const Eigen::Vector2d mid(4.3, 0.0);
  const double w = 1.0 - h_g(0.3);
  EXPECT_LT((f.carrier_velocity(mid) - 0.5 * w * (u0 + u1)).norm(), 1e-12);
}

TEST(MovingFlowField, MovesWithItsClockAndStaticFieldsDoNot) {
  FlowField f({6.0, 0.0});
  ASSERT_TRUE(f.add(0, {3.0, 2.0}, 1.0));
  ASSERT_TRUE(f.add_moving(1, {3.0, -3.0}, 1.0, {0.0, 0.5}, 0.0));
  const KnownObstacle still = f.obstacle(0);
  f.set_time(4.0);
  EXPECT_EQ(f.obstacle(0).center_m, still.center_m);
  EXPECT_NEAR((f.obstacle(1).center_m - Eigen::Vector2d(3.0, -1.0)).norm(), 0.0, 1e-12);
  // The image and stream direction follow the centre (the circle stays a streamline).
  const Eigen::Vector2d to_goal = Eigen::Vector2d(6.0, 0.0) - f.obstacle(1).center_m;
  EXPECT_NEAR((f.obstacle(1).stream_dir - to_goal.normalized()).norm(), 0.0, 1e-12);
  // A zero velocity is a static obstacle, bit for bit.
  FlowField a({6.0, 0.0});
  FlowField b({6.0, 0.0});
  a.add(0, {3.0, 0.1}, 1.3);
  b.add_moving(0, {3.0, 0.1}, 1.3, {0.0, 0.0}, 0.0);
  EXPECT_FALSE(b.any_moving());
  const Eigen::Vector2d p(1.0, 0.4);
  EXPECT_EQ(a.direction(p), b.direction(p));
  EXPECT_EQ(b.carrier_velocity(p), Eigen::Vector2d::Zero());
}

TEST(MovingPlanner, ZeroVelocityIsTheStaticPlanBitForBit) {
  PlannerConfig c;
  Planner a(c);
  Planner b(c);
  for (int k = 0; k < 4000; ++k) {
    if (k == 100) {
      a.add_obstacle(0, {3.0, 0.1}, 1.3);
      b.add_moving_obstacle(0, {3.0, 0.1}, 1.3, {0.0, 0.0});
    }
    const Setpoint sa = a.step(c.dt_s);
    const Setpoint sb = b.step(c.dt_s);
    ASSERT_EQ(sa.position_m, sb.position_m) << k;
    ASSERT_EQ(sa.kappa_per_m, sb.kappa_per_m) << k;
  }
}

TEST(MovingPlanner, RejectsBadVelocityWithoutChangingAnything) {
  PlannerConfig c;
  Planner p(c);
  EXPECT_FALSE(p.add_moving_obstacle(0, {3.0, 0.0}, 1.3, {std::nan(""), 0.0}));
  EXPECT_FALSE(p.add_moving_obstacle(0, {3.0, 0.0}, 1.3, {0.0, INFINITY}));
  EXPECT_EQ(p.field().size(), 0u);
  EXPECT_NE(p.status(), Status::kFailed);
}

TEST(MovingPlanner, HeldTeamIsPushedAheadOfAnObstacleInsteadOfEnteringIt) {
  // A held team rests on its path (speed 0: the flow alone cannot move it) while an
  // obstacle walks straight at it. The barrier (Planner::keep_out) moves the raw centroid
  // out of the way at the obstacle's speed: it never enters the planner's circle, v_max
  // holds and the planner does not fail. Without it the raw point would stay put and the
  // step into the circle would be refused (kEnteredObstacle).
  PlannerConfig c;
  Planner p(c);
  for (int k = 0; k < 300; ++k) p.step(c.dt_s);  // 3 s: cruising
  p.set_hold(true);
  for (int k = 0; k < 400; ++k) p.step(c.dt_s);  // 4 s: at rest (the ramp takes 2.4 s)
  ASSERT_EQ(p.speed_factor(), 0.0);
  const Eigen::Vector2d at = p.desired_position_m();
  const Eigen::Vector2d u(0.0, -0.3);
  ASSERT_TRUE(p.add_moving_obstacle(0, at + Eigen::Vector2d(0.0, 2.5), 0.8, u));
  ASSERT_NE(p.status(), Status::kFailed) << to_string(p.failure());
  double moved_m = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s: the obstacle walks 6 m
    const Eigen::Vector2d before = p.desired_position_m();
    const Setpoint sp = p.step(c.dt_s);
    ASSERT_NE(p.status(), Status::kFailed) << k << " " << to_string(p.failure());
    const KnownObstacle& o = p.field().obstacle(0);
    ASSERT_GE((p.desired_position_m() - o.center_m).norm() - o.radius_m, 0.0) << k;
    ASSERT_LE((p.desired_position_m() - before).norm(), c.v_max_mps * c.dt_s * (1.0 + 1e-9)) << k;
    ASSERT_LE(sp.velocity_mps.norm(), c.v_max_mps * (1.0 + 1e-9)) << k;
    moved_m = std::max(moved_m, (p.desired_position_m() - at).norm());
  }
  EXPECT_GT(moved_m, 3.0);  // it was carried, not left where it was
}

TEST(MovingPlanner, BarrierRateMustBePositive) {
  PlannerConfig c;
  c.moving_barrier_rate_per_s = 0.0;
  EXPECT_STREQ(validate_config(c), "moving_barrier_rate");
  c.moving_barrier_rate_per_s = std::nan("");
  EXPECT_STREQ(validate_config(c), "moving_barrier_rate");
}

// One crossing of the straight line (0, 0) -> (8, 0): at x along it, angle a to it, speed
// u, reaching the line when the team would (flying straight at v_max), give or take dt.
struct Crossing {
  double along_m, angle_rad, speed_mps, offset_s;
};

WorldObstacle crossing_obstacle(const Crossing& x, double v_max) {
  WorldObstacle o;
  o.id = 0;
  o.radius_m = 0.3;
  o.inflated_radius_m = 1.3;
  o.velocity_mps = x.speed_mps * Eigen::Vector2d(std::cos(x.angle_rad), std::sin(x.angle_rad));
  const double t_cross = x.along_m / v_max + 1.9 * v_max + x.offset_s;
  o.center_m = Eigen::Vector2d(x.along_m, 0.0) - t_cross * o.velocity_mps;
  return o;
}

TEST(MovingPlanner, CentroidStaysOutsideTheMovingInflatedCircleOnSeededCrossings) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PlannerConfig c;  // v_max 0.8, kappa_max 2.5, the paper's filter
  c.goal_m = {8.0, 0.0};
  int succeeded = 0;  // reached, kappa_max held
  std::ostringstream not_ok;
  int flown = 0;
  constexpr int kCases = 40;
  for (int n = 0; flown < kCases && n < 20 * kCases; ++n) {
    const Crossing x{2.5 + 3.0 * u(rng), (u(rng) < 0.5 ? 1.0 : -1.0) * (0.25 + 0.5 * u(rng)) * M_PI,
                     0.1 + 0.4 * u(rng), (2.0 * u(rng) - 1.0) * 3.0};
    const WorldObstacle o = crossing_obstacle(x, c.v_max_mps);
    // Start and goal must not be under its track.
    const Eigen::Vector2d d = o.velocity_mps.normalized();
    const auto off_track = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d r = p - o.center_m;
      return std::fabs(r.x() * d.y() - r.y() * d.x()) > o.inflated_radius_m + 1.0;
    };
    if (!off_track(c.start_m) || !off_track(c.goal_m)) continue;
    Planner p(c);
    double t = 0.0;
    double margin = 0.0;
    bool arrived = false;
    double max_kappa = 0.0;
    for (int k = 0; k < 12000 && !arrived; ++k) {
      sense_obstacles(p, {o}, 2.0, t);
      if (p.field().size() > 0) margin = p.moving_margin_m(o.velocity_mps);
      const Setpoint sp = p.step(c.dt_s);
      // The raw centroid at the step's end against the circle there; the flown one at
      // the step's start against the sensed circle then.
      t += c.dt_s;
      const double raw = (p.desired_position_m() - o.center_at(t)).norm() - o.inflated_radius_m;
      ASSERT_GE(raw, margin - 1e-6) << "case " << n << " t " << t << " " << to_string(p.failure());
      ASSERT_GE((sp.position_m - o.center_at(sp.t_s)).norm() - o.inflated_radius_m, 0.0)
          << "case " << n << " t " << sp.t_s;
      ASSERT_LE(sp.velocity_mps.norm(), c.v_max_mps * (1.0 + 1e-9)) << "case " << n;
      ASSERT_NE(p.failure(), FailureReason::kEnteredObstacle) << "case " << n;
      if (sp.velocity_mps.norm() >= c.kappa_min_speed_mps)
        max_kappa = std::max(max_kappa, std::fabs(sp.kappa_per_m));
      arrived = sp.status == Status::kArrived;
      if (sp.status == Status::kFailed) break;
    }
    ++flown;
    if (arrived && max_kappa <= c.kappa_max_per_m) ++succeeded;
    if (!arrived || max_kappa > c.kappa_max_per_m)
      not_ok << " case " << n << " (" << to_string(p.failure()) << ", max kappa " << max_kappa
             << ")";
  }
  ASSERT_EQ(flown, kCases);
  // Clearance and v_max held at every tick above, in every case (0.8 m/s against at most
  // 0.5 m/s). Reaching the goal within kappa_max too is not guaranteed by the construction:
  // 38 of these 40 do (the other two reach the goal with a curvature excess after a
  // head-on approach in the obstacle's frame, docs/planner.md "Moving obstacles").
  EXPECT_GE(succeeded, 38) << "not succeeded:" << not_ok.str();
}

TEST(SightingVelocity, LeastSquaresSlopeOfSightings) {
  SightingVelocity v;
  Eigen::Vector2d est;
  EXPECT_FALSE(v.estimate(&est));
  v.add(10.0, {1.0, 2.0});
  EXPECT_FALSE(v.estimate(&est)) << "one sighting";
  v.add(10.05, {1.01, 1.99});
  EXPECT_FALSE(v.estimate(&est)) << "span below 0.2 s";
  for (int k = 2; k < 12; ++k)
    v.add(10.0 + 0.05 * k, Eigen::Vector2d(1.0, 2.0) + 0.05 * k * Eigen::Vector2d(0.2, -0.2));
  ASSERT_TRUE(v.estimate(&est));
  EXPECT_NEAR(est.x(), 0.2, 1e-9);
  EXPECT_NEAR(est.y(), -0.2, 1e-9);
  EXPECT_EQ(v.dropped(), 0);
}

TEST(SightingVelocity, NoisySightingsStillGiveTheVelocity) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.005);  // 5 mm, a motion-capture marker
  SightingVelocity v;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    v.add(t, Eigen::Vector2d(0.3 * t + noise(rng), -0.1 * t + noise(rng)));
  }
  Eigen::Vector2d est;
  ASSERT_TRUE(v.estimate(&est));
  // The last 16 over 1.5 s: the slope's standard error is about 0.005 / (1.5 * 1.2) m/s.
  EXPECT_NEAR(est.x(), 0.3, 0.015);
  EXPECT_NEAR(est.y(), -0.1, 0.015);
}

TEST(SightingVelocity, BadSightingsAreDroppedAndCounted) {
  SightingVelocity v(5.0, 0.2);
  EXPECT_TRUE(v.add(0.0, {0.0, 0.0}));
  EXPECT_FALSE(v.add(std::nan(""), {0.1, 0.0}));
  EXPECT_FALSE(v.add(0.1, {std::nan(""), 0.0}));
  EXPECT_FALSE(v.add(0.1, {INFINITY, 0.0}));
  EXPECT_FALSE(v.add(0.0, {0.1, 0.0})) << "same time";
  EXPECT_FALSE(v.add(-1.0, {0.1, 0.0})) << "earlier";
  EXPECT_FALSE(v.add(0.1, {10.0, 0.0})) << "100 m/s jump";
  EXPECT_EQ(v.dropped(), 6);
  EXPECT_EQ(v.kept(), 1);
  EXPECT_TRUE(v.add(0.5, {0.1, 0.0}));
  Eigen::Vector2d est;
  ASSERT_TRUE(v.estimate(&est));
  EXPECT_NEAR(est.x(), 0.2, 1e-12);
  EXPECT_NEAR(est.y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace coflow::planner
