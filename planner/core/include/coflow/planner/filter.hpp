#pragma once
// Filter (25): moving average over the last `window` raw samples, then the first-order
// low-pass alpha x_f' + x_f = x_m, x_f(0) = x_m(0), discretised by backward Euler:
// x_f[k] = x_f[k-1] + dt/(alpha + dt) (x_m[k] - x_f[k-1]).
// Both stages are convex combinations of past raw samples, so a step of the filtered
// path is a convex combination of raw steps: |filtered speed| <= max raw speed.
// Fixed capacity, no allocation.

#include <Eigen/Core>
#include <array>

namespace coflow::planner {

inline constexpr int kMaxFilterWindow = 1024;

class TrajectoryFilter {
 public:
  // window_samples in [1, kMaxFilterWindow] (clamped); alpha_s >= 0 (0: no low-pass).
  void reset(const Eigen::Vector2d& x0_m, int window_samples, double alpha_s);
  // Feeds one raw sample, returns the filtered position.
  const Eigen::Vector2d& push(const Eigen::Vector2d& x_m, double dt_s);
  const Eigen::Vector2d& output() const { return out_; }
  int window() const { return window_; }

 private:
  std::array<Eigen::Vector2d, kMaxFilterWindow> ring_{};
  int window_{1};
  int head_{0};
  Eigen::Vector2d sum_{0.0, 0.0};
  Eigen::Vector2d out_{0.0, 0.0};
  double alpha_s_{0.0};
};

}  // namespace coflow::planner
