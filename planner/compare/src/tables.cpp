// The text of each file `coflow compare` writes: runs.csv, summary.{csv,md,json} and the
// flown paths (formats: docs/comparison.md).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coflow/planner/compare.hpp"

namespace coflow::planner {

namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

double max_replan_ms(const FlightMetrics& m) {
  return m.replan_ms.empty() ? 0.0 : *std::max_element(m.replan_ms.begin(), m.replan_ms.end());
}

nlohmann::json run_json(const FlightMetrics& m) {
  return {{"scenario", m.scenario},
          {"method", m.method},
          {"v_max_mps", m.v_max_mps},
          {"kappa_max_per_m", m.kappa_max_per_m},
          {"success", m.success},
          {"reached", m.reached},
          {"contact", m.contact},
          {"speed_ok", m.speed_ok},
          {"kappa_ok", m.kappa_ok},
          {"flight_time_s", m.flight_time_s},
          {"path_length_m", m.path_length_m},
          {"max_speed_mps", m.max_speed_mps},
          {"max_kappa_per_m", m.max_kappa_per_m},
          {"min_clearance_m", finite_or_null(m.min_clearance_m)},
          {"max_accel_mps2", m.max_accel_mps2},
          {"replans", m.replans},
          {"path_changes", m.path_changes},
          {"replan_ms", m.replan_ms},
          {"step_us_mean", m.step_us_mean},
          {"status", m.status},
          {"failure", m.failure}};
}

nlohmann::json planner_json(const PlannerAggregate& a) {
  return {{"method", a.method},
          {"runs", a.runs},
          {"success", a.success},
          {"reached", a.reached},
          {"contact", a.contact},
          {"speed_violations", a.speed_violations},
          {"kappa_violations", a.kappa_violations},
          {"flight_time_med_s", finite_or_null(a.time_med)},
          {"path_length_med_m", finite_or_null(a.length_med)},
          {"path_length_vs_hpf_med", finite_or_null(a.length_ratio_med)},
          {"max_speed_over_vmax_med", finite_or_null(a.speed_ratio_med)},
          {"max_speed_over_vmax_max", finite_or_null(a.speed_ratio_max)},
          {"max_kappa_over_kmax_med", finite_or_null(a.kappa_ratio_med)},
          {"max_kappa_over_kmax_max", finite_or_null(a.kappa_ratio_max)},
          {"min_clearance_med_m", finite_or_null(a.clearance_med)},
          {"min_clearance_min_m", finite_or_null(a.clearance_min)},
          {"max_accel_med_mps2", finite_or_null(a.accel_med)},
          {"replans", a.replans},
          {"replan_ms_med", finite_or_null(a.replan_ms_med)},
          {"replan_ms_max", finite_or_null(a.replan_ms_max)},
          {"step_us_mean_med", finite_or_null(a.step_us_mean)},
          {"failures", a.failures}};
}

nlohmann::json scenario_json(const ScenarioResult& r) {
  const scenario::Scenario& s = r.scenario;
  nlohmann::json obs = nlohmann::json::array();
  for (const WorldObstacle& w : world_obstacles_from(s)) {
    nlohmann::json o = {{"center", {w.center_m.x(), w.center_m.y()}},
                        {"radius_m", w.radius_m},
                        {"inflated_radius_m", w.inflated_radius_m}};
    // Moving ones only (centre at t = 0): static summaries stay as they were.
    if (!w.velocity_mps.isZero(0.0)) o["velocity_mps"] = {w.velocity_mps.x(), w.velocity_mps.y()};
    obs.push_back(o);
  }
  return {{"name", s.name},
          {"file", r.file},
          {"paths_file", paths_file_name(s)},
          {"start", {s.start_m.x(), s.start_m.y()}},
          {"goal", {s.goal_m.x(), s.goal_m.y()}},
          {"v_max_mps", s.constraints.v_max_mps},
          {"kappa_max_per_m", s.constraints.kappa_max_per_m},
          {"sensing_range_m", s.sensing_range_m},
          {"obstacles", obs}};
}

void md_row(const PlannerAggregate& a, std::ostream& md) {
  md << "| " << a.method << " | " << a.success << "/" << a.runs << " | " << a.reached << " | "
     << a.contact << " | " << a.speed_violations << " | " << a.kappa_violations << " | "
     << fmt(a.time_med, 1) << " | " << fmt(a.length_med, 2) << " | " << fmt(a.length_ratio_med, 3)
     << " | " << fmt(a.speed_ratio_med, 2) << ", " << fmt(a.speed_ratio_max, 2) << " | "
     << fmt(a.kappa_ratio_med, 2) << ", " << fmt(a.kappa_ratio_max, 1) << " | "
     << fmt(a.clearance_med, 3) << ", " << fmt(a.clearance_min, 3) << " | " << fmt(a.accel_med, 2)
     << " | " << fmt(a.replan_ms_med, 2) << ", " << fmt(a.replan_ms_max, 1) << " | "
     << fmt(a.step_us_mean, 2) << " |\n";
}

}  // namespace

std::string runs_csv(const CompareResult& r) {
  std::ostringstream csv;
  csv << "scenario,method,v_max_mps,kappa_max_per_m,success,reached,contact,speed_ok,kappa_ok,"
         "flight_time_s,path_length_m,max_speed_mps,max_kappa_per_m,min_clearance_m,"
         "max_accel_mps2,replans,path_changes,replan_ms_max,step_us_mean,status,failure\n"
      << std::setprecision(9);
  for (const ScenarioResult& s : r.scenarios)
    for (const FlightMetrics& m : s.flights)
      csv << m.scenario << ',' << m.method << ',' << m.v_max_mps << ',' << m.kappa_max_per_m << ','
          << m.success << ',' << m.reached << ',' << m.contact << ',' << m.speed_ok << ','
          << m.kappa_ok << ',' << m.flight_time_s << ',' << m.path_length_m << ','
          << m.max_speed_mps << ',' << m.max_kappa_per_m << ',' << m.min_clearance_m << ','
          << m.max_accel_mps2 << ',' << m.replans << ',' << m.path_changes << ','
          << max_replan_ms(m) << ',' << m.step_us_mean << ',' << m.status << ",\"" << m.failure
          << "\"\n";
  return csv.str();
}

std::string summary_csv(const CompareResult& r) {
  std::ostringstream scsv;
  scsv << "method,runs,success,reached,contact,speed_violations,kappa_violations,flight_time_med_s,"
          "path_length_med_m,path_length_vs_hpf_med,max_speed_over_vmax_med,"
          "max_speed_over_vmax_max,max_kappa_over_kmax_med,max_kappa_over_kmax_max,"
          "min_clearance_med_m,min_clearance_min_m,max_accel_med_mps2,replans,replan_ms_med,"
          "replan_ms_max,step_us_mean_med\n"
       << std::setprecision(6);
  for (const PlannerAggregate& a : r.planners)
    scsv << a.method << ',' << a.runs << ',' << a.success << ',' << a.reached << ',' << a.contact
         << ',' << a.speed_violations << ',' << a.kappa_violations << ',' << a.time_med << ','
         << a.length_med << ',' << a.length_ratio_med << ',' << a.speed_ratio_med << ','
         << a.speed_ratio_max << ',' << a.kappa_ratio_med << ',' << a.kappa_ratio_max << ','
         << a.clearance_med << ',' << a.clearance_min << ',' << a.accel_med << ',' << a.replans
         << ',' << a.replan_ms_med << ',' << a.replan_ms_max << ',' << a.step_us_mean << '\n';
  return scsv.str();
}

std::string summary_md(const CompareResult& r) {
  const CompareSettings& o = r.settings;
  const int n_cases = static_cast<int>(r.scenarios.size());
  std::ostringstream md;
  md << "Planners flown offline on " << n_cases << " scenarios (" << o.random_count
     << " random, seed " << o.seed << ", plus " << n_cases - o.random_count << " given), dt "
     << o.dt_s * 1e3 << " ms, at most " << o.max_time_s
     << " s each. Ratios are to each scenario's limits; times and lengths are medians over the "
        "flights that reached the goal; compute times are wall time on this machine.\n\n";
  md << "| planner | success | reached | contact | v > v_max | kappa > kappa_max | flight time [s] "
        "| path length [m] | length / hpf | max v / v_max (med, max) | max kappa / kappa_max "
        "(med, max) | min clearance [m] (med, min) | max accel [m/s^2] (med) | replan [ms] "
        "(med, max) | step [us] |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PlannerAggregate& a : r.planners) md_row(a, md);
  md << "\nWhy the others did not succeed:\n\n";
  for (const PlannerAggregate& a : r.planners)
    for (const auto& [why, n] : a.failures)
      md << "- " << a.method << ": " << n << " x " << why << '\n';
  return md.str();
}

std::string summary_json(const CompareResult& r) {
  nlohmann::json js;
  js["scenarios"] = r.scenarios.size();
  js["random"] = r.settings.random_count;
  js["seed"] = r.settings.seed;
  js["dt_s"] = r.settings.dt_s;
  js["max_time_s"] = r.settings.max_time_s;
  nlohmann::json files = nlohmann::json::array(), runs = nlohmann::json::array(),
                 list = nlohmann::json::array(), planners = nlohmann::json::array();
  for (const ScenarioResult& s : r.scenarios) {
    files.push_back(s.file);
    for (const FlightMetrics& m : s.flights) runs.push_back(run_json(m));
    list.push_back(scenario_json(s));
  }
  for (const PlannerAggregate& a : r.planners) planners.push_back(planner_json(a));
  js["files"] = files;
  js["planners"] = planners;
  js["runs"] = runs;
  js["scenario_list"] = list;
  return js.dump(1) + "\n";
}

std::string paths_csv(const ScenarioResult& s) {
  if (s.paths.empty()) return {};
  std::ostringstream paths;
  paths << "method,t,x,y,vx,vy,kappa\n" << std::setprecision(9);
  for (const MethodPath& p : s.paths)
    for (const PlanRow& row : p.rows)
      paths << p.method << ',' << row.t_s << ',' << row.x_m << ',' << row.y_m << ',' << row.vx_mps
            << ',' << row.vy_mps << ',' << row.kappa_per_m << '\n';
  return paths.str();
}

std::string paths_file_name(const scenario::Scenario& s) {
  return "paths_" + scenario_file_stem(s.name) + ".csv";
}

}  // namespace coflow::planner
