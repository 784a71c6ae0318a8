// Flow field: analytic oracles (uniform flow past a cylinder, paper-notes.md), the
// Jacobian against finite differences, non-penetration, and the absence of closed orbits.

#include "coflow/planner/flow_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "coflow/planner/planner.hpp"

namespace coflow::planner {
namespace {

constexpr ObstacleModel kModels[] = {ObstacleModel::kCircleTheorem, ObstacleModel::kPaperDoublet};

// A goal 1e7 m down +x makes the unit attraction uniform to ~|x|/1e7 near the origin:
// the field is then U = 1 past a cylinder of radius a at the origin.
FlowField uniform_past_cylinder(ObstacleModel model, double a) {
  FlowField f(Eigen::Vector2d(1e7, 0.0), model);
  f.add(0, Eigen::Vector2d::Zero(), a);
  return f;
}

TEST(FlowFieldOracle, GivenUniformFlowPastCylinderThenSurfaceIsAStreamlineWithSpeed2SinTheta) {
  for (ObstacleModel model : kModels) {
    const FlowField f = uniform_past_cylinder(model, 1.0);
    for (int i = 0; i < 36; ++i) {
      const double th = (i + 0.5) * M_PI / 18.0;
      const Eigen::Vector2d n(std::cos(th), std::sin(th));
      const Eigen::Vector2d v = f.direction(n);
      // Non-uniformity of the attraction is ~1e-7 here; 1e-6 leaves room for rounding.
      EXPECT_NEAR(v.dot(n), 0.0, 1e-6) << "theta " << th;
      EXPECT_NEAR(v.norm(), 2.0 * std::fabs(std::sin(th)), 1e-6) << "theta " << th;
    }
    EXPECT_NEAR(f.direction({-1.0, 0.0}).norm(), 0.0, 1e-6);  // stagnation points (+-a, 0)
    EXPECT_NEAR(f.direction({1.0, 0.0}).norm(), 0.0, 1e-6);
  }
}

TEST(FlowFieldOracle, GivenCrestHeightThenSpeedAndCurvatureMatchTheStreamFunction) {
  const double a = 1.0;
  const double expected_kappa[] = {0.68306, 0.41026, 0.2};  // paper-notes.md
  const double heights[] = {1.2, 1.5, 2.0};
  for (ObstacleModel model : kModels) {
    const FlowField f = uniform_past_cylinder(model, a);
    for (int i = 0; i < 3; ++i) {
      const double b = heights[i];
      const FieldSample s = f.evaluate({0.0, b});
      EXPECT_NEAR(s.direction.norm(), 1.0 + a * a / (b * b), 1e-6);
      const double kappa = std::fabs(streamline_curvature(s));
      EXPECT_NEAR(kappa, 2.0 * a * a / (b * (a * a + b * b)), 1e-6);
      EXPECT_NEAR(kappa, expected_kappa[i], 1e-5);  // the notes print 5 digits
    }
  }
}

TEST(FlowFieldOracle, GivenStreamlineFromUpstreamThenItsMaxCurvatureIsAtTheCrest) {
  // psi = y (1 - a^2 / r^2): the streamline cresting at b has psi = b - a^2 / b.
  const double a = 1.0;
  const double b = 1.5;
  const double psi = b - a * a / b;
  const double x0 = -12.0;
  double y0 = psi;
  for (int it = 0; it < 50; ++it) {  // Newton on y (1 - a^2/(x0^2 + y^2)) = psi
    const double r2 = x0 * x0 + y0 * y0;
    const double g = y0 * (1.0 - a * a / r2) - psi;
    const double dg = 1.0 - a * a / r2 + 2.0 * a * a * y0 * y0 / (r2 * r2);
    y0 -= g / dg;
  }
  for (ObstacleModel model : kModels) {
    const FlowField f = uniform_past_cylinder(model, a);
    const StreamlineTrace t = trace_streamline(f, {x0, y0}, 0, 0.002);
    ASSERT_TRUE(t.passed);
    // Midpoint steps of 2 mm: the peak is flat at the crest, so sampling error is
    // O(ds^2 kappa'') ~ 1e-5; streamline drift over ~14 m of midpoint steps ~1e-5.
    EXPECT_NEAR(t.max_kappa_per_m, 2.0 * a * a / (b * (a * a + b * b)), 2e-4);
    EXPECT_NEAR(t.min_clearance_m, b - a, 2e-4);
  }
}

TEST(FlowFieldJacobian, GivenRandomPointsThenAnalyticJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (ObstacleModel model : kModels) {
    FlowField f(Eigen::Vector2d(5.0, 1.0), model, 0.8);
    f.add(1, {0.0, 0.0}, 1.0);
    f.add(2, {2.5, 2.5}, 0.7);
    f.add(3, {3.0, -2.0}, 1.2);
    int checked = 0;
    while (checked < 500) {
      const Eigen::Vector2d p(u(rng), u(rng));
      if (f.clearance_m(p) < 0.05 || (p - f.goal_m()).norm() < 0.05) continue;
      const FieldSample s = f.evaluate(p);
      const double h = 1e-6;
      Eigen::Matrix2d fd;
      for (int j = 0; j < 2; ++j) {
        Eigen::Vector2d e = Eigen::Vector2d::Zero();
        e[j] = h;
        fd.col(j) = (f.direction(p + e) - f.direction(p - e)) / (2.0 * h);
      }
      // Central differences: truncation h^2 |F'''| (<~1e-6 at 5 cm from a surface) plus
      // rounding 1e-16 |F| / h; compare relative to the Jacobian's size.
      const double scale = 1.0 + s.jacobian.norm();
      EXPECT_LT((fd - s.jacobian).norm() / scale, 1e-5) << "at " << p.transpose();
      EXPECT_LT((f.direction(p) - s.direction).norm(), 1e-12);
      ++checked;
    }
  }
}

TEST(FlowFieldCircleTheorem, GivenGoalCloseBehindObstacleThenCircleStaysAStreamline) {
  // The paper's doublet assumes a uniform stream; the unit attraction converges on the
  // goal, so with the goal 0.8 m behind an obstacle of radius 1.3 m the doublet lets the
  // flow into the circle. The circle-theorem image keeps the circle a streamline.
  const Eigen::Vector2d goal(3.0 + 1.3 + 0.8, 0.0);
  double worst_inflow_doublet = 0.0;
  for (ObstacleModel model : kModels) {
    FlowField f(goal, model);
    f.add(0, {3.0, 0.1}, 1.3);
    for (int i = 0; i < 360; ++i) {
      const double th = i * M_PI / 180.0;
      const Eigen::Vector2d n(std::cos(th), std::sin(th));
      const Eigen::Vector2d p = Eigen::Vector2d(3.0, 0.1) + 1.3 * n;
      const double normal = f.direction(p).dot(n);
      if (model == ObstacleModel::kCircleTheorem) {
        EXPECT_NEAR(normal, 0.0, 1e-12) << "theta " << th;
      } else {
        worst_inflow_doublet = std::min(worst_inflow_doublet, normal);
      }
    }
  }
  EXPECT_LT(worst_inflow_doublet, -0.1);  // the paper's superposition does leak
}

TEST(FlowFieldOrbits, GivenObstacleOrientedDoubletsThenEveryStreamlineReachesTheGoal) {
  // A gradient-like field: phi grows along every path, no path winds round an obstacle.
  for (ObstacleModel model : kModels) {
    const Eigen::Vector2d goal(0.0, 0.0);
    FlowField f(goal, model);
    f.add(0, {-3.0, 0.3}, 1.0);
    f.add(1, {1.0, 3.0}, 0.8);
    f.add(2, {2.5, -2.5}, 1.1);
    for (int i = 0; i < 72; ++i) {
      // Half-step angles: 315 deg would start exactly on obstacle 2's axis, the
      // measure-zero head-on case that ends on its stagnation point (tested in planner).
      const double th = (i + 0.5) * M_PI / 36.0;
      Eigen::Vector2d p = 8.0 * Eigen::Vector2d(std::cos(th), std::sin(th));
      double phi = f.potential(p);
      double winding[3] = {0.0, 0.0, 0.0};
      bool reached = false;
      bool leaked = false;
      const double ds = 0.01;
      for (int k = 0; k < 4000 && !reached; ++k) {
        const Eigen::Vector2d v = f.direction(p);
        if (!(v.norm() > 1e-9)) break;  // on a stagnation point (measure zero)
        const Eigen::Vector2d q = p + 0.5 * ds * v.normalized();
        const Eigen::Vector2d next = p + ds * f.direction(q).normalized();
        for (int o = 0; o < 3; ++o) {
          const Eigen::Vector2d a = p - f.obstacle(static_cast<std::size_t>(o)).center_m;
          const Eigen::Vector2d b = next - f.obstacle(static_cast<std::size_t>(o)).center_m;
          winding[o] += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
        }
        p = next;
        // No clearance assertion here: with several obstacles each image reflects only the
        // goal, so a streamline that runs into a front stagnation point can dip a few mm
        // into the circle (VCC never picks those: their curvature is huge; the planner
        // tests hold the flown path outside). Exactness for one obstacle is tested above.
        // The paper doublet leaks (tested above); a leaked path is not followed further.
        const bool inside = f.clearance_m(p) < 0.0;
        if (inside && model == ObstacleModel::kPaperDoublet) {
          leaked = true;
          break;
        }
        const double phi_next = f.potential(p);
        if ((p - goal).norm() > f.fade_radius_m() && !inside) {
          EXPECT_GE(phi_next, phi - 1e-9) << "potential fell, start angle " << th;
        }
        phi = phi_next;
        reached = (p - goal).norm() < 0.02;
      }
      if (!leaked) {
        EXPECT_TRUE(reached) << "start angle " << th;
      }
      if (model == ObstacleModel::kCircleTheorem) {
        EXPECT_FALSE(leaked) << "start angle " << th;
      }
      for (double w : winding) EXPECT_LT(std::fabs(w), 2.0 * M_PI) << "start angle " << th;
    }
  }
}

// Circulation of v along a circle (centre m, radius rho), trapezoidal with 2000 points:
// zero for a gradient field when the loop encloses no singularity.
template <typename Field>
double circulation(const Field& v, const Eigen::Vector2d& m, double rho) {
  const int n = 2000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * M_PI * i / n;
    const Eigen::Vector2d p = m + rho * Eigen::Vector2d(std::cos(th), std::sin(th));
    const Eigen::Vector2d tangent(-std::sin(th), std::cos(th));
    sum += v(p).dot(tangent) * rho * 2.0 * M_PI / n;
  }
  return sum;
}

TEST(FlowFieldOrbits, GivenDoubletTurnedWithTheRobotThenTheFieldIsNoLongerAGradient) {
  // Issue item 1: orienting the doublet by the stream direction at the ROBOT makes
  // alpha depend on x, so the field has curl and no potential: nothing then excludes
  // closed orbits. Orienting it at the OBSTACLE keeps a potential (circulation 0 round
  // any loop free of singularities). For kCircleTheorem the potential's gradient is
  // F / |x - x_f| (F is that gradient times a positive scalar: the same streamlines).
  const Eigen::Vector2d goal(0.0, 0.0);
  const Eigen::Vector2d c(-3.0, 0.0);
  const double r = 1.0;
  const auto turned_with_robot = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d g = (goal - p).normalized();
    const std::complex<double> e(g.x(), g.y());
    const std::complex<double> z(p.x() - c.x(), p.y() - c.y());
    const std::complex<double> w1 = -r * r * e / (z * z);
    return Eigen::Vector2d(g.x() + w1.real(), g.y() - w1.imag());
  };
  FlowField doublet(goal, ObstacleModel::kPaperDoublet);
  doublet.add(0, c, r);
  FlowField circle(goal, ObstacleModel::kCircleTheorem);
  circle.add(0, c, r);
  const auto doublet_field = [&](const Eigen::Vector2d& p) { return doublet.direction(p); };
  const auto circle_gradient = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(circle.direction(p) / (p - goal).norm());
  };
  // Loops beside the obstacle, enclosing neither its centre, its image, nor the goal.
  for (const Eigen::Vector2d& m : {Eigen::Vector2d(-3.0, 1.8), Eigen::Vector2d(-1.6, -1.0)}) {
    const double rho = 0.5;
    const double turned = circulation(turned_with_robot, m, rho);
    // Trapezoidal rule on a smooth periodic integrand: error far below 1e-9.
    EXPECT_NEAR(circulation(doublet_field, m, rho), 0.0, 1e-9);
    EXPECT_NEAR(circulation(circle_gradient, m, rho), 0.0, 1e-9);
    EXPECT_GT(std::fabs(turned), 1e-3) << "loop at " << m.transpose();
  }
}

}  // namespace
}  // namespace coflow::planner
