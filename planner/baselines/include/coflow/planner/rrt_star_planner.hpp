#pragma once
// RRT* baseline (RrtStarConfig in baselines.hpp): OMPL's RRT* in SE(2) with the Dubins
// metric (turning radius 1/kappa_max, forward only), the known obstacles inflated plus
// clearance_m, from the current pose to a point arrival_distance before the goal and
// then straight in along the start -> goal direction (so the path ends on a straight
// line, as the paper's method's does). The solution is shortened greedily (connect each
// waypoint to the farthest one a valid Dubins curve reaches) and flown with the shared
// speed profile (quintic start ramp, cruise at v_max, finite-time arrival). An obstacle
// sensed on the rest of the path triggers a new search from the current pose, heading
// and speed. Moving obstacles (constant velocity) move with its clock; every
// kMovingRecheckS it checks the rest of its path against their predicted positions (each
// point at the time it would be flown at v_max) and, when blocked, searches again from
// where it is against where they are now (a failed search keeps the old path until the
// next check). OMPL lives only in the .cpp: the path is kept as analytic Dubins segments,
// so step() evaluates it without allocating. Searches allocate (at replan only).

#include <Eigen/Core>
#include <vector>

#include "coflow/planner/baselines.hpp"
#include "coflow/planner/detail/baseline_common.hpp"

namespace coflow::planner {

// One piece of a Dubins path: an arc of constant curvature or a straight line.
struct DubinsSegment {
  Eigen::Vector2d start_m{0.0, 0.0};  // [m; world xy]
  double heading_rad{0.0};            // [rad] at the start, from +x
  double curvature_per_m{0.0};        // [1/m] signed (+: left); 0: straight
  double length_m{0.0};               // [m]
  double s0_m{0.0};                   // [m] arc length of the path at its start
};

class RrtStarPlanner final : public CentroidPlanner {
 public:
  RrtStarPlanner(const PlannerConfig& config, const RrtStarConfig& rrt);

  const char* name() const override { return to_string(Method::kRrtStar); }
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) override;
  bool add_moving_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                           const Eigen::Vector2d& velocity_mps) override;
  static constexpr double kMovingRecheckS = 0.5;  // [s] between predicted-path checks
  Setpoint step(double dt_s) override;
  void set_hold(bool hold) override { hold_.set(hold); }
  bool hold_requested() const override { return hold_.requested(); }
  Status status() const override { return status_; }
  FailureReason failure() const override { return failure_; }
  int failure_obstacle_id() const override { return failure_id_; }
  int replans() const override { return replans_; }
  int streamline_changes() const override { return changes_; }
  const Eigen::Vector2d& desired_position_m() const override { return x_; }
  std::size_t known_obstacles() const override { return obstacles_.size(); }

  const std::vector<DubinsSegment>& path() const { return path_; }
  double path_length_m() const;
  long long search_iterations() const { return iterations_; }  // over every search

 private:
  struct Pose {
    Eigen::Vector2d p{0.0, 0.0};
    double heading{0.0};
  };
  Pose pose_at(double s) const;  // moves the cursor forward only
  bool rest_is_clear(const detail::Circle& c) const;
  bool take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m);
  // The rest of the path against every moving obstacle's predicted centre.
  bool rest_is_clear_of_moving() const;
  bool search(const Pose& from);
  void fail(FailureReason r, int id);

  PlannerConfig config_;
  RrtStarConfig rrt_;
  SpeedProfile profile_;
  detail::KnownCircles obstacles_;
  detail::HoldRamp hold_;
  detail::SetpointTrack track_;
  Eigen::Vector2d approach_dir_{1.0, 0.0};  // unit, start -> goal
  std::vector<DubinsSegment> path_;
  mutable std::size_t cursor_{0};
  double s_m_{0.0};              // [m] arc length flown on path_
  double t_s_{0.0};              // [s] since the start
  Eigen::Vector2d x_{0.0, 0.0};  // [m] position at the next tick's start
  bool landed_{false};
  long long iterations_{0};
  Status status_{Status::kStarting};
  FailureReason failure_{FailureReason::kNone};
  int failure_id_{-1};
  int replans_{0};
  int changes_{0};
  double recheck_s_{0.0};  // [s] time since the last predicted-path check
};

}  // namespace coflow::planner
