#include "coflow/planner/filter.hpp"

#include <algorithm>

namespace coflow::planner {

void TrajectoryFilter::reset(const Eigen::Vector2d& x0_m, int window_samples, double alpha_s) {
  window_ = std::clamp(window_samples, 1, kMaxFilterWindow);
  alpha_s_ = std::max(alpha_s, 0.0);
  for (int i = 0; i < window_; ++i) ring_[static_cast<std::size_t>(i)] = x0_m;
  head_ = 0;
  sum_ = static_cast<double>(window_) * x0_m;
  out_ = x0_m;
}

const Eigen::Vector2d& TrajectoryFilter::push(const Eigen::Vector2d& x_m, double dt_s) {
  Eigen::Vector2d& slot = ring_[static_cast<std::size_t>(head_)];
  sum_ += x_m - slot;
  slot = x_m;
  head_ = head_ + 1 == window_ ? 0 : head_ + 1;
  if (head_ == 0) {
    // Re-sum once per window so that rounding of the running sum cannot accumulate.
    sum_.setZero();
    for (int i = 0; i < window_; ++i) sum_ += ring_[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d mean = sum_ / static_cast<double>(window_);
  const double beta = dt_s / (alpha_s_ + dt_s);
  out_ += beta * (mean - out_);
  return out_;
}

}  // namespace coflow::planner
