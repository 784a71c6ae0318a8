#include "coflow/node/context.hpp"

#include <CLI/CLI.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/log_drops.hpp"
#include "coflow/version.hpp"

namespace coflow::node {

namespace {
config::RunClock run_clock(runtime::ClockMode m) {
  return m == runtime::ClockMode::kLockstep ? config::RunClock::kLockstep : config::RunClock::kWall;
}
}  // namespace

std::unique_ptr<NodeContext> NodeContext::create(int argc, char** argv, const std::string& name,
                                                 bool with_id, int& exit_code,
                                                 bool with_flight_controller_side,
                                                 bool with_standby) {
  std::unique_ptr<NodeContext> ctx(new NodeContext());
  ctx->name_ = name;
  // First, before any other thread exists: signals are then taken by one thread only.
  ctx->stop_ = std::make_unique<runtime::SignalStop>([c = ctx.get()] { c->waiter_.notify(); });
  CLI::App app{name};
  app.set_version_flag("--version",
                       COFLOW_VERSION_LINE);  // coflow launch compares it across computers
  CommonOptions& o = ctx->options_;
  std::string clock = "lockstep";
  app.add_option("--scenario", o.scenario_file, "scenario YAML file")->required();
  app.add_option("--out", o.out_dir, "folder for summaries and recordings");
  app.add_option("--clock", clock, "lockstep or wall")->check(CLI::IsMember({"lockstep", "wall"}));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--domain", o.dds.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profile", o.dds.profile, "DDS participant profile name");
  app.add_option("--profile-file", o.dds.profile_file, "Fast DDS XML profiles file");
  app.add_option("--topic-prefix", o.dds.topic_prefix, "prefix of every topic name");
  app.add_option("--partition", o.dds.partition,
                 "DDS partition of every endpoint (coflow run: one per run)");
  app.add_option("--life", o.life, "times the run started this process (a restart: 2, 3, ...)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--security", o.dds.security_dir,
                 "DDS Security folder (coflow security init); default plain");
  if (with_id)
    app.add_option("--id", o.id, "agent id, 1..N")->required()->check(CLI::PositiveNumber);
  bool standby = false;
  if (with_standby) {
    app.add_flag("--standby", standby,
                 "the run's second planner: follows the leader's plan and takes over when it "
                 "falls silent");
  }
  if (with_flight_controller_side) {
    app.add_option("--flight-controller-address", o.flight_controller_address,
                   "IPv4 address of a second participant for the flight-controller side (the "
                   "profile's, bound there); default: one participant");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion&) {
    std::cout << COFLOW_VERSION_LINE << '\n';  // one whole line (CLI11's own has no newline)
    exit_code = 0;
    return nullptr;
  } catch (const CLI::ParseError& e) {
    exit_code = app.exit(e) == 0 ? 0 : 2;
    return nullptr;
  }
  o.clock = runtime::parse_clock_mode(clock);
  o.dds.delivery = o.clock == runtime::ClockMode::kLockstep ? dds::Delivery::kDurable
                                                            : dds::Delivery::kLatestValue;
  if (with_id) ctx->name_ = name + "_" + std::to_string(o.id);
  o.planner_id = standby ? 1 : 0;
  if (standby) ctx->name_ = name + "_standby";
  o.dds.name = ctx->name_;
  runtime::init_logging({ctx->name_, "", o.log_level});
  if (o.life > 1) spdlog::warn("{}: started again by the run (life {})", ctx->name_, o.life);
  try {
    ctx->root_ = config::Node::load_file(o.scenario_file);
    ctx->scenario_ = config::load_scenario(*ctx->root_);
    ctx->run_ = load_run_settings(*ctx->root_);
    ctx->layout_ =
        config::resolve_run_layout(*ctx->root_, ctx->scenario_.team.agents, run_clock(o.clock));
  } catch (const config::ConfigError& e) {
    exit_code = config::report_config_error(e);
    return nullptr;
  }
  if (with_id && o.id > ctx->scenario_.team.agents) {
    std::cerr << ctx->name_ << ": --id " << o.id << " but the scenario has "
              << ctx->scenario_.team.agents << " agents\n";
    exit_code = 2;
    return nullptr;
  }
  // A folder that cannot be made or a DDS profile that does not load is bad input, said
  // in one line like the rest, never an abort.
  std::error_code ec;
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << ctx->name_ << ": --out " << o.out_dir << ": " << ec.message() << '\n';
    exit_code = 2;
    return nullptr;
  }
  dds::log_dropped_samples();
  if (!o.flight_controller_address.empty() && !o.dds.security_dir.empty()) {
    std::cerr << ctx->name_ << ": --flight-controller-address: not with --security\n";
    exit_code = 2;
    return nullptr;
  }
  // Wall clock: the process's real-time priority before DDS starts its threads, which
  // inherit it. Asked for and refused is a flight that would run starved: exit 2.
  if (const int priority = ctx->run_.realtime.of_process(ctx->name_);
      priority > 0 && o.clock == runtime::ClockMode::kWall) {
    const std::string why = runtime::use_fifo_scheduling(priority);
    if (!why.empty()) {
      std::cerr << ctx->name_ << ": run.realtime: SCHED_FIFO priority " << priority
                << " refused: " << why << " (needs root, CAP_SYS_NICE or an rtprio limit)\n";
      exit_code = 2;
      return nullptr;
    }
    spdlog::info("SCHED_FIFO priority {}", priority);
  }
  try {
    ctx->participant_ = std::make_unique<dds::Participant>(o.dds);
    if (!o.flight_controller_address.empty()) {
      dds::ParticipantOptions fc = o.dds;
      fc.bind_address = o.flight_controller_address;
      fc.name = ctx->name_ + "_flight_controller";
      ctx->fc_participant_ = std::make_unique<dds::Participant>(fc);
    }
  } catch (const dds::DdsError& e) {
    // Fast DDS's own log of the failure first (its thread writes it in pieces to stdout),
    // then ours in one write, so that ours is a whole line of its own (seen split in CI).
    eprosima::fastdds::dds::Log::Flush();
    const std::string line = ctx->name_ + ": " + e.what() + "\n";
    std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
    exit_code = 2;
    return nullptr;
  }
  spdlog::info("{} up: scenario {}, clock {}, domain {}", ctx->name_, ctx->scenario_.name,
               runtime::to_string(o.clock), o.dds.domain_id);
  exit_code = 0;
  return ctx;
}

std::unique_ptr<NodeContext> NodeContext::make(const std::string& name,
                                               const CommonOptions& options,
                                               const scenario::Scenario& scenario,
                                               const RunSettings& run) {
  std::unique_ptr<NodeContext> ctx(new NodeContext());
  ctx->name_ = name;
  ctx->stop_ = std::make_unique<runtime::SignalStop>([c = ctx.get()] { c->waiter_.notify(); });
  ctx->options_ = options;
  ctx->options_.dds.name = name;
  ctx->options_.dds.delivery = options.clock == runtime::ClockMode::kLockstep
                                   ? dds::Delivery::kDurable
                                   : dds::Delivery::kLatestValue;
  runtime::init_logging({name, "", options.log_level});
  ctx->root_ = config::Node::load_string("{}", name);
  ctx->scenario_ = scenario;
  ctx->run_ = run;
  ctx->layout_ =
      config::resolve_run_layout(*ctx->root_, scenario.team.agents, run_clock(options.clock));
  ctx->participant_ = std::make_unique<dds::Participant>(ctx->options_.dds);
  return ctx;
}

std::string NodeContext::out_path(const std::string& file) const {
  return options_.out_dir.empty() ? std::string() : options_.out_dir + "/" + file;
}

void write_text_file(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text << "\n";
  }
  std::filesystem::rename(tmp, path);
}

dds::QosTiming setpoint_timing(const NodeContext& ctx) {
  dds::QosTiming q;
  if (!ctx.layout().standby_planner) return q;
  const double periods = 1.5 / (ctx.run().control_rate_hz * dds::kSetpointTopic.info.period_s);
  q.writer_deadline_periods = periods;
  q.reader_deadline_periods = periods;
  return q;
}

}  // namespace coflow::node
