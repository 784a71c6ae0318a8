// `coflow launch`: a team across its onboard computers over OpenSSH (launch.hpp). The
// pieces, one concern each, are in launch/: ssh.cpp (command lines, quoting), session.cpp
// (ssh sessions), plan.cpp (what runs where), preflight.cpp, ssh_backend.cpp (the flight's
// processes for the supervisor, flight/supervisor.hpp) and units.cpp (systemd).
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/config/scenario_loader.hpp"
#include "flight/processes.hpp"
#include "launch.hpp"
#include "launch/plan.hpp"
#include "launch/preflight.hpp"
#include "launch/ssh_backend.hpp"
#include "launch/units.hpp"
#include "launcher.hpp"
#include "out_dir.hpp"
#include "record_cmd.hpp"
#include "recorder.hpp"
#include "remote.hpp"
#include "run_registry.hpp"
#include "summaries.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kMe = "coflow launch: ";

std::string run_id(const std::string& name) {
  timespec ts{};
  clock_gettime(CLOCK_BOOTTIME, &ts);
  return name + "." + std::to_string(getpid()) + "." +
         std::to_string(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec);
}

// The team file, the scenario, and what they say of each other, before anybody is
// contacted: 0, or the exit status (one line said).
int check_inputs(const LaunchArgs& a, Team& team, check::CheckedScenario& checked) {
  if (!a.security_dir.empty() && a.security_dir.front() != '/') {
    std::cerr << kMe << "--security " << a.security_dir
              << ": must be an absolute path (the folder on every computer)\n";
    return 2;
  }
  try {
    team = load_team(a.team);
    checked = check::check_scenario_file(
        a.scenario, config::parse_run_clock(a.clock).value_or(config::RunClock::kLockstep));
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  if (const std::string why = check_team_against(team, checked.layout); !why.empty()) {
    std::cerr << why << "\n";
    return 2;
  }
  for (const Computer& c : team.computers) {
    if (c.restart_on_failure && a.clock != "wall") {
      std::cerr << team.file << ": computers: " << c.name
                << ": restart: on-failure needs --clock wall (a lockstep run stops at a lost "
                   "process, so that its truth stays repeatable)\n";
      return 2;
    }
    if (!c.flight_controller_address.empty() && !a.security_dir.empty()) {
      // Its second participant would need an identity of its own.
      std::cerr << team.file << ": computers: " << c.name
                << ": flight_controller_address: not with --security (a rehearsal's split of "
                   "the simulator's traffic)\n";
      return 2;
    }
  }
  return 0;
}

std::unique_ptr<RunRegistration> register_run(const LaunchArgs& a, const Team& team,
                                              const LaunchNames& names) {
  RunRecord rec;
  rec.name = names.name;
  rec.domain_id = team.domain_id;
  rec.partition = names.partition;
  rec.out_dir = fs::absolute(a.out).string();
  rec.scenario = fs::absolute(a.scenario).string();
  rec.clock = a.clock;
  rec.pid = getpid();
  return std::make_unique<RunRegistration>(rec);
}

std::vector<RemoteProcess> remote_processes(const std::vector<ComputerPlan>& plans) {
  std::vector<RemoteProcess> out;
  for (const ComputerPlan& p : plans) {
    for (const auto& [rp, cmd] : p.commands) out.push_back({rp, p.c->name, p.ssh->command(cmd)});
  }
  return out;
}

// --detach: each session says the process is detached and ends; the computers keep flying.
int report_detached(SshBackend& b, const std::vector<ComputerPlan>& plans,
                    const std::vector<RemoteProcess>& procs, const LaunchNames& names,
                    double timeout_s) {
  std::vector<std::string> said;
  const std::vector<std::string> why = b.detached(timeout_s, said);
  int failed = 0;
  for (std::size_t i = 0; i < procs.size(); ++i) {
    if (!why[i].empty()) {
      std::cerr << kMe << procs[i].label() << ": " << why[i] << "\n";
      ++failed;
      continue;
    }
    std::string work;
    for (const ComputerPlan& p : plans) work = p.c->name == procs[i].computer ? p.c->work : work;
    std::cerr << kMe << procs[i].label() << ": " << said[i].substr(std::string(kRemoteTag).size())
              << " (logs in " << work << "/runs/" << names.id << "/logs)\n";
  }
  return failed > 0 ? 1 : 0;
}

FlightResult fly(SshBackend& b, const LaunchArgs& a, const StopSource& stop) {
  SupervisorOptions so;
  so.grace_s = a.grace_s;
  so.timeout_s = a.timeout_s;
  so.stop_on_loss = false;  // the team's failsafes fly on; the run fails naming the process
  so.report = [&b](const std::string& line) {
    std::fprintf(stderr, "\r%s%s\n", kMe, line.c_str());  // at once, on its own line
    b.note(kMe + line);
  };
  Supervisor sup(b, so);  // reads `so` as it is when it runs: the progress line asks it
  if (!a.verbose) {
    so.progress = [&b, &sup](double elapsed_s) {
      const int lost = sup.lost_count();
      std::fprintf(stderr, "\r%s%6.1f s  %d/%zu processes up%s%s ", kMe, elapsed_s, b.up_count(),
                   b.size(), lost > 0 ? ", lost " : "",
                   lost > 0 ? std::to_string(lost).c_str() : "");
      std::fflush(stderr);
    };
  }
  FlightResult r = sup.run(stop);
  std::fprintf(stderr, "\n");
  return r;
}

// Every computer's folder comes home: summaries, recordings, its own copy of the logs.
// The computers whose folder could not be collected.
std::vector<std::string> collect(const std::vector<ComputerPlan>& plans, const fs::path& out,
                                 const Reach& reach) {
  fs::create_directories(out / "computers");
  std::vector<std::string> not_collected;
  for (const ComputerPlan& p : plans) {
    const fs::path dest = out / "computers" / p.c->name;
    std::error_code ec;
    fs::remove_all(dest, ec);
    const Captured r =
        capture(reach.scp_path, p.ssh->scp({p.ssh->remote(p.run_dir)}, dest.string()),
                reach.timeout_s, *reach.stop);
    if (r.code != 0) {
      not_collected.push_back(p.c->name);
      std::cerr << kMe << p.c->name << ": could not collect " << p.run_dir << ": "
                << last_nonempty_line(r.out) << "\n";
      continue;
    }
    for (const auto& e : fs::directory_iterator(dest, ec)) {
      if (e.is_regular_file())
        fs::copy_file(e.path(), out / e.path().filename(), fs::copy_options::overwrite_existing,
                      ec);
    }
  }
  return not_collected;
}

json launch_summary(const LaunchArgs& a, const Team& team, const check::CheckedScenario& checked,
                    const std::vector<ComputerPlan>& plans, const LaunchNames& names) {
  json summary = merge_summaries(a.out, checked.scenario.team.agents);
  summary["run"] = names.name;
  summary["launch_id"] = names.id;
  summary["team"] = team.name;
  summary["clock"] = a.clock;
  summary["scenario"] = checked.scenario.name;
  summary["scenario_file"] = fs::absolute(a.scenario).string();
  json computers = json::object();
  for (const ComputerPlan& p : plans) {
    json procs = json::array();
    for (const auto& [rp, cmd] : p.commands) procs.push_back(rp.label());
    computers[p.c->name] = procs;
  }
  summary["computers"] = computers;
  return summary;
}

// The folder and the rendered profiles kept in it; "" or why not.
std::string prepare_out(const fs::path& out, std::vector<ComputerPlan>& plans) {
  if (const std::string why = prepare_out_dir(out, OutKind::kLaunch); !why.empty())
    return "--out " + why;
  fs::create_directories(out / "profiles");
  for (ComputerPlan& p : plans) {
    p.profile.local = (out / "profiles" / (p.c->name + ".xml")).string();
    std::ofstream(p.profile.local, std::ios::binary) << p.profile_text;
  }
  return {};
}

// The flight's recorder (--record) on this computer, joining the team at --record-address
// with the first computer's profile rendered for that address (the computers learn of it from
// its announcements: their peer lists name only the team); nullptr without --record.
std::unique_ptr<record::Recorder> team_recorder(const LaunchArgs& a, const Team& team,
                                                const LaunchNames& names, int& exit_code) {
  exit_code = 0;
  if (a.record.empty() || team.computers.empty()) return nullptr;
  Computer here = team.computers.front();
  here.name = "recorder";
  here.address = a.record_address;
  const fs::path profile = fs::path(a.out) / "profiles" / "recorder.xml";
  std::ofstream(profile, std::ios::binary) << render_profile(slurp(here.profile_file), team, here);
  dds::ParticipantOptions o;
  o.domain_id = team.domain_id;
  o.partition = names.partition;
  o.name = "coflow_record";
  o.profile_file = profile.string();
  o.profile = here.profile_name;
  o.security_dir = a.security_dir;
  o.security_identity = "operator";  // the tools' identity
  return start_flight_recorder(
      kMe, a.record, a.record_compression, o, a.clock,
      recording_metadata(fs::absolute(a.scenario).string(), a.clock, names.name), exit_code);
}

// Pre-flight, then the flight, then the collection and the summary: the exit status.
int fly_team(const LaunchArgs& a, const Team& team, const check::CheckedScenario& checked,
             std::vector<ComputerPlan>& plans, const LaunchNames& names, const StopSignals& stop) {
  const fs::path out = a.out;
  const Reach reach = reach_of(team, stop);
  json offsets;
  try {
    offsets = preflight(plans, team, reach, names.partition, kMe);
  } catch (const PreflightError& e) {
    std::cerr << kMe << "pre-flight: " << e.what() << "\n";
    return 1;
  }
  if (stop.take() != 0) {
    std::cerr << kMe << "stopped before anything started\n";
    return 1;
  }
  std::unique_ptr<RunRegistration> registration;
  try {
    registration = register_run(a, team, names);
  } catch (const std::exception& e) {
    std::cerr << kMe << e.what() << "\n";
    return 2;
  }
  int record_code = 0;
  std::unique_ptr<record::Recorder> recorder = team_recorder(a, team, names, record_code);
  if (record_code != 0) return record_code;
  const std::vector<RemoteProcess> procs = remote_processes(plans);
  SshBackend backend(procs, reach.ssh_path, out / "logs", a.verbose);
  std::cerr << kMe << names.name << ": " << checked.scenario.name << " on " << plans.size()
            << " computers, " << procs.size() << " processes, clock " << a.clock << ", domain "
            << team.domain_id << ", logs in " << (out / "logs").string() << "\n";
  if (a.detach) {
    if (const std::string why = backend.start(); !why.empty()) {
      std::cerr << kMe << why << "\n";
      return 1;
    }
    return report_detached(backend, plans, procs, names, reach.timeout_s);
  }
  const FlightResult r = fly(backend, a, stop);
  const std::vector<std::string> not_collected = collect(plans, out, reach);
  json summary = launch_summary(a, team, checked, plans, names);
  summary["restarts"] = restarts_json(backend.restarts());
  summary["clock_offsets"] = offsets;
  if (recorder) {
    // Every process has ended: what the readers hold is all there is to write.
    summary["record"] = recorder->stop();
    const json& rj = summary["record"];
    std::cerr << kMe << "recorded " << rj["messages"] << " messages on " << rj["channels"].size()
              << " channels to " << a.record << " (" << rj["dropped"] << " dropped, "
              << rj["missed"] << " missed)\n";
  }
  if (!not_collected.empty()) summary["not_collected"] = not_collected;
  return conclude_flight(kMe, out, summary, r.failure);
}

}  // namespace

int launch(const LaunchArgs& a) {
  const StopSignals stop;  // first: before any thread exists
  Team team;
  check::CheckedScenario checked;
  if (const int code = check_inputs(a, team, checked); code != 0) return code;
  LaunchNames names;
  names.name = a.name.empty() ? "launch-" + std::to_string(getpid()) : a.name;
  if (const std::string why = check_run_name(names.name); !why.empty()) {
    std::cerr << kMe << "--name: " << why << "\n";
    return 2;
  }
  names.id = run_id(names.name);
  names.partition = "coflow/" + names.id;
  std::vector<ComputerPlan> plans = plan_launch(a, team, checked, names);
  if (!a.install_units.empty()) return install_units(a, team, plans, stop);
  if (a.dry_run) {
    print_plan(std::cout, a, team, checked, plans);
    return 0;
  }
  if (const std::string why = prepare_out(a.out, plans); !why.empty()) {
    std::cerr << kMe << why << "\n";
    return 2;
  }
  return fly_team(a, team, checked, plans, names, stop);
}

}  // namespace coflow::tools
