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
//     simulated time over wall time, 2 agents at 200 Hz.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/stats.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/testing/support.hpp"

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
};

Flight flight(const std::string& tag) {
  Flight f;
  f.out = fs::temp_directory_path() / ("coflow_bench_" + std::to_string(getpid()) + "_" + tag);
  fs::remove_all(f.out);
  f.domain = std::to_string(20 + getpid() % 200);
  f.prefix = "bench" + std::to_string(getpid()) + "_" + tag + "/";
  return f;
}

coflow::testing::Child start(const Flight& f, const std::string& scenario, const std::string& clock) {
  return coflow::testing::Child(coflow::testing::binary("tools/coflow"),
                                {"run", "--scenario", scenario, "--out", f.out.string(), "--clock", clock,
                                 "--domain", f.domain, "--topic-prefix", f.prefix, "--quiet"});
}

void BM_WallPipelineLatency(benchmark::State& state) {
  std::vector<double> floor_us, actuator_us;
  double compute_p50_us = -1.0, compute_p99_us = -1.0;
  for (auto _ : state) {
    const Flight f = flight("wall");
    cdds::ParticipantOptions o;
    o.domain_id = std::stoi(f.domain);
    o.topic_prefix = f.prefix;
    cdds::Participant p(o);
    cdds::Waiter w;
    cdds::Reader<decltype(cdds::kMocapPoseTopic)> poses(p, cdds::kMocapPoseTopic, &w);
    cdds::Reader<decltype(cdds::kCommandTopic)> commands(p, cdds::kCommandTopic, &w);
    coflow::runtime::WallClock wall;
    floor_us.reserve(4096);
    actuator_us.reserve(8192);
    const auto t0 = std::chrono::steady_clock::now();
    coflow::testing::Child run = start(f, std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml", "wall");
    coflow::msg::MocapPose pose;
    coflow::msg::ActuatorCommand cmd;
    std::array<std::uint64_t, 17> last_source{};
    while (run.running()) {
      run.drain();  // never let a full pipe block the launcher
      const auto seen = w.generation();
      bool any = false;
      while (poses.take(pose)) {
        any = true;
        if (pose.body_id() >= 1) floor_us.push_back(1e-3 * static_cast<double>(wall.now_ns() - static_cast<std::int64_t>(pose.sample_time_ns())));
      }
      while (commands.take(cmd)) {
        any = true;
        // The first command from each pose (the agent's later cycles reuse it until the next).
        const auto id = std::min<std::size_t>(cmd.agent_id(), last_source.size() - 1);
        if (cmd.source_pose_time_ns() > 0 && cmd.source_pose_time_ns() != last_source[id]) {
          last_source[id] = cmd.source_pose_time_ns();
          actuator_us.push_back(1e-3 * static_cast<double>(wall.now_ns() - static_cast<std::int64_t>(cmd.source_pose_time_ns())));
        }
      }
      if (!any) w.wait_for(seen, 20ms);
    }
    run.wait_exit(5s);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    // The agents' own measurement: the worse of the two.
    for (const char* a : {"coflow_agent_1_summary.json", "coflow_agent_2_summary.json"}) {
      const auto j = read_json(f.out / a);
      if (!j.is_object() || !j.contains("pose_to_command_s")) continue;
      compute_p50_us = std::max(compute_p50_us, 1e6 * j["pose_to_command_s"].value("p50", -1.0));
      compute_p99_us = std::max(compute_p99_us, 1e6 * j["pose_to_command_s"].value("p99", -1.0));
    }
    const auto s = read_json(f.out / "summary.json");
    if (!s.is_object() || !s.value("reached", false)) state.SkipWithError("the wall-clock flight did not arrive");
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
BENCHMARK(BM_WallPipelineLatency)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

void BM_LockstepSpeedup(benchmark::State& state) {
  double factor = 0.0, sim_s = 0.0;
  for (auto _ : state) {
    const Flight f = flight("lockstep");
    const auto t0 = std::chrono::steady_clock::now();
    coflow::testing::Child run = start(f, std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml", "lockstep");
    run.wait_exit(300s);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto s = read_json(f.out / "summary.json");
    if (!s.is_object() || !s.value("reached", false)) state.SkipWithError("the lockstep flight did not arrive");
    factor = s.is_object() ? s.value("realtime_factor", 0.0) : 0.0;
    sim_s = s.is_object() ? s.value("sim_time_s", 0.0) : 0.0;
    fs::remove_all(f.out);
  }
  state.counters["realtime_factor"] = factor;
  state.counters["sim_time_s"] = sim_s;
}
BENCHMARK(BM_LockstepSpeedup)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
