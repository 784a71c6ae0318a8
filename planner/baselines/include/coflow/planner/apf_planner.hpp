#pragma once
// APF baseline (ApfConfig in baselines.hpp): first-order motion along the potential's
// negative gradient, speed capped at v_max, the shared start ramp and arrival cap.
// A local minimum (speed below stall_speed for stall_time away from the goal) is a
// failure (kStalled). No curvature limit, no filter. Moving obstacles (constant velocity)
// move with its clock: the repulsion acts from where they are now (it is reactive).

#include <Eigen/Core>

#include "coflow/planner/baselines.hpp"
#include "coflow/planner/detail/baseline_common.hpp"

namespace coflow::planner {

class ApfPlanner final : public CentroidPlanner {
 public:
  ApfPlanner(const PlannerConfig& config, const ApfConfig& apf);

  const char* name() const override { return to_string(Method::kApf); }
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) override;
  bool add_moving_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                           const Eigen::Vector2d& velocity_mps) override;
  Setpoint step(double dt_s) override;
  void set_hold(bool hold) override { hold_.set(hold); }
  bool hold_requested() const override { return hold_.requested(); }
  Status status() const override { return status_; }
  FailureReason failure() const override { return failure_; }
  int failure_obstacle_id() const override { return failure_id_; }
  int replans() const override { return replans_; }
  int streamline_changes() const override { return 0; }
  const Eigen::Vector2d& desired_position_m() const override { return x_; }
  std::size_t known_obstacles() const override { return obstacles_.size(); }
  std::unique_ptr<CentroidPlanner> clone() const override {
    return std::make_unique<ApfPlanner>(*this);
  }

  // -grad U at x [m/s]: attraction plus the repulsion of every known obstacle.
  Eigen::Vector2d field(const Eigen::Vector2d& x_m) const;

 private:
  Eigen::Vector2d velocity(const Eigen::Vector2d& x_m, double t_s, double factor) const;
  void fail(FailureReason r, int id);
  bool take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m);

  PlannerConfig config_;
  ApfConfig apf_;
  SpeedProfile profile_;
  detail::KnownCircles obstacles_;
  detail::HoldRamp hold_;
  detail::SetpointTrack track_;
  Eigen::Vector2d x_{0.0, 0.0};
  double t_s_{0.0};
  double stall_s_{0.0};
  Status status_{Status::kStarting};
  FailureReason failure_{FailureReason::kNone};
  int failure_id_{-1};
  int replans_{0};
};

}  // namespace coflow::planner
