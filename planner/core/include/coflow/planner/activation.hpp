#pragma once
// Activation functions of the paper (eqs. 23-24) and the finite-time arrival law that
// replaces h_g near the goal (paper-notes.md erratum 5). Pure functions.

namespace coflow::planner {

// h_g(a) = 6a^5 - 15a^4 + 10a^3 on [0, 1] (clamped outside): h(0)=0, h(1)=1, h'(0)=h'(1)=0.
double h_g(double a);
double h_g_derivative(double a);

// h_s(a) = (h_g(a) + epsilon) / (1 + epsilon): starts at epsilon/(1+epsilon) > 0, so the
// robot leaves the start (eq. 24).
double h_s(double a, double epsilon);

// Finite-time arrival profile phi(x) = (2x - x^2)^(2/3) on [0, 1] (clamped): phi(0)=0,
// phi(1)=1, phi'(1)=0 like h_g, but phi ~ (2x)^(2/3) at 0, so that with speed
// v = V phi(d/D) the remaining distance d reaches 0 in finite time with bounded
// acceleration (-> 0 at the end) and bounded jerk. With h_g (~10 x^3) it never does.
double arrival_profile(double x);

// Peak of |phi phi'| and of |phi (phi phi')'| on [0, 1]: with speed V phi(d/D) along a
// straight approach, |a| <= V^2/D * accel_factor and |jerk| <= V^3/D^2 * jerk_factor.
double arrival_accel_factor();
double arrival_jerk_factor();

// Arrival distance D for cruise speed V: the smallest D >= min_distance_m whose profile
// keeps |a| <= max_accel_mps2 and |jerk| <= max_jerk_mps3.
double arrival_distance_m(double speed_mps, double max_accel_mps2, double max_jerk_mps3,
                          double min_distance_m);

// Time to cover D from speed V with the profile: (D/V) * integral_0^1 phi(x)^-1 dx.
double arrival_duration_s(double speed_mps, double distance_m);

}  // namespace coflow::planner
