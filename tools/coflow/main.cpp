// `coflow`: the one command for people. Each subcommand is a thin call into a library.
#include <CLI/CLI.hpp>
#include <iostream>

#include "coflow/security/command.hpp"
#include "coflow/version.hpp"
#include "commands.hpp"
#include "launch.hpp"
#include "remote.hpp"
#include "topic_cmd.hpp"
#if COFLOW_HAVE_PLANNER
#include "compare_cmd.hpp"
#endif

namespace {

// The options that say which system a tool talks to (topic_cmd.hpp: resolve_target).
struct Target {
  std::string run;
  std::vector<CLI::Option*> explicit_options;
  bool explicit_dds() const {
    for (const CLI::Option* o : explicit_options) {
      if (o->count() > 0) return true;
    }
    return false;
  }
};

void add_dds_options(CLI::App* app, coflow::dds::ParticipantOptions& o, Target& t) {
  app->add_option("--run", t.run,
                  "the run to talk to (coflow run --name); default: the only one flying");
  t.explicit_options.push_back(
      app->add_option("--domain", o.domain_id, "DDS domain id")->check(CLI::Range(0, 232)));
  t.explicit_options.push_back(app->add_option("--partition", o.partition, "DDS partition"));
  app->add_option("--profile", o.profile, "participant profile name (default: loopback only)");
  app->add_option("--profile-file", o.profile_file, "Fast DDS XML profiles file");
  t.explicit_options.push_back(
      app->add_option("--topic-prefix", o.topic_prefix, "prefix of every topic name"));
  app->add_option("--security", o.security_dir,
                  "DDS Security folder (coflow security init); default plain");
  o.security_identity = "operator";
  // A tool only watches: best effort, newest only, whatever the run's clock (qos.hpp).
  o.delivery = coflow::dds::Delivery::kLatestValue;
  app->add_option("--identity", o.security_identity, "identity in the --security folder")
      ->capture_default_str();
}

// A usage error is one line (CLI11 would add a second pointing to --help), control
// characters escaped and cut to a sane length: it names what the user typed.
int usage_error(const CLI::ParseError& e) {
  std::string what;
  for (const char ch : std::string(e.what())) {
    if (what.size() >= 200) {
      what += "...";
      break;
    }
    what += static_cast<unsigned char>(ch) < 0x20 ? '?' : ch;
  }
  std::cerr << "coflow: " << what << " (coflow --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coflow: cooperative aerial manipulators carrying one payload through obstacles"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");
  app.set_version_flag("--version",
                       COFLOW_VERSION_LINE);  // coflow launch compares it across computers

  std::string scenario, out;
  auto* plan = app.add_subcommand("plan", "plan offline (planner core alone, no DDS)");
  plan->add_option("--scenario", scenario, "scenario YAML file")->required();
  plan->add_option("--out", out, "output folder (created; earlier files replaced)")->required();
  bool no_plot = false;
  plan->add_flag("--no-plot", no_plot, "no plan.png (centroid.csv and summary.json only)");

  auto* check =
      app.add_subcommand("check", "check a scenario file as plan and run do, without flying it");
  check->add_option("--scenario", scenario, "scenario YAML file")->required();
#if COFLOW_HAVE_PLANNER
  coflow::tools::CompareArgs compare_args;
  auto* compare = coflow::tools::add_compare_command(app, compare_args);
#endif

  coflow::tools::RunArgs run_args;
  auto* run = app.add_subcommand("run", "fly a scenario: every process on loopback DDS");
  run->add_option("--scenario", run_args.scenario, "scenario YAML file")->required();
  run->add_option("--out", run_args.out, "output folder")->required();
  run->add_option("--clock", run_args.clock, "lockstep (deterministic) or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  run->add_option("--name", run_args.name,
                  "the run's name, for the tools' --run (default: run-<pid>)");
  run->add_option("--domain", run_args.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  run->add_option("--topic-prefix", run_args.topic_prefix, "prefix of every topic name");
  run->add_option("--security", run_args.security_dir,
                  "DDS Security folder (coflow security init); default plain");
  run->add_flag("--quiet", run_args.quiet, "no progress line");

  coflow::tools::LaunchArgs launch_args;
  auto* launch = app.add_subcommand(
      "launch", "fly a team across its onboard computers over ssh (docs/deployment.md)");
  launch->add_option("--team", launch_args.team, "team inventory YAML (deploy/teams/)")->required();
  launch->add_option("--scenario", launch_args.scenario, "scenario YAML file")->required();
  launch->add_option("--out", launch_args.out,
                     "output folder on this computer (logs, summaries, recordings)");
  launch->add_option("--clock", launch_args.clock, "lockstep (with the simulator) or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  launch->add_option("--name", launch_args.name, "the run's name (default: launch-<pid>)");
  launch->add_flag("--dry-run", launch_args.dry_run,
                   "print what would be copied and run where, contact nobody");
  launch->add_flag("--detach", launch_args.detach,
                   "leave the processes running when the launcher exits");
  launch->add_flag("--verbose", launch_args.verbose,
                   "every process's log lines on the terminal too");
  launch->add_option("--grace", launch_args.grace_s, "seconds a process has to stop when told")
      ->check(CLI::Range(0.1, 60.0));
  launch->add_option("--timeout", launch_args.timeout_s, "seconds the whole flight may take")
      ->check(CLI::Range(1.0, 1e6));
  launch->add_option("--install-units", launch_args.install_units,
                     "write systemd units per computer into this folder instead of flying");
  launch->add_option(
      "--security", launch_args.security_dir,
      "DDS Security: the team's security folder, same absolute path on every computer");

  // The onboard computer's side of coflow launch (remote.hpp); not for people.
  coflow::tools::RemoteArgs remote_args;
  auto* remote =
      app.add_subcommand("remote", "what coflow launch runs on each computer")->group("");
  remote->require_subcommand(1);
  auto* r_exec = remote->add_subcommand("exec", "run a process until stdin closes");
  r_exec->add_option("--log", remote_args.log, "copy of its output");
  r_exec->add_option("--grace", remote_args.grace_s, "seconds to stop before SIGKILL")
      ->check(CLI::Range(0.1, 60.0));
  r_exec->add_flag("--detach", remote_args.detach, "outlive the session");
  r_exec->add_option("command", remote_args.command, "-- program args...")->required();
  auto* r_versions = remote->add_subcommand("versions", "--version of coflow and of each binary");
  r_versions->add_option("binaries", remote_args.binaries, "full paths");
  auto* r_probe = remote->add_subcommand("probe", "DDS discovery probe");
  r_probe->add_option("--profile-file", remote_args.profile_file)->required();
  r_probe->add_option("--profile", remote_args.profile)->required();
  r_probe->add_option("--domain", remote_args.domain_id)->check(CLI::Range(0, 232));
  r_probe->add_option("--partition", remote_args.partition)->required();
  r_probe->add_option("--expect", remote_args.expect)->check(CLI::Range(0, 1000));
  r_probe->add_option("--timeout", remote_args.timeout_s)->check(CLI::Range(0.1, 600.0));
  auto* r_clock = remote->add_subcommand("clock", "answer each line on stdin with CLOCK_REALTIME");

  auto* demo = app.add_subcommand(
      "demo", "the main job: fly the default scenario, print the summary, plot it");
  demo->add_option("--out", run_args.out, "output folder")->required();
  demo->add_option("--scenario", run_args.scenario, "scenario (default: single_obstacle.yaml)");
  demo->add_option("--clock", run_args.clock, "lockstep or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  demo->add_option("--name", run_args.name, "the run's name, for the tools' --run");
  demo->add_option("--security", run_args.security_dir,
                   "DDS Security folder (coflow security init)");

  coflow::tools::TopicArgs topic_args;
  Target topic_target;
  auto* topic = app.add_subcommand("topic", "inspect live topics");
  topic->require_subcommand(1);
  auto* list = topic->add_subcommand("list", "the topic table: name, type, QoS class");
  auto* echo = topic->add_subcommand("echo", "print samples of a topic");
  echo->add_option("topic", topic_args.topic, "topic name, e.g. coflow/mocap/pose")->required();
  echo->add_option("-n,--count", topic_args.count, "stop after N samples")
      ->check(CLI::Range(0, 1 << 30));
  echo->add_option("--duration", topic_args.duration_s, "stop after this many seconds")
      ->check(CLI::Range(0.0, 1e6));
  echo->add_option("--wait", topic_args.wait_s, "seconds to look for a publisher")
      ->check(CLI::Range(0.0, 3600.0));
  add_dds_options(echo, topic_args.participant, topic_target);
  auto* hz = topic->add_subcommand("hz", "measure the rate of a topic");
  hz->add_option("topic", topic_args.topic, "topic name")->required();
  hz->add_option("--window", topic_args.window_s, "averaging window, s")
      ->check(CLI::Range(0.01, 3600.0));
  hz->add_option("--duration", topic_args.duration_s, "stop after this many seconds")
      ->check(CLI::Range(0.0, 1e6));
  hz->add_option("--wait", topic_args.wait_s, "seconds to look for a publisher")
      ->check(CLI::Range(0.0, 3600.0));
  add_dds_options(hz, topic_args.participant, topic_target);

  std::string mocap_file, up_axis = "y";
  coflow::tools::MissionArgs mission_args;
  Target mission_target;
  auto* mission = app.add_subcommand(
      "mission",
      "tell a flying team to hold, go on, land or abort (land now); arm or disarm its PX4s");
  mission
      ->add_option("command", mission_args.command,
                   "go, hold, land, abort, arm (PX4 bridges) or disarm (landed)")
      ->required()
      ->check(CLI::IsMember({"go", "hold", "land", "abort", "arm", "disarm"}));
  mission
      ->add_option("--expect", mission_args.expect,
                   "readers to reach first: the planner plus every agent")
      ->check(CLI::Range(1, 100));
  mission
      ->add_option("--timeout", mission_args.timeout_s, "seconds for discovery and acknowledgement")
      ->check(CLI::Range(0.001, 3600.0));
  add_dds_options(mission, mission_args.participant, mission_target);

  auto* mocap = app.add_subcommand("mocap", "motion-capture tools");
  mocap->require_subcommand(1);
  auto* decode =
      mocap->add_subcommand("decode", "decode a NatNet packet or pcap/pcapng capture to CSV");
  decode->add_option("file", mocap_file, "raw NatNet packet or capture")->required();
  decode->add_option("--up-axis", up_axis, "the stream's up axis")
      ->check(CLI::IsMember({"y", "z"}));

  coflow::security::SecurityArgs security_args;
  auto* security = coflow::security::add_security_command(app, security_args);

  std::string plot_dir;
  auto* plot = app.add_subcommand("plot", "draw a run or a plan folder as PNG figures");
  plot->add_option("dir", plot_dir, "output folder of coflow run or coflow plan")->required();

  coflow::tools::LatencyArgs latency_args;
  auto* latency = app.add_subcommand(
      "latency",
      "how late this computer wakes a sleeping loop, per CPU (before a wall-clock flight)");
  latency->add_option("--duration", latency_args.duration_s, "seconds to measure")
      ->check(CLI::Range(0.01, 3600.0));
  latency->add_option("--period-ms", latency_args.period_ms, "each sleep, ms")
      ->check(CLI::Range(0.05, 1000.0));
  latency
      ->add_option("--threshold-ms", latency_args.threshold_ms,
                   "count the wake-ups later than this, ms (default half a 200 Hz tick)")
      ->check(CLI::Range(0.0, 1000.0));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion&) {
    std::cout << COFLOW_VERSION_LINE << '\n';  // one whole line (CLI11's own has no newline)
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage_error(e);  // bad input: exit 2 as the contract says
  }
  auto resolve = [](Target& t, coflow::dds::ParticipantOptions& o, std::string& described) {
    const std::string why = coflow::tools::resolve_target(t.run, t.explicit_dds(), o, described);
    if (!why.empty()) std::cerr << "coflow: " << why << "\n";
    return why.empty();
  };
  try {
    if (*plan) return coflow::tools::plan(scenario, out, !no_plot);
    if (*check) return coflow::tools::check(scenario);
#if COFLOW_HAVE_PLANNER
    if (*compare) return coflow::tools::compare(compare_args);
#endif
    if (*run) return coflow::tools::run(run_args);
    if (*demo) return coflow::tools::demo(run_args);
    if (*launch) {
      if (launch_args.out.empty() && !launch_args.dry_run && launch_args.install_units.empty()) {
        std::cerr << "coflow: launch: --out is required (unless --dry-run or --install-units)\n";
        return 2;
      }
      return coflow::tools::launch(launch_args);
    }
    if (*r_exec) return coflow::tools::remote_exec(remote_args);
    if (*r_versions) return coflow::tools::remote_versions(remote_args);
    if (*r_probe) return coflow::tools::remote_probe(remote_args);
    if (*r_clock) return coflow::tools::remote_clock();
    if (*latency) return coflow::tools::latency(latency_args);
    if (*list) return coflow::tools::topic_list(topic_args);
    if (*echo || *hz) {
      if (!resolve(topic_target, topic_args.participant, topic_args.described)) return 2;
      return *echo ? coflow::tools::topic_echo(topic_args) : coflow::tools::topic_hz(topic_args);
    }
    if (*decode) return coflow::tools::mocap_decode(mocap_file, up_axis);
    if (*mission) {
      if (!resolve(mission_target, mission_args.participant, mission_args.described)) return 2;
      return coflow::tools::mission_send(mission_args);
    }
    if (*plot) return coflow::tools::plot(plot_dir);
    if (*security) return coflow::security::run_security_command(security_args);
  } catch (const coflow::dds::DdsError& e) {
    // A DDS set-up the user gave (security folder, profile, domain) is bad input.
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "coflow: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
