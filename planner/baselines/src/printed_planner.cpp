#include "coflow/planner/printed_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coflow/planner/activation.hpp"

namespace coflow::planner {

PrintedHpfPlanner::PrintedHpfPlanner(const PlannerConfig& config) : config_(config) {
  q_ = config_.start_m;
  track_.reset(q_);
  if (validate_config(config_) != nullptr) {
    status_ = Status::kFailed;
    failure_ = FailureReason::kBadConfig;
    filter_.reset(q_, 1, 0.0);
    return;
  }
  hold_.configure(config_);
  const int window =
      std::max(1, static_cast<int>(std::lround(config_.filter_window_s / config_.dt_s)));
  filter_.reset(q_, window, config_.filter_alpha_s);
}

double PrintedHpfPlanner::activated_c_s(const Eigen::Vector2d& x_m) const {
  double c = config_.c_s_mps;
  const double to_goal = (x_m - config_.goal_m).norm();
  const double b_p = config_.goal_activation_radius_m;
  if (to_goal <= b_p) c *= h_g(to_goal / b_p);  // (23)
  const double from_start = (x_m - config_.start_m).norm();
  const double b_s = config_.start_activation_radius_m;
  if (from_start < b_s) c *= h_s(from_start / b_s, config_.epsilon);  // (24)
  return c;
}

Eigen::Vector2d PrintedHpfPlanner::command(const Eigen::Vector2d& x_m) const {
  const double xcf = x_m.x() - config_.goal_m.x();
  const double ycf = x_m.y() - config_.goal_m.y();
  const double d2 = xcf * xcf + ycf * ycf;
  if (!(d2 > 0.0)) return Eigen::Vector2d::Zero();
  const double c = activated_c_s(x_m);
  const double d3 = d2 * std::sqrt(d2);
  Eigen::Vector2d v(-c * xcf / d3, -c * ycf / d3);  // (18)
  const double U = c / d2;  // NOLINT(readability-identifier-naming): (18)'s |(U_x, U_y)|
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const detail::Circle& o = obstacles_[i];
    const double xck = x_m.x() - o.center_m.x();
    const double yck = x_m.y() - o.center_m.y();
    const double r2 = xck * xck + yck * yck;
    if (!(r2 > 0.0)) return Eigen::Vector2d::Zero();
    // NOLINTNEXTLINE(readability-identifier-naming): (19)'s A
    const double A = U * o.radius_m * o.radius_m;
    v.x() -= 2.0 * A * (xck * xck - yck * yck) / (r2 * r2);  // (19), 2A as printed
    v.y() -= 2.0 * A * xck * yck / (r2 * r2);
  }
  return v;
}

Eigen::Vector2d PrintedHpfPlanner::capped_command(const Eigen::Vector2d& x_m) const {
  const Eigen::Vector2d v = command(x_m);
  const double n = v.norm();
  return n >= config_.v_max_mps ? Eigen::Vector2d(config_.v_max_mps / n * v) : v;  // (22)
}

Eigen::Matrix2d PrintedHpfPlanner::printed_jacobian(const Eigen::Vector2d& x_m) const {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  const double xcf = x_m.x() - config_.goal_m.x();
  const double ycf = x_m.y() - config_.goal_m.y();
  const double d2 = xcf * xcf + ycf * ycf;
  if (!(d2 > 0.0)) return j;
  const double c = activated_c_s(x_m);
  const double d5 = d2 * d2 * std::sqrt(d2);
  j(0, 0) = c * (xcf * xcf - ycf * ycf) / d5;
  j(0, 1) = 2.0 * c * xcf * ycf / d5;
  j(1, 0) = 2.0 * c * xcf * ycf / d5;
  j(1, 1) = -c * (xcf * xcf - ycf * ycf) / d5;
  const double U = c / d2;  // NOLINT(readability-identifier-naming): (18)'s U
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const detail::Circle& o = obstacles_[i];
    const double x = x_m.x() - o.center_m.x();
    const double y = x_m.y() - o.center_m.y();
    const double r2 = x * x + y * y;
    if (!(r2 > 0.0)) return j;
    const double r6 = r2 * r2 * r2;
    // NOLINTNEXTLINE(readability-identifier-naming): (19)'s A
    const double A = U * o.radius_m * o.radius_m;
    j(0, 0) += 4.0 * A * x * (x * x - 3.0 * y * y) / r6;
    j(0, 1) -= 4.0 * A * y * (x * x - 3.0 * y * y) / r6;
    j(1, 0) += 2.0 * A * y * (4.0 * x * y - x * x - y * y) / r6;
    j(1, 1) += 2.0 * A * x * (4.0 * x * y - x * x - y * y) / r6;
  }
  return j;
}

double PrintedHpfPlanner::curvature(const Eigen::Vector2d& x_m) const {
  const Eigen::Vector2d v = command(x_m);
  const double n = v.norm();
  if (!(n > 0.0)) return 0.0;
  const Eigen::Vector2d a = printed_jacobian(x_m) * v;   // (20)
  return (v.x() * a.y() - v.y() * a.x()) / (n * n * n);  // (21)
}

PrintedHpfPlanner::Rollout PrintedHpfPlanner::rollout(const Eigen::Vector2d& x_in_m,
                                                      std::size_t index) const {
  Rollout r;
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  const detail::Circle& ob = obstacles_[index];
  const Eigen::Vector2d axis = (config_.goal_m - ob.center_m).normalized();
  const double ds = config_.vcc_rollout_ds_m;
  const double max_len = 3.0 * ((x_in_m - ob.center_m).norm() + 2.0 * ob.radius_m) + 1.0;
  Eigen::Vector2d x = x_in_m;
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): max_len bounds it, loosely
  for (double len = 0.0; len <= max_len; len += ds) {
    r.max_kappa_per_m = std::max(r.max_kappa_per_m, std::fabs(curvature(x)));
    r.min_clearance_m = std::min(r.min_clearance_m, obstacles_.clearance_m(x));
    if ((x - ob.center_m).dot(axis) > 2.0 * ob.radius_m ||
        (x - config_.goal_m).norm() < config_.goal_fade_radius_m) {
      r.passed = true;
      return r;
    }
    const Eigen::Vector2d v1 = capped_command(x);
    const double n1 = v1.norm();
    if (!(n1 > 1e-12)) return r;
    const Eigen::Vector2d vm = capped_command(x + 0.5 * ds * v1 / n1);
    const double nm = vm.norm();
    if (!(nm > 1e-12)) return r;
    x += ds * vm / nm;
  }
  return r;
}

bool PrintedHpfPlanner::add_obstacle(int id, const Eigen::Vector2d& center_m,
                                     double inflated_radius_m) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m)) return false;
  if (!obstacles_.add(id, center_m, inflated_radius_m)) {
    status_ = Status::kFailed;
    failure_ = FailureReason::kTooManyObstacles;
    failure_id_ = id;
    return true;
  }
  if (status_ == Status::kFailed || status_ == Status::kArrived) return true;
  ++replans_;
  // Alg. 1 lines 6-19.
  const std::size_t index = obstacles_.size() - 1;
  const Eigen::Vector2d to_ob = center_m - q_;
  const double dist = to_ob.norm();
  const Eigen::Vector2d left = dist > 0.0 ? Eigen::Vector2d(-to_ob.y() / dist, to_ob.x() / dist)
                                          : Eigen::Vector2d(0.0, 1.0);  // R_o^l [0, 1]
  const bool plane = detail::cross2(config_.goal_m - center_m, q_ - center_m) > 0.0;  // PlaneCheck
  const Eigen::Vector2d shift = (plane ? 1.0 : -1.0) * config_.vcc_step_m * left;
  Eigen::Vector2d x_in = q_;
  for (;;) {
    const Rollout r = rollout(x_in, index);
    if (r.max_kappa_per_m <= config_.kappa_max_per_m) break;
    x_in += shift;
    if ((x_in - q_).norm() > config_.vcc_max_offset_m + 1e-12) {
      status_ = Status::kFailed;
      failure_ = FailureReason::kNoFeasibleStreamline;
      failure_id_ = id;
      return true;
    }
  }
  if ((x_in - q_).norm() > 0.0) ++shifts_;
  q_ = x_in;  // x_c^d <- x_in: the jump
  return true;
}

Setpoint PrintedHpfPlanner::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return track_.last();
  const double factor = hold_.advance(dt_s);
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    const Eigen::Vector2d v1 = capped_command(q_);
    const Eigen::Vector2d v = capped_command(q_ + 0.5 * dt_s * factor * v1);
    q_ += dt_s * factor * v;
  }
  const Eigen::Vector2d& f_next = filter_.push(q_, dt_s);
  const double to_goal = (track_.position_m() - config_.goal_m).norm();
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    // "while ||x_c^d - x_f|| > 0": no tolerance.
    const bool arrived = (q_ - config_.goal_m).norm() == 0.0;
    status_ =
        detail::classify(false, arrived, hold_.active(), to_goal, config_.goal_activation_radius_m,
                         (q_ - config_.start_m).norm() < config_.start_activation_radius_m);
  }
  return track_.advance(f_next, dt_s, status_);
}

}  // namespace coflow::planner
