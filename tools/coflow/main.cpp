// `coflow`: the one command for people. Each subcommand is a thin call into a library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coflow/config/yaml_node.hpp"
#include "coflow/security/command.hpp"
#include "coflow/version.hpp"
#include "coflow/view/server.hpp"
#include "commands.hpp"
#include "launch.hpp"
#include "record_cmd.hpp"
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

// One subcommand (or one of a group's): when it was given, what it does.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};
using Commands = std::vector<Command>;
using coflow::tools::RunArgs;

void add_plan(CLI::App& app, Commands& out) {
  struct Args {
    std::string scenario, out;
    bool no_plot{false};
  };
  auto a = std::make_shared<Args>();
  auto* plan = app.add_subcommand("plan", "plan offline (planner core alone, no DDS)");
  plan->add_option("--scenario", a->scenario, "scenario YAML file")->required();
  plan->add_option("--out", a->out, "output folder (created; earlier files replaced)")->required();
  plan->add_flag("--no-plot", a->no_plot, "no plan.png (centroid.csv and summary.json only)");
  out.push_back({plan, [a] { return coflow::tools::plan(a->scenario, a->out, !a->no_plot); }});
}

void add_check(CLI::App& app, Commands& out) {
  auto scenario = std::make_shared<std::string>();
  auto* check =
      app.add_subcommand("check", "check a scenario file as plan and run do, without flying it");
  check->add_option("--scenario", *scenario, "scenario YAML file")->required();
  out.push_back({check, [scenario] { return coflow::tools::check(*scenario); }});
}

#if COFLOW_HAVE_PLANNER
void add_compare(CLI::App& app, Commands& out) {
  auto a = std::make_shared<coflow::tools::CompareArgs>();
  auto* compare = coflow::tools::add_compare_command(app, *a);
  out.push_back({compare, [a] { return coflow::tools::compare(*a); }});
}
#endif

void add_run(CLI::App& app, Commands& out) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "fly a scenario: every process on loopback DDS");
  run->add_option("--scenario", a->scenario, "scenario YAML file")->required();
  run->add_option("--out", a->out, "output folder")->required();
  run->add_option("--clock", a->clock, "lockstep (deterministic) or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  run->add_option("--name", a->name, "the run's name, for the tools' --run (default: run-<pid>)");
  run->add_option("--domain", a->domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  run->add_option("--topic-prefix", a->topic_prefix, "prefix of every topic name");
  run->add_option("--security", a->security_dir,
                  "DDS Security folder (coflow security init); default plain");
  run->add_option("--record", a->record, "record every topic of the flight to this MCAP file");
  run->add_option("--record-compression", a->record_compression, "chunks of --record")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  run->add_option("--restart", a->restart,
                  "on-failure: an agent or a bridge that dies is started again at once (wall "
                  "clock; docs/failsafe.md)")
      ->check(CLI::IsMember({"no", "on-failure"}));
  run->add_flag("--quiet", a->quiet, "no progress line");
  out.push_back({run, [a] { return coflow::tools::run(*a); }});
}

void add_launch(CLI::App& app, Commands& out) {
  auto a = std::make_shared<coflow::tools::LaunchArgs>();
  auto* launch = app.add_subcommand(
      "launch", "fly a team across its onboard computers over ssh (docs/deployment.md)");
  launch->add_option("--team", a->team, "team inventory YAML (deploy/teams/)")->required();
  launch->add_option("--scenario", a->scenario, "scenario YAML file")->required();
  launch->add_option("--out", a->out,
                     "output folder on this computer (logs, summaries, recordings)");
  launch->add_option("--clock", a->clock, "lockstep (with the simulator) or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  launch->add_option("--name", a->name, "the run's name (default: launch-<pid>)");
  launch->add_flag("--dry-run", a->dry_run,
                   "print what would be copied and run where, contact nobody");
  launch->add_flag("--detach", a->detach, "leave the processes running when the launcher exits");
  launch->add_flag("--verbose", a->verbose, "every process's log lines on the terminal too");
  launch->add_option("--grace", a->grace_s, "seconds a process has to stop when told")
      ->check(CLI::Range(0.1, 60.0));
  launch->add_option("--timeout", a->timeout_s, "seconds the whole flight may take")
      ->check(CLI::Range(1.0, 1e6));
  launch->add_option("--install-units", a->install_units,
                     "write systemd units per computer into this folder instead of flying");
  launch->add_option(
      "--security", a->security_dir,
      "DDS Security: the team's security folder, same absolute path on every computer");
  launch->add_option("--record", a->record,
                     "an MCAP file of every topic of the flight, written on this computer");
  launch->add_option("--record-compression", a->record_compression, "none, lz4 or zstd");
  launch->add_option("--record-address", a->record_address,
                     "this computer's address on the onboard network, for the recorder");
  out.push_back({launch, [a] {
                   if (!a->record.empty() && a->record_address.empty()) {
                     std::cerr << "coflow: launch: --record needs --record-address (this "
                                  "computer's address on the team's network)\n";
                     return 2;
                   }
                   if (a->out.empty() && !a->dry_run && a->install_units.empty()) {
                     std::cerr << "coflow: launch: --out is required (unless --dry-run or "
                                  "--install-units)\n";
                     return 2;
                   }
                   return coflow::tools::launch(*a);
                 }});
}

// The onboard computer's side of coflow launch (remote.hpp); not for people.
void add_remote(CLI::App& app, Commands& out) {
  auto a = std::make_shared<coflow::tools::RemoteArgs>();
  auto* remote =
      app.add_subcommand("remote", "what coflow launch runs on each computer")->group("");
  remote->require_subcommand(1);
  auto* exec = remote->add_subcommand("exec", "run a process until stdin closes");
  exec->add_option("--log", a->log, "copy of its output");
  exec->add_option("--grace", a->grace_s, "seconds to stop before SIGKILL")
      ->check(CLI::Range(0.1, 60.0));
  exec->add_flag("--detach", a->detach, "outlive the session");
  exec->add_option("--restart", a->restart, "on-failure: start it again when it dies")
      ->check(CLI::IsMember({"no", "on-failure"}));
  exec->add_option("--max-restarts", a->max_restarts, "at most this many restarts")
      ->check(CLI::Range(0, 1000));
  exec->add_option("command", a->command, "-- program args...")->required();
  auto* versions = remote->add_subcommand("versions", "--version of coflow and of each binary");
  versions->add_option("binaries", a->binaries, "full paths");
  auto* probe = remote->add_subcommand("probe", "DDS discovery probe");
  probe->add_option("--profile-file", a->profile_file)->required();
  probe->add_option("--profile", a->profile)->required();
  probe->add_option("--domain", a->domain_id)->check(CLI::Range(0, 232));
  probe->add_option("--partition", a->partition)->required();
  probe->add_option("--expect", a->expect)->check(CLI::Range(0, 1000));
  probe->add_option("--timeout", a->timeout_s)->check(CLI::Range(0.1, 600.0));
  auto* clock = remote->add_subcommand("clock", "answer each line on stdin with CLOCK_REALTIME");
  out.push_back({exec, [a] { return coflow::tools::remote_exec(*a); }});
  out.push_back({versions, [a] { return coflow::tools::remote_versions(*a); }});
  out.push_back({probe, [a] { return coflow::tools::remote_probe(*a); }});
  out.push_back({clock, [] { return coflow::tools::remote_clock(); }});
}

void add_demo(CLI::App& app, Commands& out) {
  auto a = std::make_shared<RunArgs>();
  auto* demo = app.add_subcommand(
      "demo", "the main job: fly the default scenario, print the summary, plot it");
  demo->add_option("--out", a->out, "output folder")->required();
  demo->add_option("--scenario", a->scenario, "scenario (default: single_obstacle.yaml)");
  demo->add_option("--clock", a->clock, "lockstep or wall")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  demo->add_option("--name", a->name, "the run's name, for the tools' --run");
  demo->add_option("--security", a->security_dir, "DDS Security folder (coflow security init)");
  out.push_back({demo, [a] { return coflow::tools::demo(*a); }});
}

// The tool's system, resolved from --run or the explicit options; false (said) when not.
bool resolve(Target& t, coflow::dds::ParticipantOptions& o, std::string& described,
             std::optional<coflow::tools::RunRecord>* run = nullptr) {
  const std::string why = coflow::tools::resolve_target(t.run, t.explicit_dds(), o, described, run);
  if (!why.empty()) std::cerr << "coflow: " << why << "\n";
  return why.empty();
}

// The options of `topic echo` and `topic hz` that say when to stop looking.
void add_watch_options(CLI::App* sub, coflow::tools::TopicArgs& a) {
  sub->add_option("--duration", a.duration_s, "stop after this many seconds")
      ->check(CLI::Range(0.0, 1e6));
  sub->add_option("--wait", a.wait_s, "seconds to look for a publisher")
      ->check(CLI::Range(0.0, 3600.0));
}

void add_topic(CLI::App& app, Commands& out) {
  struct Args {
    coflow::tools::TopicArgs topic;
    Target target;
  };
  auto a = std::make_shared<Args>();
  auto* topic = app.add_subcommand("topic", "inspect live topics");
  topic->require_subcommand(1);
  auto* list = topic->add_subcommand("list", "the topic table: name, type, QoS class");
  auto* echo = topic->add_subcommand("echo", "print samples of a topic");
  echo->add_option("topic", a->topic.topic, "topic name, e.g. coflow/mocap/pose")->required();
  echo->add_option("-n,--count", a->topic.count, "stop after N samples")
      ->check(CLI::Range(0, 1 << 30));
  add_watch_options(echo, a->topic);
  add_dds_options(echo, a->topic.participant, a->target);
  auto* hz = topic->add_subcommand("hz", "measure the rate of a topic");
  hz->add_option("topic", a->topic.topic, "topic name")->required();
  hz->add_option("--window", a->topic.window_s, "averaging window, s")
      ->check(CLI::Range(0.01, 3600.0));
  add_watch_options(hz, a->topic);
  add_dds_options(hz, a->topic.participant, a->target);
  out.push_back({list, [a] { return coflow::tools::topic_list(a->topic); }});
  out.push_back({echo, [a] {
                   if (!resolve(a->target, a->topic.participant, a->topic.described)) return 2;
                   return coflow::tools::topic_echo(a->topic);
                 }});
  out.push_back({hz, [a] {
                   if (!resolve(a->target, a->topic.participant, a->topic.described)) return 2;
                   return coflow::tools::topic_hz(a->topic);
                 }});
}

void add_record(CLI::App& app, Commands& out) {
  struct Args {
    coflow::tools::RecordArgs record;
    Target target;
  };
  auto a = std::make_shared<Args>();
  auto* rec = app.add_subcommand("record", "record every topic of a flying run to an MCAP file");
  rec->add_option("--out", a->record.out, "the .mcap file (created or replaced)")->required();
  rec->add_option("--compression", a->record.compression, "chunk compression")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}))
      ->capture_default_str();
  rec->add_option("--duration", a->record.duration_s,
                  "stop after this many seconds (default: Ctrl-C or the run's end)")
      ->check(CLI::Range(0.0, 1e6));
  rec->add_option("--clock", a->record.clock, "the run's clock (default: the run's own)")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  rec->add_flag("--reliable", a->record.reliable,
                "every reader reliable, poses and truth too: to record a coflow replay");
  add_dds_options(rec, a->record.participant, a->target);
  out.push_back({rec, [a] {
                   if (!resolve(a->target, a->record.participant, a->record.described)) return 2;
                   return coflow::tools::record(a->record);
                 }});
}

void add_replay(CLI::App& app, Commands& out) {
  struct Args {
    coflow::tools::ReplayArgs replay;
    Target target;
  };
  auto a = std::make_shared<Args>();
  auto* rep = app.add_subcommand("replay", "publish a recording's messages again, at its pace");
  rep->add_option("file", a->replay.file, "an MCAP file of coflow record")->required();
  rep->add_option("--rate", a->replay.rate, "times faster than recorded; 0: unpaced")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  rep->add_option("--expect-readers", a->replay.expect_readers,
                  "wait until every topic has this many readers first")
      ->check(CLI::Range(0, 1000));
  rep->add_option("--wait", a->replay.wait_s, "seconds for those readers and the acknowledgements")
      ->check(CLI::Range(0.0, 3600.0));
  rep->add_option("--clock", a->replay.clock, "deliver as a run of this clock does")
      ->check(CLI::IsMember({"lockstep", "wall"}));
  rep->add_option("--exclude", a->replay.exclude,
                  "a topic not replayed (table name: every instance; or a DDS name), repeatable");
  rep->add_option("--await", a->replay.await_topic,
                  "after each new clock tick, wait (--wait) for one sample of this team topic: "
                  "the answer of the process fed");
  rep->add_option("--order", a->replay.order,
                  "log: as the recorder received them; publish: as they were written")
      ->check(CLI::IsMember({"log", "publish"}))
      ->capture_default_str();
  add_dds_options(rep, a->replay.participant, a->target);
  out.push_back({rep, [a] {
                   if (!resolve(a->target, a->replay.participant, a->replay.described)) return 2;
                   return coflow::tools::replay(a->replay);
                 }});
}

void add_mission(CLI::App& app, Commands& out) {
  struct Args {
    coflow::tools::MissionArgs mission;
    Target target;
  };
  auto a = std::make_shared<Args>();
  auto* mission = app.add_subcommand(
      "mission",
      "tell a flying team to hold, go on, land or abort (land now); arm or disarm its PX4s");
  mission
      ->add_option("command", a->mission.command,
                   "go, hold, land, abort, arm (PX4 bridges) or disarm (landed)")
      ->required()
      ->check(CLI::IsMember({"go", "hold", "land", "abort", "arm", "disarm"}));
  auto* expect = mission
                     ->add_option("--expect", a->mission.expect,
                                  "readers to reach first (default: every process of the run that "
                                  "reads missions; 1 without a run)")
                     ->check(CLI::Range(1, 100));
  mission
      ->add_option("--timeout", a->mission.timeout_s, "seconds for discovery and acknowledgement")
      ->check(CLI::Range(0.001, 3600.0));
  add_dds_options(mission, a->mission.participant, a->target);
  out.push_back({mission, [a, expect] {
                   std::optional<coflow::tools::RunRecord> run;
                   if (!resolve(a->target, a->mission.participant, a->mission.described, &run))
                     return 2;
                   // Every process of the run, unless told: one reader is not the team.
                   if (run) {
                     try {
                       if (expect->count() == 0)
                         a->mission.expect = coflow::tools::mission_readers(*run);
                       a->mission.bridges = coflow::tools::mission_bridges(*run);
                     } catch (const coflow::config::ConfigError& e) {
                       std::cerr << "coflow mission: run " << run->name << ": " << e.what()
                                 << "; give --expect N\n";
                       return 2;
                     }
                   }
                   return coflow::tools::mission_send(a->mission);
                 }});
}

void add_mocap(CLI::App& app, Commands& out) {
  struct Args {
    std::string file, up_axis{"y"};
  };
  auto a = std::make_shared<Args>();
  auto* mocap = app.add_subcommand("mocap", "motion-capture tools");
  mocap->require_subcommand(1);
  auto* decode =
      mocap->add_subcommand("decode", "decode a NatNet packet or pcap/pcapng capture to CSV");
  decode->add_option("file", a->file, "raw NatNet packet or capture")->required();
  decode->add_option("--up-axis", a->up_axis, "the stream's up axis")
      ->check(CLI::IsMember({"y", "z"}));
  out.push_back({decode, [a] { return coflow::tools::mocap_decode(a->file, a->up_axis); }});
}

void add_security(CLI::App& app, Commands& out) {
  auto a = std::make_shared<coflow::security::SecurityArgs>();
  auto* security = coflow::security::add_security_command(app, *a);
  out.push_back({security, [a] { return coflow::security::run_security_command(*a); }});
}

void add_plot(CLI::App& app, Commands& out) {
  auto dir = std::make_shared<std::string>();
  auto* plot = app.add_subcommand("plot", "draw a run or a plan folder as PNG figures");
  plot->add_option("dir", *dir, "output folder of coflow run or coflow plan")->required();
  out.push_back({plot, [dir] { return coflow::tools::plot(*dir); }});
}

void add_latency(CLI::App& app, Commands& out) {
  auto a = std::make_shared<coflow::tools::LatencyArgs>();
  auto* latency = app.add_subcommand(
      "latency",
      "how late this computer wakes a sleeping loop, per CPU (before a wall-clock flight)");
  latency->add_option("--duration", a->duration_s, "seconds to measure")
      ->check(CLI::Range(0.01, 3600.0));
  latency->add_option("--period-ms", a->period_ms, "each sleep, ms")
      ->check(CLI::Range(0.05, 1000.0));
  latency
      ->add_option("--threshold-ms", a->threshold_ms,
                   "count the wake-ups later than this, ms (default half a 200 Hz tick)")
      ->check(CLI::Range(0.0, 1000.0));
  out.push_back({latency, [a] { return coflow::tools::latency(*a); }});
}

// `coflow view`: the team's web page (docs/view.md). --wait: a run started after the view
// (`--run NAME`) is looked for that long, the page served meanwhile.
void add_view(CLI::App& app, Commands& out) {
  struct Args {
    coflow::view::ViewArgs view;
    Target target;
    double wait_s{0.0};
  };
  auto a = std::make_shared<Args>();
  auto* view = app.add_subcommand("view", "a web page of the flying team, with hold/go/land");
  view->add_option("--port", a->view.port, "TCP port (0: any free one, printed)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  view->add_option("--bind", a->view.bind, "address to listen on (numeric)")->capture_default_str();
  view->add_option("--scenario", a->view.scenario, "scenario file: start, goal, rotor limit");
  view->add_option("--rate", a->view.rate_hz, "frames a second to each page")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  view->add_option("--allow-host", a->view.allow_hosts,
                   "a Host name the page may be reached by (besides localhost and addresses)");
  view->add_option("--allow-origin", a->view.allow_origins,
                   "a browser Origin that may read the Foxglove channel (e.g. "
                   "https://app.foxglove.dev); it cannot press the buttons");
  view->add_option("--duration", a->view.duration_s, "stop after this many seconds (0: never)")
      ->check(CLI::Range(0.0, 1e6));
  view->add_option("--wait", a->wait_s, "seconds to wait for the --run to start")
      ->check(CLI::Range(0.0, 3600.0));
  add_dds_options(view, a->view.participant, a->target);
  a->view.participant.name = "coflow_view";
  out.push_back({view, [a] {
                   a->view.wait_s = a->wait_s;
                   // The run is looked for while the page is served (--wait): a page opened
                   // before `coflow run` starts shows its flight from the first sample.
                   a->view.find_run = [a](coflow::dds::ParticipantOptions& o,
                                          std::string& described) {
                     return coflow::tools::resolve_target(a->target.run, a->target.explicit_dds(),
                                                          o, described);
                   };
                   return coflow::view::run_view(a->view);
                 }});
}

// Every subcommand, in the order of `coflow --help`.
using Registration = void (*)(CLI::App&, Commands&);
const Registration kSubcommands[] = {
    add_plan,    add_check,
#if COFLOW_HAVE_PLANNER
    add_compare,
#endif
    add_run,     add_launch, add_remote,   add_demo, add_topic,   add_record, add_replay,
    add_mission, add_mocap,  add_security, add_plot, add_latency, add_view,
};

// Parses; a usage error, --help and --version are answered here: their exit status, or -1
// to go on.
int parse(CLI::App& app, int argc, char** argv) {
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
  return -1;
}

int run_coflow(int argc, char** argv) {
  // Fast DDS's own log on stderr, all of it: a command's stdout is its output (coflow
  // record's and replay's JSON, coflow run --json, topic echo's samples), and Fast DDS's
  // default consumer wrote its errors there (a reader's deadline timer: "Could not set next
  // deadline in the history"), which made coflow record's JSON unreadable under load.
  auto fastdds_log = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
  fastdds_log->stderr_threshold(eprosima::fastdds::dds::Log::Kind::Info);
  eprosima::fastdds::dds::Log::ClearConsumers();
  eprosima::fastdds::dds::Log::RegisterConsumer(std::move(fastdds_log));
  CLI::App app{"coflow: cooperative aerial manipulators carrying one payload through obstacles"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");
  app.set_version_flag("--version",
                       COFLOW_VERSION_LINE);  // coflow launch compares it across computers
  Commands commands;
  for (const Registration add : kSubcommands) add(app, commands);
  if (const int code = parse(app, argc, argv); code >= 0) return code;
  try {
    for (const Command& c : commands) {
      if (*c.app) return c.run();
    }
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

}  // namespace

int main(int argc, char** argv) {
  // Whatever escapes (the command table's set-up, an allocation) is one line, never an abort.
  try {
    return run_coflow(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coflow: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "coflow: unexpected error\n");
  }
  return 1;
}
