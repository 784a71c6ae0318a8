// The pipeline on a real flight (every process separate, loopback DDS):
//   BM_WallPipelineLatency  `coflow run` of the short hop on the wall clock. Measured in
//     the same run, all on CLOCK_MONOTONIC:
//       floor    the simulator's pose publication -> its receipt by a plain subscriber
//                here (the raw DDS one-way time, same host, same moment);
//       compute  pose publication -> the agent's command computed from it (the agents'
//                own measurement, their summaries' pose_to_command_s);
//       actuator pose publication -> that command's receipt here (what a flight-controller
//                bridge would see: two DDS hops and the agent's cycle).
//   BM_LockstepSpeedup  `coflow run` of the paper's single-obstacle case in lockstep:
//     simulated time over wall time, 2 agents at 200 Hz; CPU of every process per tick.
// Each runs plain (secure:0) and with DDS Security (secure:1: keys made here by the
// library behind `coflow security init`, `coflow run --security`, the bench's own
// participant as the operator identity), so the cost of security is measured in one run.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/stats.hpp"
#include "coflow/security/folder.hpp"
#include "coflow/testing/support.hpp"
#include "run_registry.hpp"

namespace {

namespace fs = std::filesystem;
namespace cdds = coflow::dds;
using namespace std::chrono_literals;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

struct Flight {
  fs::path out;
  std::string domain;
  std::string prefix;
  std::string name;  // the run's, by which its DDS partition is found (run_registry.hpp)
};

// One security folder for the whole benchmark run, removed at exit.
struct Keys {
  Keys() {
    char tmpl[] = "/tmp/coflow_bench_pipeline_sec_XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp");
    root = tmpl;
    coflow::security::InitOptions o;
    o.dir = (root / "keys").string();
    o.agents = 2;
    coflow::security::init(o);
  }
  ~Keys() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  fs::path dir() const { return root / "keys"; }
  fs::path root;
};
const Keys& keys() {
  static const Keys k;
  return k;
}

// CPU time (user + system) of every child waited for so far, this process's included.
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Flight flight(const std::string& tag) {
  Flight f;
  f.out = fs::temp_directory_path() / ("coflow_bench_" + std::to_string(getpid()) + "_" + tag);
  fs::remove_all(f.out);
  f.domain = std::to_string(20 + getpid() % 200);
  f.prefix = "bench" + std::to_string(getpid()) + "_" + tag + "/";
  f.name = "bench_" + std::to_string(getpid()) + "_" + tag;
  return f;
}

coflow::testing::Child start(const Flight& f, const std::string& scenario, const std::string& clock,
                             bool secure) {
  std::vector<std::string> args = {"run",     "--scenario", scenario,   "--out",  f.out.string(),
                                   "--clock", clock,        "--domain", f.domain, "--topic-prefix",
                                   f.prefix,  "--name",     f.name,     "--quiet"};
  if (secure) {
    args.push_back("--security");
    args.push_back(keys().dir().string());
  }
  return coflow::testing::Child(coflow::testing::binary("tools/coflow"), args);
}

void BM_WallPipelineLatency(benchmark::State& state) {
  const bool secure = state.range(0) != 0;
  std::vector<double> floor_us, actuator_us;
  double compute_p50_us = -1.0, compute_p99_us = -1.0;
  for (auto _ : state) {
    const Flight f = flight(secure ? "wall_sec" : "wall");
    coflow::testing::Child run =
        start(f, std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml", "wall", secure);
    // The run's partition is its own: join it as the tools do (coflow topic --run).
    if (!run.wait_for_line("coflow run: " + f.name + ":", 20s)) {
      state.SkipWithError("the wall-clock run did not start");
      break;
    }
    const auto rec = coflow::tools::find_run(f.name);
    if (!rec) {
      state.SkipWithError("the wall-clock run is not in the run registry");
      break;
    }
    cdds::ParticipantOptions o;
    o.domain_id = rec->domain_id;
    o.partition = rec->partition;
    o.topic_prefix = rec->topic_prefix;
    // As every tool reads (tools/coflow/main.cpp): the durable default's reliable command
    // readers never matched the wall-clock agents' best-effort writers (commands=0).
    o.delivery = cdds::Delivery::kLatestValue;
    if (secure) {
      o.security_dir = keys().dir().string();
      o.security_identity = "operator";
    }
    cdds::Participant p(o);
    cdds::Waiter w;
    // Every body's poses and both agents' commands (one topic each).
    auto poses = cdds::instance_readers(p, cdds::kMocapPoseTopic, 0, 2, &w);
    auto commands = cdds::instance_readers(p, cdds::kCommandTopic, 1, 2, &w);
    auto take_pose = [&](coflow::msg::MocapPose& out) {
      for (auto& r : poses)
        if (r->take(out)) return true;
      return false;
    };
    auto take_command = [&](coflow::msg::ActuatorCommand& out) {
      for (auto& r : commands)
        if (r->take(out)) return true;
      return false;
    };
    coflow::runtime::WallClock wall;
    floor_us.reserve(4096);
    actuator_us.reserve(8192);
    const auto t0 = std::chrono::steady_clock::now();
    coflow::msg::MocapPose pose;
    coflow::msg::ActuatorCommand cmd;
    std::array<std::uint64_t, 17> last_source{};
    while (run.running()) {
      run.drain();  // never let a full pipe block the launcher
      const auto seen = w.generation();
      bool any = false;
      while (take_pose(pose)) {
        any = true;
        if (pose.body_id() >= 1)
          floor_us.push_back(1e-3 *
                             static_cast<double>(wall.now_ns() -
                                                 static_cast<std::int64_t>(pose.sample_time_ns())));
      }
      while (take_command(cmd)) {
        any = true;
        // The first command from each pose (the agent's later cycles reuse it until the next).
        const auto id = std::min<std::size_t>(cmd.agent_id(), last_source.size() - 1);
        if (cmd.source_pose_time_ns() > 0 && cmd.source_pose_time_ns() != last_source[id]) {
          last_source[id] = cmd.source_pose_time_ns();
          actuator_us.push_back(
              1e-3 * static_cast<double>(wall.now_ns() -
                                         static_cast<std::int64_t>(cmd.source_pose_time_ns())));
        }
      }
      if (!any) w.wait_for(seen, 20ms);
    }
    run.wait_exit(5s);
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    // The agents' own measurement: the worse of the two.
    for (const char* a : {"coflow_agent_1_summary.json", "coflow_agent_2_summary.json"}) {
      const auto j = read_json(f.out / a);
      if (!j.is_object() || !j.contains("pose_to_command_s")) continue;
      compute_p50_us = std::max(compute_p50_us, 1e6 * j["pose_to_command_s"].value("p50", -1.0));
      compute_p99_us = std::max(compute_p99_us, 1e6 * j["pose_to_command_s"].value("p99", -1.0));
    }
    const auto s = read_json(f.out / "summary.json");
    if (!s.is_object() || !s.value("reached", false))
      state.SkipWithError("the wall-clock flight did not arrive");
    fs::remove_all(f.out);
  }
  state.counters["floor_p50_us"] = coflow::runtime::percentile(floor_us, 0.50);
  state.counters["floor_p99_us"] = coflow::runtime::percentile(floor_us, 0.99);
  state.counters["compute_p50_us"] = compute_p50_us;
  state.counters["compute_p99_us"] = compute_p99_us;
  state.counters["actuator_p50_us"] = coflow::runtime::percentile(actuator_us, 0.50);
  state.counters["actuator_p99_us"] = coflow::runtime::percentile(actuator_us, 0.99);
  state.counters["poses"] = static_cast<double>(floor_us.size());
  state.counters["commands"] = static_cast<double>(actuator_us.size());
}
BENCHMARK(BM_WallPipelineLatency)
    ->ArgName("secure")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// One lockstep flight timed whole: wall time, its summary, and per 200 Hz tick the wall
// time and every process's CPU (coflow run waits for each).
struct TimedFlight {
  nlohmann::json summary;
  double wall_s{0.0};
  double cpu_per_tick_us{0.0};
  double wall_per_tick_us{0.0};
};

TimedFlight timed_lockstep(const Flight& f, const std::string& scenario, bool secure) {
  TimedFlight r;
  const double cpu0 = children_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  coflow::testing::Child run = start(f, scenario, "lockstep", secure);
  run.wait_exit(600s);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.summary = read_json(f.out / "summary.json");
  const double ticks = (r.summary.is_object() ? r.summary.value("sim_time_s", 0.0) : 0.0) * 200.0;
  if (ticks > 0.0) {
    r.cpu_per_tick_us = 1e6 * (children_cpu_s() - cpu0) / ticks;
    r.wall_per_tick_us = 1e6 * r.wall_s / ticks;
  }
  return r;
}

void BM_LockstepSpeedup(benchmark::State& state) {
  const bool secure = state.range(0) != 0;
  double factor = 0.0, sim_s = 0.0, cpu_per_tick_us = 0.0, tick_us = 0.0;
  for (auto _ : state) {
    const Flight f = flight(secure ? "lockstep_sec" : "lockstep");
    const TimedFlight t = timed_lockstep(
        f, std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml", secure);
    state.SetIterationTime(t.wall_s);
    const nlohmann::json& s = t.summary;
    if (!s.is_object() || !s.value("reached", false))
      state.SkipWithError("the lockstep flight did not arrive");
    factor = s.is_object() ? s.value("realtime_factor", 0.0) : 0.0;
    sim_s = s.is_object() ? s.value("sim_time_s", 0.0) : 0.0;
    cpu_per_tick_us = t.cpu_per_tick_us;
    tick_us = t.wall_per_tick_us;
    fs::remove_all(f.out);
  }
  state.counters["realtime_factor"] = factor;
  state.counters["sim_time_s"] = sim_s;
  state.counters["cpu_per_tick_us"] = cpu_per_tick_us;
  state.counters["wall_per_tick_us"] = tick_us;
}
BENCHMARK(BM_LockstepSpeedup)
    ->ArgName("secure")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// Lockstep by team size (issue #12): single_obstacle with `team.agents` N, 20 s of sim time
// (arrival is reported, not required: the point is the tick's cost as N grows).
void BM_LockstepTeam(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  double factor = 0.0, cpu_per_tick_us = 0.0, tick_us = 0.0, reached = 0.0;
  for (auto _ : state) {
    const Flight f = flight("team" + std::to_string(n));
    std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string from = "agents: 2";
    const auto at = yaml.find(from);
    if (at == std::string::npos) {
      state.SkipWithError("single_obstacle.yaml has no 'agents: 2'");
      break;
    }
    yaml.replace(at, from.size(), "agents: " + std::to_string(n));
    yaml += "run: {max_sim_time_s: 20}\n";
    const fs::path scenario =
        fs::temp_directory_path() / ("coflow_bench_team_" + std::to_string(getpid()) + ".yaml");
    std::ofstream(scenario) << yaml;
    const TimedFlight t = timed_lockstep(f, scenario.string(), false);
    state.SetIterationTime(t.wall_s);
    const nlohmann::json& s = t.summary;
    if (!s.is_object()) state.SkipWithError("the lockstep run wrote no summary");
    factor = s.is_object() ? s.value("realtime_factor", 0.0) : 0.0;
    reached = s.is_object() && s.value("reached", false) ? 1.0 : 0.0;
    cpu_per_tick_us = t.cpu_per_tick_us;
    tick_us = t.wall_per_tick_us;
    fs::remove(scenario);
    fs::remove_all(f.out);
  }
  state.counters["realtime_factor"] = factor;
  state.counters["cpu_per_tick_us"] = cpu_per_tick_us;
  state.counters["wall_per_tick_us"] = tick_us;
  state.counters["reached"] = reached;
}
BENCHMARK(BM_LockstepTeam)
    ->ArgName("agents")
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
