// One planner flown offline on one scenario, measured as docs/comparison.md says.
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "coflow/planner/compare.hpp"
#include "coflow/planner/factory.hpp"

namespace coflow::planner {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Sensing as sense_obstacles(): from the planner's desired point, to the physical surface;
// each obstacle reported once, its replan (if any) timed.
// Moving ones where they are at t_s, with their velocity.
void sense(CentroidPlanner& planner, const std::vector<WorldObstacle>& world,
           double sensing_range_m, double t_s, std::vector<bool>& known, FlightMetrics& m) {
  const Eigen::Vector2d x = planner.desired_position_m();
  for (std::size_t i = 0; i < world.size(); ++i) {
    const WorldObstacle& o = world[i];
    if (known[i] || (x - o.center_at(t_s)).norm() - o.radius_m > sensing_range_m) continue;
    known[i] = true;
    const int before = planner.replans();
    const auto t0 = Clock::now();
    report_obstacle(planner, o, t_s);
    const double ms = ms_since(t0);
    if (planner.replans() > before) m.replan_ms.push_back(ms);
  }
}

// One flown setpoint into the metrics; true when it is at the goal (within tolerances).
bool record(const Setpoint& sp, const PlannerConfig& c, const std::vector<WorldObstacle>& world,
            Eigen::Vector2d& prev, FlightMetrics& m) {
  m.path_length_m += (sp.position_m - prev).norm();
  prev = sp.position_m;
  const double speed = sp.velocity_mps.norm();
  m.max_speed_mps = std::max(m.max_speed_mps, speed);
  if (speed >= c.kappa_min_speed_mps)
    m.max_kappa_per_m = std::max(m.max_kappa_per_m, std::fabs(sp.kappa_per_m));
  m.max_accel_mps2 = std::max(m.max_accel_mps2, sp.acceleration_mps2.norm());
  for (const WorldObstacle& o : world)
    m.min_clearance_m = std::min(
        m.min_clearance_m, (sp.position_m - o.center_at(sp.t_s)).norm() - o.inflated_radius_m);
  m.flight_time_s = sp.t_s;
  return (sp.position_m - c.goal_m).norm() <= c.arrival_tolerance_m &&
         speed <= c.arrival_speed_tolerance_mps;
}

// The verdicts once the flight has ended.
void judge(const CentroidPlanner& planner, const PlannerConfig& c, double max_time_s,
           FlightMetrics& m) {
  m.replans = planner.replans();
  m.path_changes = planner.streamline_changes();
  m.contact = m.min_clearance_m < 0.0;
  m.speed_ok = m.max_speed_mps <= c.v_max_mps * (1.0 + 1e-9);
  m.kappa_ok = m.max_kappa_per_m <= c.kappa_max_per_m;
  m.success = m.reached && !m.contact && m.speed_ok && m.kappa_ok;
  m.status = to_string(planner.status());
  if (m.reached) return;
  if (planner.status() == Status::kFailed) {
    m.failure = to_string(planner.failure());
  } else {
    std::ostringstream o;
    o << "goal not reached within " << max_time_s << " s";
    m.failure = o.str();
  }
}

}  // namespace

FlightMetrics fly(const scenario::Scenario& s, const PlannerConfig& base,
                  const BaselineConfig& baselines, Method method, double max_time_s,
                  std::vector<PlanRow>* rows) {
  FlightMetrics m;
  m.scenario = s.name;
  m.method = to_string(method);
  const PlannerConfig c = planner_config_from(s, base);
  m.v_max_mps = c.v_max_mps;
  m.kappa_max_per_m = c.kappa_max_per_m;
  const std::vector<WorldObstacle> world = world_obstacles_from(s);
  const auto t_make = Clock::now();
  const std::unique_ptr<CentroidPlanner> planner = make_planner(method, c, baselines);
  const double make_ms = ms_since(t_make);
  if (planner->replans() > 0) m.replan_ms.push_back(make_ms);  // an initial search (RRT*)
  std::vector<bool> known(world.size(), false);
  m.min_clearance_m = std::numeric_limits<double>::infinity();
  const auto steps = static_cast<std::size_t>(std::ceil(max_time_s / c.dt_s));
  double step_us = 0.0;
  std::size_t stepped = 0;
  Eigen::Vector2d prev = c.start_m;
  double t_s = 0.0;  // the planners' clock: the same sum of dt_s
  for (std::size_t k = 0; k <= steps; ++k) {
    sense(*planner, world, s.sensing_range_m, t_s, known, m);
    const auto t0 = Clock::now();
    const Setpoint sp = planner->step(c.dt_s);
    t_s += c.dt_s;
    step_us += 1e3 * ms_since(t0);
    ++stepped;
    if (rows != nullptr)
      rows->push_back({sp.t_s, sp.position_m.x(), sp.position_m.y(), sp.velocity_mps.x(),
                       sp.velocity_mps.y(), sp.kappa_per_m});
    m.reached = record(sp, c, world, prev, m);
    if (m.reached || sp.status == Status::kFailed) break;
  }
  m.step_us_mean = stepped > 0 ? step_us / static_cast<double>(stepped) : 0.0;
  judge(*planner, c, max_time_s, m);
  return m;
}

}  // namespace coflow::planner
