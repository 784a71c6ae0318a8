#pragma once
// Pieces the baselines share: setpoints from flown positions (as Planner::step forms
// them), the hold ramp (as Planner's), the set of known obstacles, the status rule.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "coflow/planner/config.hpp"
#include "coflow/planner/flow_field.hpp"
#include "coflow/planner/planner.hpp"

namespace coflow::planner::detail {

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

// Setpoint of a tick from the position now and at the tick's end, with Planner::step's
// finite differences (SetpointDifferences).
class SetpointTrack {
 public:
  void reset(const Eigen::Vector2d& x0_m) {
    x_ = x0_m;
    differences_.reset();
    t_s_ = 0.0;
    last_ = Setpoint{};
    last_.position_m = x0_m;
  }
  Setpoint advance(const Eigen::Vector2d& x_next_m, double dt_s, Status status) {
    Setpoint sp;
    sp.t_s = t_s_;
    sp.position_m = x_;
    differences_.fill(x_, x_next_m, dt_s, sp);
    sp.status = status;
    t_s_ += dt_s;
    x_ = x_next_m;
    last_ = sp;
    return sp;
  }
  const Setpoint& last() const { return last_; }
  const Eigen::Vector2d& position_m() const { return x_; }  // at the next tick's start
  double time_s() const { return t_s_; }
  double last_speed_mps() const { return differences_.last_speed_mps(); }

 private:
  Eigen::Vector2d x_{0.0, 0.0};
  SetpointDifferences differences_;
  double t_s_{0.0};
  Setpoint last_{};
};

// Planner's hold: the speed factor goes 1 -> 0 (and back) with a smoothstep over
// 1.5 v_max / max_accel, so that braking stays within max_accel.
class HoldRamp {
 public:
  void configure(const PlannerConfig& c) { ramp_s_ = 1.5 * c.v_max_mps / c.max_accel_mps2; }
  void set(bool hold) { requested_ = hold; }
  bool requested() const { return requested_; }
  double advance(double dt_s) {
    phase_ = std::clamp(phase_ + (requested_ ? dt_s : -dt_s) / ramp_s_, 0.0, 1.0);
    factor_ = 1.0 - phase_ * phase_ * (3.0 - 2.0 * phase_);
    return factor_;
  }
  double factor() const { return factor_; }
  bool active() const { return requested_ || factor_ < 1.0; }

 private:
  double ramp_s_{1.0};
  bool requested_{false};
  double phase_{0.0};
  double factor_{1.0};
};

struct Circle {
  int id{-1};
  Eigen::Vector2d center_m{0.0, 0.0};      // [m; world xy] at the set's time
  double radius_m{0.0};                    // [m] inflated
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s] constant; 0: static
  Eigen::Vector2d origin_m{0.0, 0.0};      // [m] centre at origin_t_s
  double origin_t_s{0.0};                  // [s]
  // Centre at time t_s (constant velocity).
  Eigen::Vector2d center_at(double t_s) const {
    return origin_m + (t_s - origin_t_s) * velocity_mps;
  }
};

// Known obstacles, fixed capacity (kMaxObstacles).
class KnownCircles {
 public:
  bool contains(int id) const {
    for (std::size_t i = 0; i < count_; ++i)
      if (items_[i].id == id) return true;
    return false;
  }
  bool add(int id, const Eigen::Vector2d& c, double r) {
    if (count_ >= kMaxObstacles || contains(id)) return false;
    Circle& item = items_[count_++];
    item = Circle{};
    item.id = id;
    item.center_m = c;
    item.radius_m = r;
    item.origin_m = c;
    item.origin_t_s = t_s_;
    return true;
  }
  // A moving one: centre c at the set's time, constant velocity.
  bool add_moving(int id, const Eigen::Vector2d& c, double r, const Eigen::Vector2d& u) {
    if (!add(id, c, r)) return false;
    items_[count_ - 1].velocity_mps = u;
    if (!u.isZero(0.0)) ++moving_;
    return true;
  }
  // Moves the moving ones to their centres at t_s.
  void set_time(double t_s) {
    t_s_ = t_s;
    if (moving_ == 0) return;
    for (std::size_t i = 0; i < count_; ++i) items_[i].center_m = items_[i].center_at(t_s);
  }
  bool any_moving() const { return moving_ > 0; }
  double time_s() const { return t_s_; }
  std::size_t size() const { return count_; }
  bool full() const { return count_ >= kMaxObstacles; }
  const Circle& operator[](std::size_t i) const { return items_[i]; }
  // Distance to the nearest inflated surface (+inf without obstacles).
  double clearance_m(const Eigen::Vector2d& p, int* nearest = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    int idx = -1;
    for (std::size_t i = 0; i < count_; ++i) {
      const double c = (p - items_[i].center_m).norm() - items_[i].radius_m;
      if (c < best) {
        best = c;
        idx = static_cast<int>(i);
      }
    }
    if (nearest != nullptr) *nearest = idx;
    return best;
  }

 private:
  std::array<Circle, kMaxObstacles> items_{};
  std::size_t count_{0};
  std::size_t moving_{0};
  double t_s_{0.0};
};

// Planner's status rule, for planners without a filter: arrived when within the
// arrival tolerances of the goal.
inline Status classify(bool failed, bool arrived, bool holding, double to_goal_m,
                       double arrival_zone_m, bool starting) {
  if (failed) return Status::kFailed;
  if (arrived) return Status::kArrived;
  if (holding) return Status::kHolding;
  if (to_goal_m < arrival_zone_m) return Status::kArriving;
  if (starting) return Status::kStarting;
  return Status::kCruising;
}

}  // namespace coflow::planner::detail
