#include "record_cmd.hpp"

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/waiter.hpp"
#include "coflow/mcap/format.hpp"
#include "coflow/runtime/process.hpp"
#include "coflow/version.hpp"
#include "file_sink.hpp"
#include "recorder.hpp"
#include "replayer.hpp"
#include "run_registry.hpp"

namespace coflow::tools {

namespace {

using SteadyClock = std::chrono::steady_clock;

// The live run on these DDS options, if one is flying (its scenario and clock).
std::optional<RunRecord> run_on(const dds::ParticipantOptions& o) {
  for (const RunRecord& r : live_runs())
    if (r.domain_id == o.domain_id && r.partition == o.partition) return r;
  return std::nullopt;
}

dds::Delivery delivery_of(const std::string& clock) {
  return clock == "wall" ? dds::Delivery::kLatestValue : dds::Delivery::kDurable;
}

}  // namespace

std::map<std::string, std::string> recording_metadata(const std::string& scenario_file,
                                                      const std::string& clock,
                                                      const std::string& run_name) {
  std::map<std::string, std::string> m{{"coflow_version", COFLOW_VERSION_LINE},
                                       {"clock", clock.empty() ? "unknown" : clock},
                                       {"run", run_name},
                                       {"scenario_file", scenario_file}};
  if (!scenario_file.empty()) {
    try {
      const scenario::Scenario sc = config::load_scenario_file(scenario_file);
      m["scenario"] = sc.name;
      m["team_size"] = std::to_string(sc.team.agents);
    } catch (const std::exception&) {
      m["scenario"] = "";  // the file moved since the run started: its path still says which
    }
  }
  return m;
}

std::unique_ptr<record::Recorder> start_flight_recorder(
    const std::string& me, const std::string& path, const std::string& compression,
    const dds::ParticipantOptions& participant, const std::string& clock,
    const std::map<std::string, std::string>& metadata, int& exit_code) {
  exit_code = 0;
  const auto c = mcap::parse_compression(compression);
  if (!c) {
    std::cerr << me << "--record-compression " << compression << ": not one of none, lz4, zstd\n";
    exit_code = 2;
    return nullptr;
  }
  record::RecorderOptions ro;
  ro.path = path;
  ro.compression = *c;
  ro.delivery = clock == "wall" ? dds::Delivery::kLatestValue : dds::Delivery::kDurable;
  ro.metadata = metadata;
  try {
    auto r = std::make_unique<record::Recorder>(participant, ro);
    r->start();
    return r;
  } catch (const record::RecordError& e) {
    std::cerr << me << "--record " << e.what() << "\n";
    exit_code = 2;
  }
  return nullptr;
}

int record(const RecordArgs& args) {
  const auto compression = mcap::parse_compression(args.compression);
  if (!compression) {
    std::cerr << "coflow record: --compression " << args.compression
              << ": not one of none, lz4, zstd\n";
    return 2;
  }
  const std::optional<RunRecord> run = run_on(args.participant);
  const std::string clock = !args.clock.empty() ? args.clock : run ? run->clock : "lockstep";
  record::RecorderOptions ro;
  ro.path = args.out;
  ro.compression = *compression;
  ro.delivery = delivery_of(clock);
  ro.reliable = args.reliable;
  ro.metadata = recording_metadata(run ? run->scenario : "", clock, run ? run->name : "");
  // Before any thread exists (the participant's): the signals are then this one's to take.
  dds::Waiter waiter;
  runtime::SignalStop stop([&] { waiter.notify(); });
  std::unique_ptr<record::Recorder> recorder;
  try {
    recorder = std::make_unique<record::Recorder>(args.participant, ro);
  } catch (const record::RecordError& e) {
    std::cerr << "coflow record: " << e.what() << "\n";
    return 2;
  }
  recorder->start();
  std::cerr << "coflow record: " << args.described << " -> " << args.out << " (Ctrl-C stops)\n";
  const auto start = SteadyClock::now();
  // The main thread only watches for the end: a signal, the duration, the run's end.
  while (!stop.stop_requested()) {
    const auto seen = waiter.generation();
    if (args.duration_s > 0.0 &&
        SteadyClock::now() - start >= std::chrono::duration<double>(args.duration_s))
      break;
    if (run && !run_on(args.participant)) break;  // the run has ended
    waiter.wait_for(seen, std::chrono::milliseconds(100));
  }
  const nlohmann::json summary = recorder->stop();
  std::cout << summary.dump(2) << "\n";
  std::cerr << "coflow record: " << summary["messages"] << " messages on "
            << summary["channels"].size() << " channels, " << summary["dropped"] << " dropped, "
            << summary["missed"] << " missed, " << summary["bytes"] << " bytes\n";
  if (!summary["ok"].get<bool>()) {
    std::cerr << "coflow record: " << args.out << ": write error (disk full?)\n";
    return 1;
  }
  return 0;
}

int replay(const ReplayArgs& args) {
  record::ReplayOptions ro;
  ro.path = args.file;
  ro.rate = args.rate;
  ro.expect_readers = args.expect_readers;
  ro.wait_s = args.wait_s;
  ro.delivery = delivery_of(args.clock);
  ro.exclude = args.exclude;
  ro.await_topic = args.await_topic;
  ro.by_publish_time = args.order == "publish";
  runtime::SignalStop stop([] {});
  nlohmann::json r;
  try {
    r = record::replay(args.participant, ro, [&] { return stop.stop_requested(); });
  } catch (const record::RecordError& e) {
    std::cerr << "coflow replay: " << e.what() << "\n";
    return 2;
  } catch (const mcap::McapError& e) {
    std::cerr << "coflow replay: " << args.file << ": " << e.what() << "\n";
    return 2;
  }
  std::cout << r.dump(2) << "\n";
  if (!r["readers_found"].get<bool>())
    std::cerr << "coflow replay: not every topic had " << args.expect_readers << " readers within "
              << args.wait_s << " s (" << args.described << ")\n";
  if (r["unacked_writers"].get<int>() > 0)
    std::cerr << "coflow replay: " << r["unacked_writers"]
              << " topics not acknowledged by every reader\n";
  const bool answered = r.value("answer_timeouts", 0) == 0;
  if (!answered)
    std::cerr << "coflow replay: tick " << r["ticks_awaited"] << " not answered on "
              << args.await_topic << " within " << args.wait_s << " s: stopped there\n";
  return r["readers_found"].get<bool>() && r["unacked_writers"].get<int>() == 0 && answered ? 0 : 1;
}

}  // namespace coflow::tools
