// `coflow run`: every process of a scenario on loopback DDS, supervised; summary merged.
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/security.hpp"
#include "coflow/node/context.hpp"
#include "commands.hpp"
#include "launcher.hpp"
#include "out_dir.hpp"
#include "run_registry.hpp"
#include "scenario_check.hpp"
#include "summaries.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The progress line: the simulator's truth, read from DDS once a second.
class Progress {
 public:
  explicit Progress(const dds::ParticipantOptions& o)
      : participant_(o), truth_(participant_, dds::kTruthTopic) {}
  void print(double elapsed_s) {
    if (truth_.take_latest(latest_)) have_ = true;
    if (!have_) {
      std::fprintf(stderr, "\rcoflow run: %5.1f s  waiting for the simulator...", elapsed_s);
    } else {
      const double sim_s = 1e-9 * static_cast<double>(latest_.sample_time_ns());
      std::fprintf(stderr,
                   "\rcoflow run: %5.1f s  sim %6.2f s (x%.1f)  payload (%5.2f, %5.2f, %4.2f) m  "
                   "internal force %5.2f N ",
                   elapsed_s, sim_s, elapsed_s > 0 ? sim_s / elapsed_s : 0.0,
                   latest_.payload().position_m().x(), latest_.payload().position_m().y(),
                   latest_.payload().position_m().z(), latest_.internal_force_n());
    }
    std::fflush(stderr);
  }

 private:
  dds::Participant participant_;
  dds::Reader<decltype(dds::kTruthTopic)> truth_;
  msg::Truth latest_;
  bool have_{false};
};

// A partition no other run on this host can have: the run's name is unique among the live
// runs (run_registry.hpp), and the boot-time stamp among every run since the host started.
std::string run_partition(const std::string& name) {
  timespec ts{};
  clock_gettime(CLOCK_BOOTTIME, &ts);
  return "coflow/" + name + "/" + std::to_string(getpid()) + "." +
         std::to_string(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec);
}

std::vector<ProcessSpec> process_specs(const RunArgs& args, const check::CheckedScenario& c,
                                       const RunRecord& rec) {
  const std::vector<std::string> common = {"--scenario",     fs::absolute(args.scenario).string(),
                                           "--domain",       std::to_string(rec.domain_id),
                                           "--partition",    rec.partition,
                                           "--clock",        args.clock,
                                           "--out",          fs::absolute(args.out).string(),
                                           "--topic-prefix", args.topic_prefix};
  std::vector<std::string> with_security = common;
  if (!args.security_dir.empty()) {
    // Every process finds its identity in the folder by its own name (coflow_agent_2 -> agent_2).
    with_security.push_back("--security");
    with_security.push_back(fs::absolute(args.security_dir).string());
  }
  std::vector<ProcessSpec> specs;
  specs.push_back({"coflow_sim", find_executable("coflow_sim"), with_security, true});
  specs.push_back({"coflow_planner", find_executable("coflow_planner"), with_security, false});
  for (int i = 1; i <= c.scenario.team.agents; ++i) {
    auto a = with_security;
    a.push_back("--id");
    a.push_back(std::to_string(i));
    specs.push_back(
        {"coflow_agent_" + std::to_string(i), find_executable("coflow_agent"), a, false});
  }
  // The hardware path: the scenario's `mocap: {source: ...}` asks for the bridge.
  if (c.uses_bridge) {
    specs.push_back(
        {"coflow_mocap_bridge", find_executable("coflow_mocap_bridge"), with_security, false});
  }
  // The PX4 path: the scenario's `px4:` section asks for one flight-controller bridge per agent.
  for (int i = 1; c.uses_px4 && i <= c.scenario.team.agents; ++i) {
    auto a = with_security;
    for (const std::string& s :
         {std::string("--id"), std::to_string(i), std::string("--px4-release"), c.px4_release,
          std::string("--mode"), c.px4_mode, std::string("--namespace"),
          c.px4_namespace + "_" + std::to_string(i)}) {
      a.push_back(s);
    }
    specs.push_back(
        {"coflow_px4_bridge_" + std::to_string(i), find_executable("coflow_px4_bridge"), a, false});
  }
  return specs;
}

}  // namespace

int run(const RunArgs& args) {
  const StopSignals stop;  // first: before any thread exists
  // One strict check of the whole file, then the folder, then the name: all before anything starts.
  check::CheckedScenario checked;
  try {
    checked = check::check_scenario_file(args.scenario);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  const scenario::Scenario& sc = checked.scenario;
  const int domain_id = args.domain_id >= 0 ? args.domain_id : static_cast<int>(getpid() % 230);
  if (!args.security_dir.empty()) {
    // Every identity's files, before anything starts: a bad one is one line naming it.
    std::vector<std::string> ids = {"sim", "planner", "operator"};
    for (int i = 1; i <= sc.team.agents; ++i) ids.push_back("agent_" + std::to_string(i));
    if (checked.uses_bridge) ids.push_back("mocap_bridge");
    for (int i = 1; checked.uses_px4 && i <= sc.team.agents; ++i)
      ids.push_back("px4_bridge_" + std::to_string(i));
    try {
      for (const std::string& id : ids)
        dds::check_security_files(dds::security_files(args.security_dir, id), domain_id);
    } catch (const dds::DdsError& e) {
      std::cerr << e.what() << "\n";  // "coflow: security: <file>: <problem>"
      return 2;
    }
  }
  const std::string name = args.name.empty() ? "run-" + std::to_string(getpid()) : args.name;
  if (const std::string why = check_run_name(name); !why.empty()) {
    std::cerr << "coflow run: --name: " << why << "\n";
    return 2;
  }
  const fs::path out = args.out;
  if (const std::string why = prepare_out_dir(out, OutKind::kRun); !why.empty()) {
    std::cerr << "coflow run: --out " << why << "\n";
    return 2;
  }
  RunRecord rec;
  rec.name = name;
  rec.domain_id = domain_id;
  rec.partition = run_partition(name);
  rec.topic_prefix = args.topic_prefix;
  rec.out_dir = fs::absolute(out).string();
  rec.scenario = fs::absolute(args.scenario).string();
  rec.clock = args.clock;
  rec.pid = getpid();
  std::unique_ptr<RunRegistration> registration;
  try {
    registration = std::make_unique<RunRegistration>(rec);
  } catch (const std::exception& e) {
    std::cerr << "coflow run: " << e.what() << "\n";
    return 2;
  }
  const std::vector<ProcessSpec> specs = process_specs(args, checked, rec);
  const fs::path logs = out / "logs";
  std::unique_ptr<Progress> progress;
  if (!args.quiet) {
    dds::ParticipantOptions o;
    o.domain_id = rec.domain_id;
    o.partition = rec.partition;
    o.name = "coflow_run";
    o.topic_prefix = args.topic_prefix;
    o.security_dir = args.security_dir;
    o.security_identity = "operator";  // the tools' identity: it may read the truth
    o.delivery = dds::Delivery::kLatestValue;
    progress = std::make_unique<Progress>(o);
  }
  std::cerr << "coflow run: " << name << ": " << sc.name << " with " << sc.team.agents
            << " agents, clock " << args.clock << ", domain " << rec.domain_id << ", logs in "
            << logs.string() << "\n";
  LaunchOptions lo;
  lo.log_dir = logs.string();
  if (progress) lo.progress = [&](double elapsed_s) { progress->print(elapsed_s); };
  const LaunchResult r = launch_and_supervise(specs, lo, stop);
  progress.reset();
  if (!args.quiet) std::cerr << "\n";

  json summary = merge_summaries(out, sc.team.agents);
  summary["run"] = name;
  summary["clock"] = args.clock;
  summary["wall_time_s"] = r.wall_time_s;
  summary["scenario"] = sc.name;
  summary["scenario_file"] = rec.scenario;
  const bool reached = summary.value("reached", false);
  summary["reached"] = reached && r.ok;
  if (!r.ok) summary["failure"] = r.failure;
  if (summary.contains("arrival_time_s") && r.wall_time_s > 0.0 &&
      summary["arrival_time_s"].is_number())
    summary["realtime_factor"] = summary.value("sim_time_s", 0.0) / r.wall_time_s;
  node::write_text_file((out / "summary.json").string(),
                        summary.dump(2) + "\n");  // atomic, like every summary
  if (args.print_json) std::cout << summary.dump(2) << "\n";
  if (!r.ok) {
    std::cerr << "coflow run: failed: " << r.failure << "\n";
    return 1;
  }
  if (!reached) {
    std::cerr << "coflow run: the payload did not reach the goal\n";
    return 3;
  }
  return 0;
}

}  // namespace coflow::tools
