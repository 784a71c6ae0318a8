#include "coflow/planner/plan_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <system_error>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/planner/factory.hpp"
#include "coflow/runtime/child_process.hpp"

namespace coflow::planner {

namespace {

namespace fs = std::filesystem;

// JSON has no infinity: a clearance with no obstacle at all is written as null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

bool write_csv(const fs::path& path, const PlanResult& r) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) return false;
  out << "t,x,y,vx,vy,kappa\n" << std::setprecision(9);
  for (const PlanRow& row : r.rows)
    out << row.t_s << ',' << row.x_m << ',' << row.y_m << ',' << row.vx_mps << ',' << row.vy_mps
        << ',' << row.kappa_per_m << '\n';
  return static_cast<bool>(out);
}

nlohmann::json summary_json(const scenario::Scenario& s, const PlannerConfig& c,
                            const std::vector<WorldObstacle>& world, const PlanResult& r,
                            double compute_ms, Method method) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["method"] = to_string(method);
  j["reached"] = r.reached;
  j["arrival_time_s"] = r.arrival_time_s;
  j["final_distance_m"] = r.final_distance_m;
  j["final_speed_mps"] = r.final_speed_mps;
  j["max_speed_mps"] = r.max_speed_mps;
  j["max_kappa"] = r.max_kappa_per_m;
  j["max_kappa_any_speed"] = r.max_kappa_any_speed_per_m;
  j["min_clearance_m"] = finite_or_null(r.min_clearance_m);
  j["raw_min_clearance_m"] = finite_or_null(r.raw_min_clearance_m);
  j["max_accel_mps2"] = r.max_accel_mps2;
  j["replans"] = r.replans;
  j["streamline_changes"] = r.streamline_changes;
  j["obstacles_known"] = r.obstacles_known;
  j["compute_time_ms"] = compute_ms;
  j["status"] = to_string(r.status);
  j["failure"] = r.reached ? nlohmann::json(nullptr) : nlohmann::json(r.failure);
  j["limits"] = {{"v_max_mps", c.v_max_mps},
                 {"kappa_max_per_m", c.kappa_max_per_m},
                 {"kappa_min_speed_mps", c.kappa_min_speed_mps}};
  j["start"] = {c.start_m.x(), c.start_m.y()};
  j["goal"] = {c.goal_m.x(), c.goal_m.y()};
  j["sensing_range_m"] = s.sensing_range_m;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const WorldObstacle& o : world) {
    nlohmann::json ob = {{"id", o.id},
                         {"center", {o.center_m.x(), o.center_m.y()}},
                         {"radius_m", o.radius_m},
                         {"inflated_radius_m", o.inflated_radius_m}};
    // Only moving ones carry it (centre at t = 0): static plans' summaries stay as they were.
    if (!o.velocity_mps.isZero(0.0)) ob["velocity_mps"] = {o.velocity_mps.x(), o.velocity_mps.y()};
    obstacles.push_back(ob);
  }
  j["obstacles"] = obstacles;
  return j;
}

void plot(const fs::path& dir) {
  const fs::path png = dir / "plan.png";
  std::error_code ec;
  fs::remove(png, ec);  // never leave the plot of an earlier run
  const std::string script = runtime::find_tool_file("plot_plan.py");
  if (script.empty()) {
    std::cerr << "coflow: warning: plot_plan.py is not installed beside this program "
                 "(share/coflow/tools); plan.png not written\n";
    return;
  }
  const int rc = runtime::run_to_end("/usr/bin/python3",
                                     {script, "--csv", (dir / "centroid.csv").string(), "--summary",
                                      (dir / "summary.json").string(), "--out", png.string()});
  if (rc != 0)
    std::cerr << "coflow: warning: /usr/bin/python3 with matplotlib is needed for plan.png ("
              << (rc < 0 ? std::string("python3 not runnable") : "exit " + std::to_string(rc))
              << "); centroid.csv and summary.json are written\n";
}

}  // namespace

int run_plan_command(const std::string& scenario_path, const std::string& out_dir) {
  return run_plan_command(scenario_path, out_dir, PlanCommandOptions{});
}

int run_plan_command(const std::string& scenario_path, const std::string& out_dir,
                     const PlanCommandOptions& options) {
  scenario::Scenario s;
  PlannerConfig c;
  double max_time_s = 600.0;
  Method method = Method::kHpf;
  BaselineConfig baselines;
  try {
    const config::Node root = config::Node::load_file(scenario_path);
    s = config::load_scenario(root);
    c = planner_config_from(s, load_planner_config(root));
    max_time_s = load_max_time_s(root);
    method = load_planner_method(root);
    baselines = load_baseline_config(root);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  if (const char* bad = validate_config(c)) {
    std::cerr << "coflow: " << scenario_path << ": planner." << bad << ": out of range\n";
    return 2;
  }
  if (const char* bad = validate_baseline_config(baselines)) {
    std::cerr << "coflow: " << scenario_path << ": planner." << bad << ": out of range\n";
    return 2;
  }
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    std::cerr << "coflow: " << out_dir << ": cannot create the output directory: " << ec.message()
              << '\n';
    return 2;
  }

  const std::vector<WorldObstacle> world = world_obstacles_from(s);
  const auto t0 = std::chrono::steady_clock::now();  // the only clock: compute time
  const std::unique_ptr<CentroidPlanner> planner = make_planner(method, c, baselines);
  const PlanResult r = plan_offline(*planner, c, world, s.sensing_range_m, max_time_s);
  const double compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  if (!write_csv(dir / "centroid.csv", r)) {
    std::cerr << "coflow: " << (dir / "centroid.csv").string() << ": cannot write\n";
    return 2;
  }
  {
    std::ofstream js(dir / "summary.json", std::ios::trunc);
    js << summary_json(s, c, world, r, compute_ms, method).dump(2) << '\n';
    if (!js) {
      std::cerr << "coflow: " << (dir / "summary.json").string() << ": cannot write\n";
      return 2;
    }
  }
  if (options.plot) plot(dir);
  if (!r.reached) {
    std::cerr << "coflow: " << scenario_path << ": planning failed: " << r.failure << '\n';
    return 3;
  }
  return 0;
}

}  // namespace coflow::planner
