#pragma once
// The comparison behind `coflow compare` (docs/comparison.md): every planner of
// make_planner() flown offline, obstacles revealed by sensing range as the planner process
// sees them, on a set of scenarios (seeded random ones and given files). This library
// returns results (per scenario, per planner, aggregates) and the text of each table; it
// reads scenario files but never parses a command line and never writes a file: the
// `coflow compare` command (tools/coflow/compare_cmd.cpp) does. Not a core: it times each
// replan with a clock.

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "coflow/planner/baselines.hpp"
#include "coflow/planner/centroid_planner.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::planner {

// The most random scenarios one comparison generates: at about a second per scenario (five
// planners) that is a quarter of an hour and 0.5 MB of YAML; a larger study runs seeds.
inline constexpr int kMaxRandomScenarios = 1000;

// deploy/scenarios/{single_obstacle,multi_obstacle_k35,multi_obstacle_k25}.yaml from the
// source tree or the install prefix ("" where missing).
std::vector<std::string> paper_scenario_files();

// A random mission: start at the origin, goal 6-10 m away within +-30 deg of +x (the
// paper's missions run along +x, and the as-printed doublet is fixed to +x), v_max in
// [1/3, 0.8] m/s and kappa_max in [2.5, 3.5] 1/m (the paper's), team of the paper's
// simulation (2 agents, 1.2 m grasp, 0.3 m robots), 1-4 obstacles of physical radius
// 0.1-0.4 m within 1.5 m of the straight line, at least 1 m between every inflated
// surface and start or goal and 0.5 m between inflated surfaces. Values are rounded to
// what the YAML writes, so a scenario read back is the same.
scenario::Scenario random_compare_scenario(std::mt19937_64& rng, int index);
// The moving-obstacle set (issue #29): missions as random_compare_scenario's; 1-4
// obstacles of physical radius 0.1-0.4 m crossing the straight line between 20 % and 80 %
// of its length at 45-135 deg to it, at 0.1-0.5 m/s (at most 3/4 of v_max, so that the
// team can outrun them), each timed to reach the line when the team, flying straight at
// v_max, would be there, +-3 s; their tracks keep their inflated circles 1 m from start
// and goal, and their physical surfaces 0.5 m apart while the team flies (length / v_max
// + 10 s; inflated circles may overlap). Named moving-NNN.
scenario::Scenario random_moving_compare_scenario(std::mt19937_64& rng, int index);
// The scenario as a file `coflow run` and `coflow plan` read (contract keys only).
std::string scenario_to_yaml(const scenario::Scenario& s, const std::string& comment);
// random_NNN.yaml: the file name of random scenario `index` (moving_NNN.yaml: of the moving set).
std::string random_scenario_file_name(int index, bool moving = false);

// One scenario as flown: its file, its contents and tuning.
struct CompareCase {
  std::string file;
  scenario::Scenario scenario;
  PlannerConfig base;  // tuning from the file's planner: section, dt_s of the comparison
  BaselineConfig baselines;
  bool record_paths{false};  // keep the flown paths (paths_<name>.csv and its figure)
};

// Reads a scenario file with the loader `coflow plan` and `coflow run` use, at planner tick
// dt_s. "" when `out` is filled; else one line naming the file, the key and the problem.
std::string load_compare_case(const std::string& file, double dt_s, CompareCase& out);

// The scenario's name as a file name: letters, digits, '-', '_' and '.' kept, anything
// else '_' (a name is free text; paths_<stem>.csv must stay inside the output folder).
std::string scenario_file_stem(const std::string& name);

struct FlightMetrics {
  std::string scenario;  // name
  std::string method;    // to_string(Method)
  double v_max_mps{0.0};
  double kappa_max_per_m{0.0};
  bool reached{false};          // flown position within arrival tolerances of the goal
  bool contact{false};          // flown position inside an inflated obstacle at some tick
  bool speed_ok{false};         // max speed <= v_max (1 + 1e-9)
  bool kappa_ok{false};         // max |kappa| <= kappa_max where speed >= kappa_min_speed
  bool success{false};          // reached && !contact && speed_ok && kappa_ok
  double flight_time_s{0.0};    // [s] until reached (else until the flight ended)
  double path_length_m{0.0};    // [m] of the flown path
  double max_speed_mps{0.0};    // [m/s]
  double max_kappa_per_m{0.0};  // [1/m] where speed >= kappa_min_speed
  double min_clearance_m{0.0};  // [m] to every inflated surface (sensed or not; <0: contact)
  double max_accel_mps2{0.0};   // [m/s^2] of the flown setpoint (the control input's driver)
  int replans{0};
  int path_changes{0};
  std::vector<double> replan_ms;  // [ms] wall time of each replan (the initial plan too)
  double step_us_mean{0.0};       // [us] mean wall time of step()
  std::string status;             // planner status at the end
  std::string failure;            // "" when reached
};

// Flies one planner offline: each tick, obstacles within sensing range of the planner's
// desired point are reported (as sense_obstacles does), then step(). `base` carries the
// tuning and dt; rows (optional) receive the flown path.
FlightMetrics fly(const scenario::Scenario& s, const PlannerConfig& base,
                  const BaselineConfig& baselines, Method method, double max_time_s,
                  std::vector<PlanRow>* rows = nullptr);

// One planner's flown path on one scenario, every 4th tick (50 Hz is plenty for a figure).
struct MethodPath {
  std::string method;
  std::vector<PlanRow> rows;
};

// Every planner on one scenario.
struct ScenarioResult {
  std::string file;
  scenario::Scenario scenario;
  std::vector<FlightMetrics> flights;  // one per kAllMethods, in that order
  std::vector<MethodPath> paths;       // when the case asked for them
};

// Flies every planner of kAllMethods on `c`, at most max_time_s simulated seconds each.
ScenarioResult fly_scenario(const CompareCase& c, double max_time_s);

// One planner over the whole set. Times and lengths are medians over the flights that
// reached the goal; ratios are to each scenario's own limits; NaN where nothing counted.
struct PlannerAggregate {
  std::string method;
  int runs{0}, success{0}, reached{0}, contact{0}, speed_violations{0}, kappa_violations{0};
  double time_med{0}, length_med{0}, length_ratio_med{0}, speed_ratio_med{0}, speed_ratio_max{0};
  double kappa_ratio_med{0}, kappa_ratio_max{0}, clearance_med{0}, clearance_min{0};
  double accel_med{0}, replan_ms_med{0}, replan_ms_max{0}, step_us_mean{0};
  int replans{0};
  std::map<std::string, int> failures;  // why a flight did not succeed -> how many
};

// What the set was, for the tables' header.
struct CompareSettings {
  int random_count{0};     // of the scenarios, how many were generated (the first ones)
  std::uint64_t seed{1};   // of the random ones
  double max_time_s{0.0};  // [s] simulated time per flight
  double dt_s{0.0};        // [s] planner tick
};

struct CompareResult {
  CompareSettings settings;
  std::vector<ScenarioResult> scenarios;   // paths may have been dropped (written already)
  std::vector<PlannerAggregate> planners;  // one per kAllMethods, in that order
};

// The aggregates over `scenarios` (their paths are not needed).
CompareResult summarize(std::vector<ScenarioResult> scenarios, const CompareSettings& settings);

// The text of each file `coflow compare` writes (formats: docs/comparison.md).
std::string runs_csv(const CompareResult& r);      // runs.csv: one row per scenario and planner
std::string summary_csv(const CompareResult& r);   // summary.csv: one row per planner
std::string summary_md(const CompareResult& r);    // summary.md: the table and why not
std::string summary_json(const CompareResult& r);  // summary.json: aggregates, runs, scenarios
std::string paths_csv(const ScenarioResult& s);    // paths_<stem>.csv ("" without paths)
std::string paths_file_name(const scenario::Scenario& s);  // paths_<stem>.csv

}  // namespace coflow::planner
