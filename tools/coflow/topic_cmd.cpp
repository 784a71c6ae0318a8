#include "topic_cmd.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/process.hpp"
#include "msg_text.hpp"

namespace coflow::tools {

namespace {

using namespace std::chrono_literals;

int topic_list_impl() {
  std::printf("%-26s %-32s %-8s %-9s %s\n", "topic", "type", "qos", "period_s", "from -> to");
  for (const auto& t : dds::kAllTopics) {
    std::printf("%-26.*s %-32.*s %-8.*s %-9g %.*s\n", static_cast<int>(t.name.size()), t.name.data(),
                static_cast<int>(t.type_name.size()), t.type_name.data(),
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

bool time_up(const TopicArgs& args, std::chrono::steady_clock::time_point start) {
  return args.duration_s > 0.0 &&
         std::chrono::steady_clock::now() - start > std::chrono::duration<double>(args.duration_s);
}

}  // namespace

int topic_list(const TopicArgs&) { return topic_list_impl(); }

int topic_echo(const TopicArgs& args) {
  return with_topic(args, [&](auto& reader, dds::Waiter& w, runtime::SignalStop& stop) {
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
