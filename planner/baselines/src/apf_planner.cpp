#include "coflow/planner/apf_planner.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::planner {

ApfPlanner::ApfPlanner(const PlannerConfig& config, const ApfConfig& apf)
    : config_(config), apf_(apf) {
  x_ = config_.start_m;
  track_.reset(x_);
  BaselineConfig b;
  b.apf = apf_;
  if (validate_config(config_) != nullptr || validate_baseline_config(b) != nullptr) {
    fail(FailureReason::kBadConfig, -1);
    return;
  }
  hold_.configure(config_);
  profile_ = SpeedProfile::from(config_);
}

void ApfPlanner::fail(FailureReason r, int id) {
  if (status_ == Status::kFailed) return;
  status_ = Status::kFailed;
  failure_ = r;
  failure_id_ = id;
}

Eigen::Vector2d ApfPlanner::field(const Eigen::Vector2d& x_m) const {
  // Attraction: quadratic well k (x_f - x) inside d_star, conic (constant magnitude
  // k d_star) outside, continuous at d_star.
  const Eigen::Vector2d to_goal = config_.goal_m - x_m;
  const double d = to_goal.norm();
  Eigen::Vector2d f = d <= apf_.d_star_m
                          ? Eigen::Vector2d(apf_.k_att_per_s * to_goal)
                          : Eigen::Vector2d(apf_.k_att_per_s * apf_.d_star_m / d * to_goal);
  // Repulsion within rho0 of each inflated surface: eta (1/rho - 1/rho0) / rho^2 grad rho.
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const detail::Circle& o = obstacles_[i];
    const Eigen::Vector2d away = x_m - o.center_m;
    const double dist = away.norm();
    const double rho = dist - o.radius_m;
    if (!(dist > 0.0) || rho >= apf_.rho0_m) continue;
    const double r = std::max(rho, 1e-6);
    f += apf_.eta_m4ps * (1.0 / r - 1.0 / apf_.rho0_m) / (r * r) * (away / dist);
  }
  return f;
}

Eigen::Vector2d ApfPlanner::velocity(const Eigen::Vector2d& x_m, double t_s, double factor) const {
  const Eigen::Vector2d f = field(x_m);
  const double n = f.norm();
  if (!(n > 1e-12)) return Eigen::Vector2d::Zero();
  const double to_goal = (x_m - config_.goal_m).norm();
  // Speed cap (direction kept), the shared start ramp and finite-time arrival cap.
  const double speed = std::min(n, profile_.speed_mps(t_s, to_goal)) * factor;
  return speed / n * f;
}

bool ApfPlanner::add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m)) return false;
  if (!obstacles_.add(id, center_m, inflated_radius_m)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  return take_in(id, center_m, inflated_radius_m);
}

bool ApfPlanner::add_moving_obstacle(int id, const Eigen::Vector2d& center_m,
                                     double inflated_radius_m,
                                     const Eigen::Vector2d& velocity_mps) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m) ||
      !velocity_mps.allFinite())
    return false;
  obstacles_.set_time(t_s_);  // the set's clock only runs while something moves
  if (!obstacles_.add_moving(id, center_m, inflated_radius_m, velocity_mps)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  return take_in(id, center_m, inflated_radius_m);
}

bool ApfPlanner::take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (status_ == Status::kFailed || status_ == Status::kArrived) return true;
  if ((x_ - center_m).norm() <= inflated_radius_m) {
    fail(FailureReason::kEnteredObstacle, id);
    return true;
  }
  ++replans_;
  return true;
}

Setpoint ApfPlanner::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return track_.last();
  const double factor = hold_.advance(dt_s);
  Eigen::Vector2d x_next = x_;
  const double to_goal = (x_ - config_.goal_m).norm();
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    // Midpoint step; the last step lands on the goal.
    const bool moving = obstacles_.any_moving();
    const Eigen::Vector2d v1 = velocity(x_, t_s_, factor);
    if (moving) obstacles_.set_time(t_s_ + 0.5 * dt_s);
    const Eigen::Vector2d v = velocity(x_ + 0.5 * dt_s * v1, t_s_ + 0.5 * dt_s, factor);
    if (moving) obstacles_.set_time(t_s_ + dt_s);
    if (to_goal < profile_.arrival_m && to_goal <= std::max(v.norm(), v1.norm()) * dt_s) {
      x_next = config_.goal_m;
    } else {
      x_next = x_ + dt_s * v;
    }
    int nearest = -1;
    if (obstacles_.clearance_m(x_next, &nearest) < 0.0) {
      fail(FailureReason::kEnteredObstacle, obstacles_[static_cast<std::size_t>(nearest)].id);
      x_next = x_;
    }
    // A local minimum of the potential: at rest away from the goal (a hold is not a stall).
    const bool starting = t_s_ < profile_.ramp_s;
    if (!starting && factor >= 1.0 && to_goal >= profile_.arrival_m &&
        v.norm() < config_.stall_speed_mps) {
      stall_s_ += dt_s;
      if (stall_s_ > config_.stall_time_s) fail(FailureReason::kStalled, -1);
    } else {
      stall_s_ = 0.0;
    }
  }
  t_s_ += dt_s;
  if (obstacles_.any_moving()) obstacles_.set_time(t_s_);
  const double speed = (x_next - x_).norm() / dt_s;
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    const bool arrived =
        to_goal <= config_.arrival_tolerance_m && speed <= config_.arrival_speed_tolerance_mps;
    status_ = detail::classify(false, arrived, hold_.active(), to_goal, profile_.arrival_m,
                               t_s_ < profile_.ramp_s);
  }
  Setpoint sp = track_.advance(x_next, dt_s, status_);
  x_ = x_next;
  return sp;
}

}  // namespace coflow::planner
