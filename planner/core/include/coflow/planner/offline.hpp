#pragma once
// Offline planning (`coflow plan`): the same Planner stepping as online, with obstacles
// revealed by sensing range as the desired centroid moves. Pure: no clock, no I/O.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "coflow/planner/centroid_planner.hpp"
#include "coflow/planner/config.hpp"
#include "coflow/planner/planner.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::planner {

// An obstacle of the world, as the sensing side knows it.
struct WorldObstacle {
  int id{0};
  Eigen::Vector2d center_m{0.0, 0.0};      // [m; world xy]
  double radius_m{0.0};                    // [m] physical radius (sensing is to this surface)
  double inflated_radius_m{0.0};           // [m] as the planner must avoid it
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s] constant; center_m is at t = 0

  // Centre at time t_s (exactly center_m for a static one).
  Eigen::Vector2d center_at(double t_s) const {
    return velocity_mps.isZero(0.0) ? center_m : Eigen::Vector2d(center_m + t_s * velocity_mps);
  }
};

// Reports obstacle o, seen at time t_s, to a planner: add_obstacle for a static one,
// add_moving_obstacle (centre now, velocity) for a moving one.
bool report_obstacle(CentroidPlanner& planner, const WorldObstacle& o, double t_s);
bool report_obstacle(Planner& planner, const WorldObstacle& o, double t_s);

// One row of centroid.csv: the filtered path.
struct PlanRow {
  double t_s;
  double x_m, y_m;
  double vx_mps, vy_mps;
  double kappa_per_m;
};

struct PlanResult {
  std::vector<PlanRow> rows;
  bool reached{false};
  double arrival_time_s{0.0};    // [s] first tick with Status::kArrived (else last tick)
  double final_distance_m{0.0};  // [m] filtered centroid to goal at the end
  double final_speed_mps{0.0};   // [m/s]
  double max_speed_mps{0.0};     // [m/s] over the filtered path
  double max_kappa_per_m{0.0};   // [1/m] over the filtered path where speed >= kappa_min_speed
  double max_kappa_any_speed_per_m{0.0};  // [1/m] over every row (ill-conditioned at rest)
  double min_clearance_m{0.0};            // [m] filtered centroid to the nearest inflated surface
  double raw_min_clearance_m{0.0};        // [m] the same for the desired (raw) centroid
  double max_accel_mps2{0.0};             // [m/s^2] over the filtered path
  int replans{0};                         // VCC searches (one per obstacle sensed while moving)
  int streamline_changes{0};              // of which moved to another streamline
  int obstacles_known{0};
  Status status{Status::kStarting};
  FailureReason failure_reason{FailureReason::kNone};
  std::string failure;  // "" when reached
};

// Reveals an obstacle when the desired centroid is within sensing_range_m of its
// physical surface (called every tick before step()), moving ones where they are at t_s
// (the planner's time). Returns how many became known.
int sense_obstacles(Planner& planner, const std::vector<WorldObstacle>& world,
                    double sensing_range_m, double t_s = 0.0);
int sense_obstacles(CentroidPlanner& planner, const std::vector<WorldObstacle>& world,
                    double sensing_range_m, double t_s = 0.0);

// Runs until arrived, failed or max_time_s (the paper's method: HpfPlanner over Planner).
PlanResult plan_offline(const PlannerConfig& config, const std::vector<WorldObstacle>& world,
                        double sensing_range_m, double max_time_s = 600.0);
// The same loop for any planner behind the interface; `config` gives dt_s, the goal and
// kappa_min_speed_mps (the speed below which curvature is not counted).
PlanResult plan_offline(CentroidPlanner& planner, const PlannerConfig& config,
                        const std::vector<WorldObstacle>& world, double sensing_range_m,
                        double max_time_s = 600.0);

// Scenario -> planner inputs (limits, start/goal; obstacles inflated by
// scenario::inflated_radius_m). `base` carries the tuning.
PlannerConfig planner_config_from(const scenario::Scenario& s, const PlannerConfig& base = {});
std::vector<WorldObstacle> world_obstacles_from(const scenario::Scenario& s);

}  // namespace coflow::planner
