#pragma once
// DMP baseline (DmpConfig in baselines.hpp): the demonstration is learned at
// construction; step() integrates the transformation and canonical systems with the
// coupling of every known obstacle. No speed cap, no curvature limit, no filter.

#include <Eigen/Core>
#include <array>

#include "coflow/planner/baselines.hpp"
#include "coflow/planner/detail/baseline_common.hpp"

namespace coflow::planner {

inline constexpr int kMaxDmpBasis = 200;

class DmpPlanner final : public CentroidPlanner {
 public:
  DmpPlanner(const PlannerConfig& config, const DmpConfig& dmp);

  const char* name() const override { return to_string(Method::kDmp); }
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) override;
  Setpoint step(double dt_s) override;
  void set_hold(bool hold) override { hold_.set(hold); }
  bool hold_requested() const override { return hold_.requested(); }
  Status status() const override { return status_; }
  FailureReason failure() const override { return failure_; }
  int failure_obstacle_id() const override { return -1; }
  int replans() const override { return replans_; }
  int streamline_changes() const override { return 0; }
  const Eigen::Vector2d& desired_position_m() const override { return x_; }
  std::size_t known_obstacles() const override { return obstacles_.size(); }
  std::unique_ptr<CentroidPlanner> clone() const override {
    return std::make_unique<DmpPlanner>(*this);
  }

  double tau_s() const { return tau_s_; }  // duration of the demonstration
  double phase() const { return s_; }
  // The coupling term p(x, v) of the known obstacles (for tests) [m/s, in tau v' units].
  Eigen::Vector2d coupling(const Eigen::Vector2d& x_m, const Eigen::Vector2d& v) const;

 private:
  Eigen::Vector2d forcing(double s) const;

  PlannerConfig config_;
  DmpConfig dmp_;
  detail::KnownCircles obstacles_;
  detail::HoldRamp hold_;
  detail::SetpointTrack track_;
  std::array<Eigen::Vector2d, kMaxDmpBasis> weights_{};
  std::array<double, kMaxDmpBasis> centers_{};
  std::array<double, kMaxDmpBasis> widths_{};
  int basis_{0};
  double tau_s_{1.0};
  Eigen::Vector2d x_{0.0, 0.0};  // [m] position
  Eigen::Vector2d v_{0.0, 0.0};  // [m] tau * velocity (the DMP's v)
  double s_{1.0};                // phase
  double arrival_zone_m_{1.0};
  Status status_{Status::kStarting};
  FailureReason failure_{FailureReason::kNone};
  int replans_{0};
};

}  // namespace coflow::planner
