#include "coflow/planner/offline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coflow::planner {

bool report_obstacle(Planner& planner, const WorldObstacle& o, double t_s) {
  if (o.velocity_mps.isZero(0.0))
    return planner.add_obstacle(o.id, o.center_m, o.inflated_radius_m);
  return planner.add_moving_obstacle(o.id, o.center_at(t_s), o.inflated_radius_m, o.velocity_mps);
}

bool report_obstacle(CentroidPlanner& planner, const WorldObstacle& o, double t_s) {
  if (o.velocity_mps.isZero(0.0))
    return planner.add_obstacle(o.id, o.center_m, o.inflated_radius_m);
  return planner.add_moving_obstacle(o.id, o.center_at(t_s), o.inflated_radius_m, o.velocity_mps);
}

int sense_obstacles(Planner& planner, const std::vector<WorldObstacle>& world,
                    double sensing_range_m, double t_s) {
  int added = 0;
  const Eigen::Vector2d& x = planner.desired_position_m();
  for (const WorldObstacle& o : world) {
    if ((x - o.center_at(t_s)).norm() - o.radius_m <= sensing_range_m &&
        report_obstacle(planner, o, t_s))
      ++added;
  }
  return added;
}

int sense_obstacles(CentroidPlanner& planner, const std::vector<WorldObstacle>& world,
                    double sensing_range_m, double t_s) {
  int added = 0;
  // A copy: a baseline may move its desired point when it takes an obstacle in.
  const Eigen::Vector2d x = planner.desired_position_m();
  for (const WorldObstacle& o : world) {
    if ((x - o.center_at(t_s)).norm() - o.radius_m <= sensing_range_m &&
        report_obstacle(planner, o, t_s))
      ++added;
  }
  return added;
}

PlanResult plan_offline(const PlannerConfig& config, const std::vector<WorldObstacle>& world,
                        double sensing_range_m, double max_time_s) {
  HpfPlanner planner(config);
  return plan_offline(planner, config, world, sensing_range_m, max_time_s);
}

PlanResult plan_offline(CentroidPlanner& planner, const PlannerConfig& config,
                        const std::vector<WorldObstacle>& world, double sensing_range_m,
                        double max_time_s) {
  PlanResult r;
  const auto steps = static_cast<std::size_t>(std::ceil(max_time_s / config.dt_s));
  r.rows.reserve(std::min<std::size_t>(steps + 1, 1000000));
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  r.raw_min_clearance_m = std::numeric_limits<double>::infinity();
  const auto clearance = [&world](const Eigen::Vector2d& p, double t_s) {
    double c = std::numeric_limits<double>::infinity();
    for (const WorldObstacle& o : world)
      c = std::min(c, (p - o.center_at(t_s)).norm() - o.inflated_radius_m);
    return c;
  };
  bool arrived = false;
  // The planners' own clock: the same sum of dt_s, so moving obstacles agree bit for bit.
  double t_s = 0.0;
  for (std::size_t k = 0; k <= steps; ++k) {
    sense_obstacles(planner, world, sensing_range_m, t_s);
    r.raw_min_clearance_m =
        std::min(r.raw_min_clearance_m, clearance(planner.desired_position_m(), t_s));
    const Setpoint sp = planner.step(config.dt_s);
    t_s += config.dt_s;
    r.rows.push_back({sp.t_s, sp.position_m.x(), sp.position_m.y(), sp.velocity_mps.x(),
                      sp.velocity_mps.y(), sp.kappa_per_m});
    const double speed = sp.velocity_mps.norm();
    r.max_speed_mps = std::max(r.max_speed_mps, speed);
    r.max_kappa_any_speed_per_m = std::max(r.max_kappa_any_speed_per_m, std::fabs(sp.kappa_per_m));
    if (speed >= config.kappa_min_speed_mps)
      r.max_kappa_per_m = std::max(r.max_kappa_per_m, std::fabs(sp.kappa_per_m));
    r.max_accel_mps2 = std::max(r.max_accel_mps2, sp.acceleration_mps2.norm());
    r.min_clearance_m = std::min(r.min_clearance_m, clearance(sp.position_m, sp.t_s));
    r.final_distance_m = (sp.position_m - config.goal_m).norm();
    r.final_speed_mps = speed;
    r.arrival_time_s = sp.t_s;
    if (sp.status == Status::kArrived) {
      arrived = true;
      break;
    }
    if (sp.status == Status::kFailed) break;
  }
  r.reached = arrived;
  r.status = planner.status();
  r.replans = planner.replans();
  r.streamline_changes = planner.streamline_changes();
  r.obstacles_known = static_cast<int>(planner.known_obstacles());
  r.failure_reason = planner.failure();
  if (!arrived) {
    if (planner.status() == Status::kFailed) {
      r.failure = to_string(planner.failure());
      if (planner.failure_obstacle_id() >= 0)
        r.failure += " (obstacle " + std::to_string(planner.failure_obstacle_id()) + ")";
    } else {
      r.failure = "goal not reached within " + std::to_string(max_time_s) + " s";
    }
  }
  return r;
}

PlannerConfig planner_config_from(const scenario::Scenario& s, const PlannerConfig& base) {
  PlannerConfig c = base;
  c.start_m = s.start_m;
  c.goal_m = s.goal_m;
  c.v_max_mps = s.constraints.v_max_mps;
  c.kappa_max_per_m = s.constraints.kappa_max_per_m;
  return c;
}

std::vector<WorldObstacle> world_obstacles_from(const scenario::Scenario& s) {
  std::vector<WorldObstacle> w;
  w.reserve(s.obstacles.size());
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const scenario::Obstacle& o = s.obstacles[i];
    w.push_back({static_cast<int>(i), o.center_m, o.radius_m, scenario::inflated_radius_m(s, o),
                 o.velocity_mps});
  }
  return w;
}

}  // namespace coflow::planner
