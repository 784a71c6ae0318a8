#include "commands.hpp"

#include <filesystem>
#include <iostream>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/runtime/child_process.hpp"
#include "demo_summary.hpp"
#include "out_dir.hpp"
#include "scenario_check.hpp"
#include "summaries.hpp"

#if COFLOW_HAVE_PLANNER
#include "coflow/planner/plan_command.hpp"
#endif
#if COFLOW_HAVE_MOCAP
#include "coflow/mocap/mocap_decode.hpp"
#endif

namespace coflow::tools {

namespace fs = std::filesystem;

int plan(const std::string& scenario, const std::string& out, bool with_plot) {
#if COFLOW_HAVE_PLANNER
  // The same strict check as `coflow run`: a file is judged the same way by both.
  try {
    check::check_scenario_file(scenario);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  if (const std::string why = prepare_out_dir(out, OutKind::kPlan); !why.empty()) {
    std::cerr << "coflow plan: --out " << why << "\n";
    return 2;
  }
  planner::PlanCommandOptions o;
  o.plot = with_plot;
  return planner::run_plan_command(scenario, out, o);
#else
  (void)scenario;
  (void)out;
  (void)with_plot;
  std::cerr << "coflow plan: this build has no planner\n";
  return 2;
#endif
}

int check(const std::string& scenario) {
  try {
    const check::CheckedScenario c = check::check_scenario_file(scenario);
    std::cout << scenario << ": ok (" << c.scenario.name << ", " << c.scenario.team.agents
              << " agents, " << c.scenario.obstacles.size() << " obstacles"
              << (c.layout.uses_mocap_bridge() ? ", motion-capture bridge" : "") << ")\n";
    return 0;
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
}

int mocap_decode(const std::string& file, const std::string& up_axis) {
#if COFLOW_HAVE_MOCAP
  return mocap::run_mocap_decode(file, up_axis.at(0), std::cout, std::cerr);
#else
  (void)file;
  (void)up_axis;
  std::cerr << "coflow mocap decode: this build has no motion-capture bridge\n";
  return 2;
#endif
}

// Plots run with Debian's python3 and an argument vector (no shell: a folder name is
// never a command), from the scripts installed beside this program.
int plot(const std::string& dir) {
  if (!fs::is_directory(dir)) {
    std::cerr << "coflow plot: " << dir << ": not a folder\n";
    return 2;
  }
  const fs::path d(dir);
  std::vector<std::string> args;
  if (fs::exists(d / "truth.csv")) {
    args = {runtime::find_tool_file("plot_run.py"), dir};
  } else if (fs::exists(d / "centroid.csv")) {
    args = {runtime::find_tool_file("plot_plan.py"),
            "--csv",
            (d / "centroid.csv").string(),
            "--summary",
            (d / "summary.json").string(),
            "--out",
            (d / "plan.png").string()};
  } else {
    std::cerr << "coflow plot: " << dir
              << ": neither a run (truth.csv) nor a plan (centroid.csv)\n";
    return 2;
  }
  if (args[0].empty()) {
    std::cerr << "coflow plot: the plot scripts are not installed beside this program "
                 "(share/coflow/tools)\n";
    return 1;
  }
  const int rc = runtime::run_to_end("/usr/bin/python3", args);
  if (rc < 0) std::cerr << "coflow plot: /usr/bin/python3 could not run\n";
  return rc == 0 ? 0 : 1;
}

int demo(const RunArgs& in) {
  RunArgs args = in;
  if (args.scenario.empty()) args.scenario = dds::deploy_dir() + "/scenarios/single_obstacle.yaml";
  args.print_json = false;  // a person reads the lines below; summary.json keeps every number
  const int rc = run(args);
  if (rc == 2) return rc;  // bad input: nothing flew (an earlier run's summary is not this one)
  const nlohmann::json summary = read_json(fs::path(args.out) / "summary.json");
  if (!summary.is_object()) return rc;
  DemoSummaryContext ctx;
  ctx.out_dir = args.out;
  // The figures of the flight (best effort: a missing matplotlib does not fail the demo).
  ctx.has_figure = (rc == 0 || rc == 3) && plot(args.out) == 0;
  std::cout << demo_summary_text(summary, ctx);
  return rc;
}

}  // namespace coflow::tools
