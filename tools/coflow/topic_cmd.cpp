#include "topic_cmd.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/process.hpp"
#include "msg_text.hpp"
#include "run_registry.hpp"

namespace coflow::tools {

namespace {

using namespace std::chrono_literals;

int topic_list_impl() {
  std::printf("%-26s %-32s %-10s %-9s %s\n", "topic", "type", "qos", "period_s", "from -> to");
  for (const auto& t : dds::kAllTopics) {
    std::printf("%-26.*s %-32.*s %-10.*s %-9g %.*s\n", static_cast<int>(t.name.size()),
                t.name.data(), static_cast<int>(t.type_name.size()), t.type_name.data(),
                static_cast<int>(dds::to_string(t.qos).size()), dds::to_string(t.qos).data(),
                t.period_s, static_cast<int>(t.route.size()), t.route.data());
  }
  return 0;
}

// Runs `body(reader, waiter, stop)` for the topic named in args, whatever its type.
template <class F>
int with_topic(const TopicArgs& args, F&& body) {
  bool found = false;
  int rc = 0;
  auto attempt = [&](const auto& topic) {
    if (found || topic.info.name != args.topic) return;
    found = true;
    dds::Waiter waiter;
    runtime::SignalStop stop([&] { waiter.notify(); });
    dds::Participant p(args.participant);
    dds::Reader<std::decay_t<decltype(topic)>> reader(p, topic, &waiter);
    rc = body(reader, waiter, stop);
  };
  attempt(dds::kClockTopic);
  attempt(dds::kMocapPoseTopic);
  attempt(dds::kOnboardTopic);
  attempt(dds::kArmStateTopic);
  attempt(dds::kObstacleTopic);
  attempt(dds::kSetpointTopic);
  attempt(dds::kPathTopic);
  attempt(dds::kMissionTopic);
  attempt(dds::kAgentStateTopic);
  attempt(dds::kCommandTopic);
  attempt(dds::kTruthTopic);
  if (!found) {
    std::cerr << "coflow topic: unknown topic '" << args.topic << "' (see coflow topic list)\n";
    return 2;
  }
  return rc;
}

// Waits (bounded) for a publisher of the topic; false after saying there is none.
template <class ReaderT>
bool publisher_found(const TopicArgs& args, ReaderT& reader, dds::Waiter& w,
                     runtime::SignalStop& stop) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(args.wait_s);
  while (reader.matched() == 0 && !stop.stop_requested()) {
    const auto seen = w.generation();
    if (std::chrono::steady_clock::now() >= until) {
      std::cerr << "coflow topic: nothing publishes " << args.topic << " (" << args.described
                << ") after " << args.wait_s << " s\n";
      return false;
    }
    w.wait_until(seen, until);
  }
  return true;
}

bool time_up(const TopicArgs& args, std::chrono::steady_clock::time_point start) {
  return args.duration_s > 0.0 &&
         std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.duration_s);
}

}  // namespace

int topic_list(const TopicArgs&) { return topic_list_impl(); }

std::string resolve_target(const std::string& run, bool explicit_dds, dds::ParticipantOptions& o,
                           std::string& described) {
  auto use = [&](const RunRecord& r) {
    o.domain_id = r.domain_id;
    o.partition = r.partition;
    o.topic_prefix = r.topic_prefix;
    described = "run " + r.name + ", domain " + std::to_string(r.domain_id);
  };
  if (!run.empty()) {
    if (const auto r = find_run(run)) {
      use(*r);
      return {};
    }
    std::string names;
    for (const RunRecord& r : live_runs()) names += (names.empty() ? "" : ", ") + r.name;
    return "no run named " + run + " is flying" +
           (names.empty() ? std::string() : " (flying: " + names + ")");
  }
  if (!explicit_dds) {
    const std::vector<RunRecord> runs = live_runs();
    if (runs.size() == 1) {
      use(runs.front());
      return {};
    }
    if (runs.size() > 1) {
      std::string names;
      for (const RunRecord& r : runs) names += (names.empty() ? "" : ", ") + r.name;
      return "several runs are flying (" + names + "): choose one with --run";
    }
  }
  described = "domain " + std::to_string(o.domain_id) +
              (o.partition.empty() ? "" : ", partition " + o.partition);
  return {};
}

int topic_echo(const TopicArgs& args) {
  return with_topic(args, [&](auto& reader, dds::Waiter& w, runtime::SignalStop& stop) {
    if (!publisher_found(args, reader, w, stop)) return 1;
    typename std::decay_t<decltype(reader)>::T sample;
    int printed = 0;
    const auto start = std::chrono::steady_clock::now();
    while (!stop.stop_requested() && !time_up(args, start)) {
      const auto seen = w.generation();
      while (reader.take(sample)) {
        std::cout << to_text(sample) << '\n' << std::flush;
        if (args.count > 0 && ++printed >= args.count) return 0;
      }
      w.wait_for(seen, 100ms);
    }
    return 0;
  });
}

int topic_hz(const TopicArgs& args) {
  return with_topic(args, [&](auto& reader, dds::Waiter& w, runtime::SignalStop& stop) {
    if (!publisher_found(args, reader, w, stop)) return 1;
    typename std::decay_t<decltype(reader)>::T sample;
    const auto start = std::chrono::steady_clock::now();
    auto window_start = start;
    std::uint64_t in_window = 0;
    while (!stop.stop_requested() && !time_up(args, start)) {
      const auto seen = w.generation();
      while (reader.take(sample)) ++in_window;
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - window_start).count();
      if (elapsed >= args.window_s) {
        std::printf("%s: %.2f Hz (%llu samples in %.2f s, %llu dropped invalid)\n",
                    reader.name().c_str(), static_cast<double>(in_window) / elapsed,
                    static_cast<unsigned long long>(in_window), elapsed,
                    static_cast<unsigned long long>(reader.stats().dropped_invalid.load()));
        std::fflush(stdout);
        in_window = 0;
        window_start = now;
      }
      w.wait_for(seen, 50ms);
    }
    return 0;
  });
}

}  // namespace coflow::tools

namespace coflow::tools {

int mission_send(const MissionArgs& args) {
  std::uint8_t command = msg::MISSION_HOLD;
  if (args.command == "go")
    command = msg::MISSION_GO;
  else if (args.command == "hold")
    command = msg::MISSION_HOLD;
  else if (args.command == "land")
    command = msg::MISSION_LAND;
  else if (args.command == "abort")
    command = msg::MISSION_ABORT;
  else if (args.command == "arm")
    command = msg::MISSION_ARM;
  else if (args.command == "disarm")
    command = msg::MISSION_DISARM;
  else {
    std::cerr << "coflow mission: unknown command '" << args.command
              << "' (go, hold, land, abort, arm, disarm)\n";
    return 2;
  }
  dds::Waiter waiter;
  dds::Participant p(args.participant);
  dds::Writer<decltype(dds::kMissionTopic)> writer(p, dds::kMissionTopic);
  // The planner and every agent read missions; wait until as many as expected matched.
  if (!writer.wait_matched(args.expect,
                           std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000)),
                           waiter)) {
    std::cerr << "coflow mission: " << writer.matched() << " of " << args.expect
              << " coflow processes found within " << args.timeout_s << " s (" << args.described
              << "); nothing sent\n";
    return 1;
  }
  msg::Mission m;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  m.sequence_number(static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now).count()));
  const std::int64_t sent_ns = runtime::WallClock().now_ns();
  m.sample_time_ns(static_cast<std::uint64_t>(sent_ns));
  m.command(command);
  writer.write(m);
  // Transient local: a reader still matching gets it from the history while we wait.
  const bool acked =
      writer.wait_acked(std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000)));
  std::printf("mission %s sent t_ns=%lld to %d readers%s\n", args.command.c_str(),
              static_cast<long long>(sent_ns), writer.matched(),
              acked ? ", all acknowledged" : ", NOT all acknowledged");
  return acked ? 0 : 1;
}

}  // namespace coflow::tools
