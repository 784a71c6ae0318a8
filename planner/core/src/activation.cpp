#include "coflow/planner/activation.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::planner {

namespace {
double clamp01(double a) { return std::min(1.0, std::max(0.0, a)); }

// phi * phi' and its x-derivative, for phi = u^(2/3), u = 2x - x^2.
// phi phi' = (2/3) u^(1/3) u';  d/dx = (2/9) u^(-2/3) u'^2 + (2/3) u^(1/3) u''.
double phi_dphi(double x) {
  const double u = 2.0 * x - x * x;
  return (2.0 / 3.0) * std::cbrt(u) * (2.0 - 2.0 * x);
}
double jerk_term(double x) {
  // jerk = v d/dt... for d' = -v: a = -v v_d, jerk = v (v v_d)_d; in units of V^3/D^2:
  // phi (phi phi')' = (2/9) u'^2 + (2/3) u u''   (the u^(-2/3) cancels with phi = u^(2/3)).
  const double u = 2.0 * x - x * x;
  const double du = 2.0 - 2.0 * x;
  return (2.0 / 9.0) * du * du + (2.0 / 3.0) * u * (-2.0);
}
}  // namespace

double h_g(double a) {
  const double x = clamp01(a);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

double h_g_derivative(double a) {
  if (a <= 0.0 || a >= 1.0) return 0.0;
  return 30.0 * a * a * (1.0 - a) * (1.0 - a);
}

double h_s(double a, double epsilon) { return (h_g(a) + epsilon) / (1.0 + epsilon); }

double arrival_profile(double x) {
  const double c = clamp01(x);
  return std::pow(2.0 * c - c * c, 2.0 / 3.0);
}

double arrival_accel_factor() {
  // Peak of phi phi' on [0, 1], found once on a fine grid (the function is smooth and
  // unimodal there; 1e-4 spacing gives the peak to ~1e-8).
  static const double kPeak = [] {
    double m = 0.0;
    for (int i = 0; i <= 10000; ++i) m = std::max(m, std::fabs(phi_dphi(i * 1e-4)));
    return m;
  }();
  return kPeak;
}

double arrival_jerk_factor() {
  static const double kPeak = [] {
    double m = 0.0;
    for (int i = 0; i <= 10000; ++i) m = std::max(m, std::fabs(jerk_term(i * 1e-4)));
    return m;
  }();
  return kPeak;
}

double arrival_distance_m(double speed_mps, double max_accel_mps2, double max_jerk_mps3,
                          double min_distance_m) {
  const double v = std::max(speed_mps, 0.0);
  const double by_accel = v * v * arrival_accel_factor() / max_accel_mps2;
  const double by_jerk = std::sqrt(v * v * v * arrival_jerk_factor() / max_jerk_mps3);
  return std::max({min_distance_m, by_accel, by_jerk});
}

double arrival_duration_s(double speed_mps, double distance_m) {
  // integral_0^1 (2x - x^2)^(-2/3) dx = B(1/3, 1/2) / 2 (substitute u = 2x - x^2).
  const double integral = 0.5 * std::tgamma(1.0 / 3.0) * std::tgamma(0.5) / std::tgamma(5.0 / 6.0);
  return distance_m / speed_mps * integral;
}

}  // namespace coflow::planner
