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
#include "file_sink.hpp"
#include "flight/processes.hpp"
#include "launcher.hpp"
#include "out_dir.hpp"
#include "record_cmd.hpp"
#include "recorder.hpp"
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

// Every process of the layout, with every process's arguments and then its own.
std::vector<LocalProcess> local_processes(const RunArgs& args, const check::CheckedScenario& c,
                                          const RunRecord& rec) {
  std::vector<std::string> common = {"--scenario",     fs::absolute(args.scenario).string(),
                                     "--domain",       std::to_string(rec.domain_id),
                                     "--partition",    rec.partition,
                                     "--clock",        args.clock,
                                     "--out",          fs::absolute(args.out).string(),
                                     "--topic-prefix", args.topic_prefix};
  if (!args.security_dir.empty()) {
    // Every process finds its identity in the folder by its own name (coflow_agent_2 -> agent_2).
    common.push_back("--security");
    common.push_back(fs::absolute(args.security_dir).string());
  }
  std::vector<LocalProcess> out;
  for (const config::RunProcess& p : c.layout.processes) {
    LocalProcess lp{p, find_executable(p.binary()), common};
    const std::vector<std::string> own = own_arguments(p, c);
    lp.args.insert(lp.args.end(), own.begin(), own.end());
    out.push_back(std::move(lp));
  }
  return out;
}

// Every identity's files, before anything starts: a bad one is one line naming it.
bool security_files_ok(const RunArgs& args, const config::RunLayout& layout, int domain_id) {
  try {
    for (const std::string& id : layout.identities())
      dds::check_security_files(dds::security_files(args.security_dir, id), domain_id);
  } catch (const dds::DdsError& e) {
    std::cerr << e.what() << "\n";  // "coflow: security: <file>: <problem>"
    return false;
  }
  return true;
}

std::unique_ptr<Progress> progress_line(const RunArgs& args, const RunRecord& rec) {
  if (args.quiet) return nullptr;
  dds::ParticipantOptions o;
  o.domain_id = rec.domain_id;
  o.partition = rec.partition;
  o.name = "coflow_run";
  o.topic_prefix = args.topic_prefix;
  o.security_dir = args.security_dir;
  o.security_identity = "operator";  // the tools' identity: it may read the truth
  o.delivery = dds::Delivery::kLatestValue;
  return std::make_unique<Progress>(o);
}

// The record of a live run (run_registry.hpp), by which the tools find it.
RunRecord run_record(const RunArgs& args, const std::string& name, int domain_id) {
  RunRecord rec;
  rec.name = name;
  rec.domain_id = domain_id;
  rec.partition = run_partition(name);
  rec.topic_prefix = args.topic_prefix;
  rec.out_dir = fs::absolute(args.out).string();
  rec.scenario = fs::absolute(args.scenario).string();
  rec.clock = args.clock;
  rec.pid = getpid();
  return rec;
}

// One strict check of the whole file, then the identities, the name and the folder: all
// before anything starts. 0 when the run may start, else its exit status.
int check_inputs(const RunArgs& args, check::CheckedScenario& checked, int domain_id,
                 const std::string& name) {
  try {
    checked = check::check_scenario_file(
        args.scenario, config::parse_run_clock(args.clock).value_or(config::RunClock::kLockstep));
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  if (!args.security_dir.empty() && !security_files_ok(args, checked.layout, domain_id)) return 2;
  if (args.restart == "on-failure" && args.clock != "wall") {
    std::cerr << "coflow run: --restart on-failure needs --clock wall (a lockstep run stops at a "
                 "lost process, so that its truth stays repeatable)\n";
    return 2;
  }
  if (const std::string why = check_run_name(name); !why.empty()) {
    std::cerr << "coflow run: --name: " << why << "\n";
    return 2;
  }
  if (const std::string why = prepare_out_dir(args.out, OutKind::kRun); !why.empty()) {
    std::cerr << "coflow run: --out " << why << "\n";
    return 2;
  }
  return 0;
}

// The flight's recorder (--record); nullptr without it, or (said) when it cannot be made.
std::unique_ptr<record::Recorder> flight_recorder(const RunArgs& args, const RunRecord& rec,
                                                  int& exit_code) {
  exit_code = 0;
  if (args.record.empty()) return nullptr;
  dds::ParticipantOptions o;
  o.domain_id = rec.domain_id;
  o.partition = rec.partition;
  o.name = "coflow_record";
  o.topic_prefix = args.topic_prefix;
  o.security_dir = args.security_dir;
  o.security_identity = "operator";  // the tools' identity
  return start_flight_recorder("coflow run: ", args.record, args.record_compression, o, args.clock,
                               recording_metadata(rec.scenario, args.clock, rec.name), exit_code);
}

}  // namespace

int run(const RunArgs& args) {
  const StopSignals stop;  // first: before any thread exists
  const int domain_id = args.domain_id >= 0 ? args.domain_id : static_cast<int>(getpid() % 230);
  const std::string name = args.name.empty() ? "run-" + std::to_string(getpid()) : args.name;
  check::CheckedScenario checked;
  if (const int code = check_inputs(args, checked, domain_id, name); code != 0) return code;
  const scenario::Scenario& sc = checked.scenario;
  const fs::path out = args.out;
  const RunRecord rec = run_record(args, name, domain_id);
  std::unique_ptr<RunRegistration> registration;
  try {
    registration = std::make_unique<RunRegistration>(rec);
  } catch (const std::exception& e) {
    std::cerr << "coflow run: " << e.what() << "\n";
    return 2;
  }
  int record_code = 0;
  std::unique_ptr<record::Recorder> recorder = flight_recorder(args, rec, record_code);
  if (record_code != 0) return record_code;
  const fs::path logs = out / "logs";
  std::unique_ptr<Progress> progress = progress_line(args, rec);
  std::cerr << "coflow run: " << name << ": " << sc.name << " with " << sc.team.agents
            << " agents, clock " << args.clock << ", domain " << rec.domain_id << ", logs in "
            << logs.string() << "\n";
  LocalBackend backend(local_processes(args, checked, rec), logs.string());
  SupervisorOptions so;
  if (progress) so.progress = [&](double elapsed_s) { progress->print(elapsed_s); };
  so.report = [&](const std::string& line) {
    std::cerr << (progress ? "\n" : "") << "coflow run: " << line << "\n";
  };
  if (args.restart == "on-failure") so.restartable = restartable(checked.layout, backend);
  const FlightResult r = Supervisor(backend, so).run(stop);
  progress.reset();
  if (!args.quiet) std::cerr << "\n";

  json summary = merge_summaries(out, sc.team.agents);
  if (recorder) {
    // The processes have exited: what the readers hold is all there is to write.
    summary["record"] = recorder->stop();
    const json& rj = summary["record"];
    std::cerr << "coflow run: recorded " << rj["messages"] << " messages on "
              << rj["channels"].size() << " channels to " << args.record << " (" << rj["dropped"]
              << " dropped, " << rj["missed"] << " missed)\n";
  }
  summary["restarts"] = restarts_json(r.restarts);
  summary["run"] = name;
  summary["clock"] = args.clock;
  summary["wall_time_s"] = r.wall_time_s;
  summary["scenario"] = sc.name;
  summary["scenario_file"] = rec.scenario;
  if (summary.contains("arrival_time_s") && r.wall_time_s > 0.0 &&
      summary["arrival_time_s"].is_number())
    summary["realtime_factor"] = summary.value("sim_time_s", 0.0) / r.wall_time_s;
  return conclude_flight("coflow run: ", out, summary, r.failure, args.print_json);
}

}  // namespace coflow::tools
