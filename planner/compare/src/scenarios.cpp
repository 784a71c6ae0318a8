// The scenarios of a comparison: the paper's files, the seeded random set and its YAML,
// and any file read back as `coflow plan` reads it.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <system_error>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/planner/compare.hpp"
#include "coflow/planner/plan_command.hpp"

namespace coflow::planner {

namespace {

namespace fs = std::filesystem;

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

std::string num(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

std::string padded3(int index) {
  std::ostringstream o;
  o << std::setw(3) << std::setfill('0') << index;
  return o.str();
}

// Obstacles along the straight line from start to goal, kept apart from start, goal and
// each other (random_compare_scenario's rules).
void add_random_obstacles(std::mt19937_64& rng, int want, scenario::Scenario& s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector2d dir = s.goal_m.normalized();
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  const double len = s.goal_m.norm();
  for (int tries = 0; tries < 500 && static_cast<int>(s.obstacles.size()) < want; ++tries) {
    scenario::Obstacle o;
    o.radius_m = round3(0.1 + 0.3 * u(rng));
    const Eigen::Vector2d c =
        dir * (len * (0.15 + 0.7 * u(rng))) + normal * ((2.0 * u(rng) - 1.0) * 1.5);
    o.center_m = {round3(c.x()), round3(c.y())};
    const double r = scenario::inflated_radius_m(s, o);
    bool ok =
        (o.center_m - s.start_m).norm() - r >= 1.0 && (o.center_m - s.goal_m).norm() - r >= 1.0;
    for (const scenario::Obstacle& other : s.obstacles)
      ok = ok &&
           (o.center_m - other.center_m).norm() - r - scenario::inflated_radius_m(s, other) >= 0.5;
    if (ok) s.obstacles.push_back(o);
  }
}

// Closest approach over [0, horizon_s] of two points moving at constant velocity.
double closest_approach_m(const Eigen::Vector2d& dp, const Eigen::Vector2d& dv, double horizon_s) {
  const double v2 = dv.squaredNorm();
  const double t = v2 > 0.0 ? std::clamp(-dp.dot(dv) / v2, 0.0, horizon_s) : 0.0;
  return (dp + t * dv).norm();
}

// Distance from p to the line through a along unit direction d.
double line_distance_m(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& d) {
  const Eigen::Vector2d r = p - a;
  return std::fabs(r.x() * d.y() - r.y() * d.x());
}

// Obstacles crossing the straight line start -> goal (random_moving_compare_scenario's rules).
void add_crossing_obstacles(std::mt19937_64& rng, int want, scenario::Scenario& s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector2d dir = s.goal_m.normalized();
  const double len = s.goal_m.norm();
  const double v = s.constraints.v_max_mps;
  for (int tries = 0; tries < 500 && static_cast<int>(s.obstacles.size()) < want; ++tries) {
    scenario::Obstacle o;
    o.radius_m = round3(0.1 + 0.3 * u(rng));
    const double along = len * (0.2 + 0.6 * u(rng));
    // 45-135 deg to the line, either way; 0.1-0.5 m/s, at most 3/4 of v_max.
    const double angle = (u(rng) < 0.5 ? 1.0 : -1.0) * (M_PI / 4.0 + u(rng) * M_PI / 2.0);
    const double speed = std::min(0.1 + 0.4 * u(rng), 0.75 * v);
    const Eigen::Vector2d heading(std::cos(angle) * dir.x() - std::sin(angle) * dir.y(),
                                  std::sin(angle) * dir.x() + std::cos(angle) * dir.y());
    o.velocity_mps = {round3(speed * heading.x()), round3(speed * heading.y())};
    // Timed to meet the team near the crossing: its time there at v_max (after the start
    // ramp, about 1.875 v / a / 2 = 1.9 v s), give or take 3 s.
    const double t_cross = along / v + 1.9 * v + (2.0 * u(rng) - 1.0) * 3.0;
    const Eigen::Vector2d c = dir * along - t_cross * o.velocity_mps;
    o.center_m = {round3(c.x()), round3(c.y())};
    const double r = scenario::inflated_radius_m(s, o);
    const Eigen::Vector2d track = o.velocity_mps.normalized();
    // Never over the start nor the goal, and apart from the others all along.
    bool ok = line_distance_m(s.start_m, o.center_m, track) - r >= 1.0 &&
              line_distance_m(s.goal_m, o.center_m, track) - r >= 1.0;
    // Physical surfaces 0.5 m apart while the team flies (straight at v_max, plus 10 s):
    // two people do not walk through each other. Their inflated circles may overlap (the
    // team then goes round both).
    const double horizon_s = len / v + 10.0;
    for (const scenario::Obstacle& other : s.obstacles)
      ok = ok && closest_approach_m(o.center_m - other.center_m,
                                    o.velocity_mps - other.velocity_mps, horizon_s) -
                         o.radius_m - other.radius_m >=
                     0.5;
    if (ok) s.obstacles.push_back(o);
  }
}

}  // namespace

std::vector<std::string> paper_scenario_files() {
  std::vector<std::string> out;
  for (const char* name : {"single_obstacle", "multi_obstacle_k35", "multi_obstacle_k25"}) {
    std::error_code ec;
    const fs::path src = fs::path(COFLOW_SCENARIOS_SOURCE) / (std::string(name) + ".yaml");
    const fs::path inst = fs::path(COFLOW_SCENARIOS_INSTALLED) / (std::string(name) + ".yaml");
    out.push_back(fs::exists(src, ec) ? src.string() : fs::exists(inst, ec) ? inst.string() : "");
  }
  return out;
}

namespace {
// The course both random sets fly: a goal 6-10 m away within 30 degrees of +x, the limits, and
// how many obstacles to place (drawn in this order: the sets' seeds depend on it).
scenario::Scenario random_course(std::mt19937_64& rng, const std::string& name, int* want) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  scenario::Scenario s;
  s.name = name;
  s.start_m = {0.0, 0.0};
  const double heading = (2.0 * u(rng) - 1.0) * M_PI / 6.0;
  const double length = 6.0 + 4.0 * u(rng);
  s.goal_m = {round3(length * std::cos(heading)), round3(length * std::sin(heading))};
  s.constraints.v_max_mps = round3(1.0 / 3.0 + (0.8 - 1.0 / 3.0) * u(rng));
  s.constraints.kappa_max_per_m = round3(2.5 + u(rng));
  s.altitude_m = 1.0;
  s.sensing_range_m = 2.0;
  *want = 1 + std::min(3, static_cast<int>(4.0 * u(rng)));
  return s;
}
}  // namespace

scenario::Scenario random_compare_scenario(std::mt19937_64& rng, int index) {
  int want = 0;
  scenario::Scenario s = random_course(rng, "random-" + padded3(index), &want);
  add_random_obstacles(rng, want, s);
  return s;
}

scenario::Scenario random_moving_compare_scenario(std::mt19937_64& rng, int index) {
  int want = 0;
  scenario::Scenario s = random_course(rng, "moving-" + padded3(index), &want);
  add_crossing_obstacles(rng, want, s);
  return s;
}

std::string scenario_to_yaml(const scenario::Scenario& s, const std::string& comment) {
  std::ostringstream y;
  if (!comment.empty()) y << "# " << comment << '\n';
  y << "name: " << s.name << '\n';
  y << "start: [" << num(s.start_m.x()) << ", " << num(s.start_m.y()) << "]\n";
  y << "goal: [" << num(s.goal_m.x()) << ", " << num(s.goal_m.y()) << "]\n";
  y << "altitude: " << num(s.altitude_m) << '\n';
  y << "constraints:\n  v_max: " << num(s.constraints.v_max_mps)
    << "\n  kappa_max: " << num(s.constraints.kappa_max_per_m) << '\n';
  y << "obstacles:\n";
  for (const scenario::Obstacle& o : s.obstacles) {
    y << "  - {center: [" << num(o.center_m.x()) << ", " << num(o.center_m.y())
      << "], radius: " << num(o.radius_m);
    if (o.moving())
      y << ", velocity: [" << num(o.velocity_mps.x()) << ", " << num(o.velocity_mps.y()) << "]";
    y << "}\n";
  }
  y << "sensing_range: " << num(s.sensing_range_m) << '\n';
  y << "team:\n  agents: " << s.team.agents
    << "\n  grasp_distance: " << num(s.team.grasp_distance_m)
    << "\n  robot_radius: " << num(s.team.robot_radius_m) << '\n';
  return y.str();
}

std::string random_scenario_file_name(int index, bool moving) {
  return (moving ? "moving_" : "random_") + padded3(index) + ".yaml";
}

std::string load_compare_case(const std::string& file, double dt_s, CompareCase& out) {
  CompareCase c;
  c.file = file;
  try {
    const config::Node root = config::Node::load_file(file);
    c.scenario = config::load_scenario(root);
    c.base = load_planner_config(root);
    c.baselines = load_baseline_config(root);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  c.base.dt_s = dt_s;
  const char* bad = validate_config(planner_config_from(c.scenario, c.base));
  if (bad == nullptr) bad = validate_baseline_config(c.baselines);
  if (bad != nullptr) return file + ": planner." + bad + ": out of range";
  out = std::move(c);
  return {};
}

std::string scenario_file_stem(const std::string& name) {
  std::string stem = name;
  for (char& ch : stem) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '-' || ch == '_' || ch == '.';
    if (!keep) ch = '_';
  }
  return stem;
}

}  // namespace coflow::planner
