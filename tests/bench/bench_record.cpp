// What recording costs (docs/recording.md, "Cost"):
//   BM_McapWrite/compression/bytes  coflow::mcap's write path alone: one message of `bytes`
//     (CDR-like: repeated doubles) into a chunked file through a sink that only counts,
//     none (0), lz4 (1) or zstd (2): the writer's share of the recorder's work per message.
//   BM_RecordSixteenAgents  a lockstep flight of 16 agents (single_obstacle's team widened,
//     its obstacle removed, the goal out of reach, run.max_sim_time_s of flight) recorded by
//     a `coflow record` process of its own, started before the run on the run's partitions
//     (by wildcard) and stopped after it: that process's CPU time (getrusage of the reaped
//     child: its DDS threads, its file) per second of flight, with its messages, dropped and
//     missed. In lockstep every tick's samples are published, as on the wall clock at
//     200 Hz, so CPU per second of flight is what a real 16-agent flight would ask of the
//     recorder's core. COFLOW_BENCH_RECORDER=PATH records with that coflow executable instead
//     (another build's: an A/B of the recorder alone, the run the same).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "coflow/mcap/format.hpp"
#include "coflow/mcap/writer.hpp"
#include "coflow/testing/support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class CountingSink : public coflow::mcap::ByteSink {
 public:
  bool write(const std::uint8_t* /*data*/, std::size_t size) override {
    bytes += size;
    return true;
  }
  std::uint64_t bytes{0};
};

void BM_McapWrite(benchmark::State& state) {
  const auto compression = static_cast<coflow::mcap::Compression>(state.range(0));
  const auto size = static_cast<std::size_t>(state.range(1));
  // A payload like a sample's: the encapsulation, then doubles that change a little.
  std::vector<std::uint8_t> payload(size, 0);
  payload[1] = 1;
  for (std::size_t i = 4; i + 8 <= size; i += 8) {
    const double v = 0.001 * static_cast<double>(i);
    std::memcpy(&payload[i], &v, sizeof v);
  }
  CountingSink sink;
  coflow::mcap::Writer w(sink, {"", "bench", compression, 1U << 20U});
  const std::uint16_t schema = w.add_schema("coflow::msg::Bench", "omgidl", "struct Bench {};");
  const std::uint16_t channel = w.add_channel(schema, "bench", "cdr");
  std::uint32_t seq = 0;
  std::uint64_t t_ns = 1'000'000'000;
  for (auto _ : state) {
    payload[size - 1] = static_cast<std::uint8_t>(seq);
    if (!w.write_message(channel, seq++, t_ns, t_ns, payload.data(), payload.size())) {
      state.SkipWithError("write_message failed");
      break;
    }
    t_ns += 85'000;  // ~11,800 messages a second: a 16-agent flight's rate
  }
  w.close();
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(size));
  state.counters["file_bytes_per_message"] =
      static_cast<double>(sink.bytes) / static_cast<double>(std::max<std::int64_t>(1, seq));
}
BENCHMARK(BM_McapWrite)
    ->ArgNames({"compression", "bytes"})
    ->ArgsProduct({{0, 1, 2}, {96, 1024}})
    ->Unit(benchmark::kNanosecond);

// CPU time (user + system) of every child reaped so far.
double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// single_obstacle.yaml with 16 agents, no obstacle and the goal out of reach within
// `sim_s` seconds (at 0.8 m/s): a cruise of `sim_s` seconds.
std::string sixteen_agents(double sim_s) {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    if (at == std::string::npos) return false;
    yaml.replace(at, from.size(), to);
    return true;
  };
  if (!replace("agents: 2", "agents: 16") || !replace("goal: [6.0, 0.0]", "goal: [200.0, 0.0]") ||
      !replace("  - {center: [3.0, 0.1], radius: 0.3}\n", "") ||
      !replace("obstacles:", "obstacles: []"))
    return "";
  yaml += "run: {max_sim_time_s: " + std::to_string(sim_s) + "}\n";
  return yaml;
}

void BM_RecordSixteenAgents(benchmark::State& state) {
  const double sim_s = static_cast<double>(state.range(0));
  nlohmann::json record;
  double cpu_s = 0.0, flight_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const std::string tag = std::to_string(getpid());
    const fs::path dir = fs::temp_directory_path() / ("coflow_bench_record_" + tag);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string yaml = sixteen_agents(sim_s);
    if (yaml.empty()) {
      state.SkipWithError("single_obstacle.yaml is not as this benchmark expects");
      break;
    }
    std::ofstream(dir / "sixteen.yaml") << yaml;
    const std::string name = "bench_record_" + tag;
    const std::string domain = std::to_string(20 + getpid() % 200);
    const std::string tools = coflow::testing::binary("tools/coflow");
    // The recorder first, on every partition of this run's name (a DDS partition matches a
    // wildcard; the run's own is "coflow/<name>/<pid>.<boot ns>"), its readers made before
    // any of the run's writers exists, as `coflow run --record` makes them: `missed` then
    // counts samples lost, not samples written before it joined. COFLOW_BENCH_RECORDER:
    // another build's coflow to record with (an A/B of the recorder alone, the run the same).
    const char* other = std::getenv("COFLOW_BENCH_RECORDER");
    coflow::testing::Child recorder(
        other != nullptr && *other != '\0' ? std::string(other) : tools,
        {"record", "--out", (dir / "flight.mcap").string(), "--domain", domain, "--partition",
         "coflow/" + name + "/*", "--clock", "lockstep"});
    if (!recorder.wait_for_line("(Ctrl-C stops)", 30s)) {
      state.SkipWithError("the recorder did not start");
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    coflow::testing::Child run(tools, {"run", "--scenario", (dir / "sixteen.yaml").string(),
                                       "--out", (dir / "run").string(), "--clock", "lockstep",
                                       "--domain", domain, "--name", name, "--quiet"});
    const auto run_code = run.wait_exit(1800s);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu1 = children_cpu_s();  // the run's and its processes'
    // Every process acknowledged its samples before it exited (node::flush_writers): the
    // recorder holds them all, and takes them when told to stop.
    recorder.signal(SIGTERM);
    const auto rec_code = recorder.wait_exit(120s);
    cpu_s = children_cpu_s() - cpu1;
    state.SetIterationTime(wall_s);
    std::ifstream sj(dir / "run" / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(sj, nullptr, false);
    flight_s = summary.is_object() ? summary.value("sim_time_s", 0.0) : 0.0;
    // The recorder's summary: the JSON object it printed (the lines from "{" on).
    std::string text;
    bool in_json = false;
    for (const std::string& line : recorder.lines()) {
      if (line == "{") in_json = true;
      if (in_json) text += line + "\n";
      if (line == "}") in_json = false;
    }
    record = nlohmann::json::parse(text, nullptr, false);
    if (!run_code || (*run_code != 0 && *run_code != 3) || !rec_code || *rec_code != 0 ||
        !record.is_object() || flight_s <= 0.0) {
      // Why, in one line (the run's exit 3 is "goal not reached": expected here).
      static std::string why;
      why = "the recorded 16-agent flight did not complete: run exit " +
            (run_code ? std::to_string(*run_code) : std::string("none (timed out)")) +
            ", recorder exit " +
            (rec_code ? std::to_string(*rec_code) : std::string("none (timed out)")) + ", flight " +
            std::to_string(flight_s) + " s";
      state.SkipWithError(why.c_str());
    }
    fs::remove_all(dir);
  }
  if (!record.is_object()) return;
  const double messages = record.value("messages", 0.0);
  state.counters["flight_s"] = flight_s;
  state.counters["recorder_cpu_s"] = cpu_s;
  state.counters["core_share_pct"] = flight_s > 0.0 ? 100.0 * cpu_s / flight_s : 0.0;
  state.counters["messages"] = messages;
  state.counters["messages_per_flight_s"] = flight_s > 0.0 ? messages / flight_s : 0.0;
  state.counters["cpu_per_message_us"] = messages > 0.0 ? 1e6 * cpu_s / messages : 0.0;
  state.counters["dropped"] = record.value("dropped", 0.0);
  state.counters["missed"] = record.value("missed", 0.0);
  state.counters["bytes"] = record.value("bytes", 0.0);
  state.counters["wall_s"] = wall_s;
}
BENCHMARK(BM_RecordSixteenAgents)
    ->ArgName("flight_s")
    ->Arg(20)
    ->Arg(120)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
