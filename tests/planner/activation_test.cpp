// Activation functions (23)-(24) and the finite-time arrival profile that replaces h_g.

#include "coflow/planner/activation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace coflow::planner {
namespace {

// Central difference; h = 1e-5 keeps truncation (~h^2 f''') and rounding (~1e-16/h)
// below 1e-9 for these polynomials.
template <typename F>
double derivative(F f, double x) {
  const double h = 1e-5;
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

TEST(Activation, HgMatchesItsBoundaryConditions) {
  EXPECT_DOUBLE_EQ(h_g(0.0), 0.0);
  EXPECT_DOUBLE_EQ(h_g(1.0), 1.0);
  EXPECT_DOUBLE_EQ(h_g(0.5), 0.5);  // odd symmetry about (0.5, 0.5)
  EXPECT_NEAR(h_g_derivative(0.0), 0.0, 1e-12);
  EXPECT_NEAR(h_g_derivative(1.0), 0.0, 1e-12);
  for (double x : {0.1, 0.3, 0.7, 0.9})
    EXPECT_NEAR(h_g_derivative(x), derivative([](double a) { return h_g(a); }, x), 1e-8);
  EXPECT_DOUBLE_EQ(h_g(-1.0), 0.0);  // clamped outside [0, 1]
  EXPECT_DOUBLE_EQ(h_g(2.0), 1.0);
}

TEST(Activation, HsStartsAboveZeroSoTheRobotLeavesTheStart) {
  const double eps = 0.1;
  EXPECT_DOUBLE_EQ(h_s(0.0, eps), eps / (1.0 + eps));
  EXPECT_DOUBLE_EQ(h_s(1.0, eps), 1.0);
  EXPECT_NEAR(derivative([eps](double a) { return h_s(a, eps); }, 1e-4), 0.0, 1e-6);
}

TEST(Activation, ArrivalProfileHasHgEndValuesButFiniteTime) {
  EXPECT_DOUBLE_EQ(arrival_profile(0.0), 0.0);
  EXPECT_DOUBLE_EQ(arrival_profile(1.0), 1.0);
  EXPECT_NEAR(derivative([](double a) { return arrival_profile(a); }, 1.0 - 1e-5), 0.0, 1e-4);
  // integral_0^1 (2x - x^2)^(-2/3) dx; with x = w^3 the integrand 3 (2 - w^3)^(-2/3) is
  // smooth, so Simpson with 1000 panels is exact to ~1e-12.
  const int n = 1000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = static_cast<double>(i) / n;
    const double f = 3.0 * std::pow(2.0 - w * w * w, -2.0 / 3.0);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0)) * f;
  }
  const double integral = sum / (3.0 * n);
  EXPECT_NEAR(arrival_duration_s(1.0, 1.0), integral, 1e-9);
  EXPECT_NEAR(arrival_duration_s(0.5, 2.0), 4.0 * integral, 1e-9);
}

TEST(Activation, GivenArrivalProfileWhenIntegratedThenAccelAndJerkStayWithinTheirFactors) {
  // Integrate d' = -V phi(d/D) finely and differentiate the speed numerically.
  const double v = 0.8;
  const double dist = 1.5;
  const double dt = 1e-4;
  double d = dist;
  double t = 0.0;
  double v_prev = v;
  double a_prev = 0.0;
  double a_max = 0.0;
  double j_max = 0.0;
  int k = 0;
  while (d > 1e-9 && t < 100.0) {
    const double speed = v * arrival_profile(d / dist);
    d = std::max(0.0, d - speed * dt);
    t += dt;
    const double a = (speed - v_prev) / dt;
    if (k > 1) j_max = std::max(j_max, std::fabs(a - a_prev) / dt);
    a_max = std::max(a_max, std::fabs(a));
    v_prev = speed;
    a_prev = a;
    ++k;
  }
  const double t_exact = arrival_duration_s(v, dist);
  // Finite time: the Euler integration lands within a few steps of the exact duration
  // (the last 1e-9 m take far less than 1 ms).
  EXPECT_NEAR(t, t_exact, 1e-2);
  const double a_bound = arrival_accel_factor() * v * v / dist;
  const double j_bound = arrival_jerk_factor() * v * v * v / (dist * dist);
  EXPECT_LE(a_max, a_bound * 1.001);
  EXPECT_GE(a_max, a_bound * 0.99);  // the factor is the peak, not a loose bound
  EXPECT_LE(j_max, j_bound * 1.01);
  // And arrival_distance_m picks D so that both bounds hold.
  const double d_req = arrival_distance_m(v, 0.5, 1.0, 0.1);
  EXPECT_LE(arrival_accel_factor() * v * v / d_req, 0.5 + 1e-12);
  EXPECT_LE(arrival_jerk_factor() * v * v * v / (d_req * d_req), 1.0 + 1e-12);
}

}  // namespace
}  // namespace coflow::planner
