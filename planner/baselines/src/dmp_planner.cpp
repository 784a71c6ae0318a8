#include "coflow/planner/dmp_planner.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace coflow::planner {

DmpPlanner::DmpPlanner(const PlannerConfig& config, const DmpConfig& dmp)
    : config_(config), dmp_(dmp) {
  x_ = config_.start_m;
  track_.reset(x_);
  BaselineConfig b;
  b.dmp = dmp_;
  if (validate_config(config_) != nullptr || validate_baseline_config(b) != nullptr) {
    status_ = Status::kFailed;
    failure_ = FailureReason::kBadConfig;
    return;
  }
  hold_.configure(config_);
  arrival_zone_m_ = SpeedProfile::from(config_).arrival_m;

  // Learn the forcing term from the demonstration (locally weighted regression per kernel).
  const std::vector<Eigen::Vector2d> demo = straight_demonstration(config_);
  const double dt = config_.dt_s;
  const std::size_t n = demo.size();
  tau_s_ = std::max(dt, static_cast<double>(n - 1) * dt);
  const double K = dmp_.stiffness;  // NOLINT(readability-identifier-naming): the paper's K
  const double D = dmp_.damping;    // NOLINT(readability-identifier-naming): the paper's D
  const double alpha = dmp_.alpha_phase;
  const Eigen::Vector2d g = config_.goal_m;
  const Eigen::Vector2d x0 = config_.start_m;
  basis_ = std::min(dmp_.basis_functions, kMaxDmpBasis);
  for (int i = 0; i < basis_; ++i)
    centers_[static_cast<std::size_t>(i)] =
        std::exp(-alpha * static_cast<double>(i) / static_cast<double>(basis_ - 1));
  for (int i = 0; i < basis_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double gap =
        i + 1 < basis_ ? centers_[k] - centers_[k + 1] : centers_[k - 1] - centers_[k];
    widths_[k] = 1.0 / (gap * gap);
  }
  std::vector<Eigen::Vector2d> num(static_cast<std::size_t>(basis_), Eigen::Vector2d::Zero());
  std::vector<double> den(static_cast<std::size_t>(basis_), 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double s = std::exp(-alpha * t / tau_s_);
    Eigen::Vector2d xd = Eigen::Vector2d::Zero();
    Eigen::Vector2d xdd = Eigen::Vector2d::Zero();
    if (k > 0 && k + 1 < n) {
      xd = (demo[k + 1] - demo[k - 1]) / (2.0 * dt);
      xdd = (demo[k + 1] - 2.0 * demo[k] + demo[k - 1]) / (dt * dt);
    }
    // tau^2 x'' = K (g - x) - D tau x' - K (g - x0) s + K f.
    const Eigen::Vector2d f =
        (tau_s_ * tau_s_ * xdd + D * tau_s_ * xd - K * (g - demo[k])) / K + (g - x0) * s;
    for (int i = 0; i < basis_; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double psi = std::exp(-widths_[j] * (s - centers_[j]) * (s - centers_[j]));
      num[j] += psi * s * f;
      den[j] += psi * s * s;
    }
  }
  for (int i = 0; i < basis_; ++i) {
    const auto j = static_cast<std::size_t>(i);
    weights_[j] = den[j] > 1e-12 ? Eigen::Vector2d(num[j] / den[j]) : Eigen::Vector2d::Zero();
  }
}

Eigen::Vector2d DmpPlanner::forcing(double s) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double norm = 0.0;
  for (int i = 0; i < basis_; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const double psi = std::exp(-widths_[j] * (s - centers_[j]) * (s - centers_[j]));
    sum += psi * weights_[j];
    norm += psi;
  }
  return norm > 1e-300 ? Eigen::Vector2d(sum * (s / norm)) : Eigen::Vector2d::Zero();
}

Eigen::Vector2d DmpPlanner::coupling(const Eigen::Vector2d& x_m, const Eigen::Vector2d& v) const {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  const double speed = v.norm();
  if (!(speed > 1e-9)) return p;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const detail::Circle& o = obstacles_[i];
    const Eigen::Vector2d r = o.center_m - x_m;
    const double c = detail::cross2(r, v);
    // Steering angle between the velocity and the direction to the obstacle.
    const double phi = std::atan2(std::fabs(c), r.dot(v));
    // Rotate v by 90 deg away from the obstacle (R about r x v); head-on: to the left.
    const Eigen::Vector2d rv =
        c >= 0.0 ? Eigen::Vector2d(-v.y(), v.x()) : Eigen::Vector2d(v.y(), -v.x());
    const double d = std::max(0.0, r.norm() - o.radius_m);
    p += dmp_.gamma * phi * std::exp(-dmp_.beta * phi) * std::exp(-dmp_.distance_decay_per_m * d) *
         rv;
  }
  return p;
}

bool DmpPlanner::add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m)) return false;
  if (!obstacles_.add(id, center_m, inflated_radius_m)) {
    status_ = Status::kFailed;
    failure_ = FailureReason::kTooManyObstacles;
    return true;
  }
  if (status_ != Status::kFailed && status_ != Status::kArrived) ++replans_;
  return true;
}

Setpoint DmpPlanner::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return track_.last();
  const double factor = hold_.advance(dt_s);
  Eigen::Vector2d x_next = x_;
  if (status_ != Status::kFailed) {
    // Hold: the DMP's own time runs at `factor` (tau' = tau / factor), so the path is kept.
    const double h = dt_s * factor;
    const double K = dmp_.stiffness;  // NOLINT(readability-identifier-naming): the paper's K
    const Eigen::Vector2d& g = config_.goal_m;
    const Eigen::Vector2d acc = (K * (g - x_) - dmp_.damping * v_ - K * (g - config_.start_m) * s_ +
                                 K * forcing(s_) + coupling(x_, v_)) /
                                tau_s_;
    v_ += acc * h;  // semi-implicit Euler
    x_next = x_ + v_ * (h / tau_s_);
    s_ -= dmp_.alpha_phase * s_ * h / tau_s_;
  }
  const double speed = (x_next - x_).norm() / dt_s;
  const double to_goal = (x_ - config_.goal_m).norm();
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    const bool arrived =
        to_goal <= config_.arrival_tolerance_m && speed <= config_.arrival_speed_tolerance_mps;
    status_ = detail::classify(false, arrived, hold_.active(), to_goal, arrival_zone_m_,
                               (x_ - config_.start_m).norm() < config_.start_activation_radius_m);
  }
  Setpoint sp = track_.advance(x_next, dt_s, status_);
  x_ = x_next;
  return sp;
}

}  // namespace coflow::planner
