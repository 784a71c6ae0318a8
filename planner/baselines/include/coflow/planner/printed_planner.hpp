#pragma once
// The paper's equations exactly as printed (negative control; paper-notes.md lists why
// each fails): attraction (18) U = c_s / d^2 with d the distance to the goal, the
// obstacle term of (19) with 2A in both components and the doublet fixed to +x
// (alpha = 0), A = U r^2, the cap (22), h_g (23) near the goal and h_s (24) near the
// start acting on c_s, curvature (20)-(21) from the partial derivatives as printed,
// Alg. 1 as its pseudo-code reads (roll out, max kappa, shift x_in by R_o^l [0, step]
// on the side PlaneCheck gives, JUMP to x_in: no collision check, no blend), then the
// filter (25). Termination as printed: arrived only when x_c^d equals the goal exactly
// (no tolerance). No stall detection and no guard against entering an obstacle.

#include <Eigen/Core>

#include "coflow/planner/baselines.hpp"
#include "coflow/planner/detail/baseline_common.hpp"
#include "coflow/planner/filter.hpp"

namespace coflow::planner {

class PrintedHpfPlanner final : public CentroidPlanner {
 public:
  explicit PrintedHpfPlanner(const PlannerConfig& config);

  const char* name() const override { return to_string(Method::kHpfPrinted); }
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) override;
  Setpoint step(double dt_s) override;
  void set_hold(bool hold) override { hold_.set(hold); }
  bool hold_requested() const override { return hold_.requested(); }
  Status status() const override { return status_; }
  FailureReason failure() const override { return failure_; }
  int failure_obstacle_id() const override { return failure_id_; }
  int replans() const override { return replans_; }
  int streamline_changes() const override { return shifts_; }
  const Eigen::Vector2d& desired_position_m() const override { return q_; }
  std::size_t known_obstacles() const override { return obstacles_.size(); }
  std::unique_ptr<CentroidPlanner> clone() const override {
    return std::make_unique<PrintedHpfPlanner>(*this);
  }

  // (19) with (18), (23), (24): the velocity command before the cap [m/s].
  Eigen::Vector2d command(const Eigen::Vector2d& x_m) const;
  // (22): capped at v_max, direction kept.
  Eigen::Vector2d capped_command(const Eigen::Vector2d& x_m) const;
  // The partial derivatives printed after (20) [1/s].
  Eigen::Matrix2d printed_jacobian(const Eigen::Vector2d& x_m) const;
  // (20)-(21) with them [1/m].
  double curvature(const Eigen::Vector2d& x_m) const;

  struct Rollout {
    double max_kappa_per_m{0.0};  // [1/m] along the roll-out, as (21) computes it
    double min_clearance_m{0.0};  // [m] to every known inflated surface
    bool passed{false};           // got 2 r past the obstacle (false: stalled / too long)
  };
  // Alg. 1 Trajectory(R, x_in, x_k) + FindMax_kappa: arc-length roll-out of (22).
  Rollout rollout(const Eigen::Vector2d& x_in_m, std::size_t index) const;

 private:
  double activated_c_s(const Eigen::Vector2d& x_m) const;

  PlannerConfig config_;
  detail::KnownCircles obstacles_;
  detail::HoldRamp hold_;
  detail::SetpointTrack track_;
  TrajectoryFilter filter_;
  Eigen::Vector2d q_{0.0, 0.0};  // raw desired centroid x_c^d
  Status status_{Status::kStarting};
  FailureReason failure_{FailureReason::kNone};
  int failure_id_{-1};
  int replans_{0};
  int shifts_{0};
};

}  // namespace coflow::planner
