#include "topic_cmd.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "coflow/config/run_layout.hpp"
#include "coflow/config/scenario_loader.hpp"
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
    // A per-instance topic is one DDS topic per agent (or body): "<name>/<id>".
    const std::string name = std::string(t.name) + (t.per_instance ? "/<id>" : "");
    std::printf("%-26s %-32.*s %-10.*s %-9g %.*s\n", name.c_str(),
                static_cast<int>(t.type_name.size()), t.type_name.data(),
                static_cast<int>(dds::to_string(t.qos).size()), dds::to_string(t.qos).data(),
                t.period_s, static_cast<int>(t.route.size()), t.route.data());
  }
  return 0;
}

// The readers of one table topic: itself, or for a per-instance one every instance (ids
// 0..16: bodies 0..N, agents 1..N) or the one named "<name>/<id>".
template <class TopicT>
class TopicReaders {
 public:
  using T = typename TopicT::Type;
  TopicReaders(dds::Participant& p, const TopicT& topic, int instance, dds::Waiter* w) {
    if (!topic.info.per_instance) {
      readers_.push_back(std::make_unique<dds::Reader<const TopicT>>(p, topic, w));
    } else if (instance >= 0) {
      readers_.push_back(std::make_unique<dds::Reader<const TopicT>>(p, topic.of(instance), w));
    } else {
      readers_ = dds::instance_readers(p, topic, 0, kMaxInstance, w);
    }
    name_ = instance >= 0 || !topic.info.per_instance ? readers_.front()->name()
                                                      : p.full_name(topic.info, 0);
    if (instance < 0 && topic.info.per_instance) name_.replace(name_.size() - 1, 1, "*");
  }
  bool take(T& out) {
    for (std::size_t i = 0; i < readers_.size(); ++i) {
      // Round robin: a busy instance does not starve the others.
      auto& r = readers_[(next_ + i) % readers_.size()];
      if (r->take(out)) {
        next_ = (next_ + i + 1) % readers_.size();
        return true;
      }
    }
    return false;
  }
  int matched() const {
    int n = 0;
    for (const auto& r : readers_) n += r->matched();
    return n;
  }
  std::uint64_t dropped_invalid() const {
    std::uint64_t n = 0;
    for (const auto& r : readers_) n += r->stats().dropped_invalid.load();
    return n;
  }
  const std::string& name() const { return name_; }

 private:
  static constexpr int kMaxInstance = 16;  // scenario::kMaxTeamSize
  std::vector<std::unique_ptr<dds::Reader<const TopicT>>> readers_;
  std::size_t next_{0};
  std::string name_;
};

// "coflow/agent/onboard/2" -> ("coflow/agent/onboard", 2); else (name, -1).
std::pair<std::string, int> split_instance(const std::string& name) {
  const auto slash = name.rfind('/');
  if (slash == std::string::npos || slash + 1 >= name.size() || slash + 3 < name.size() ||
      name.find_first_not_of("0123456789", slash + 1) != std::string::npos)
    return {name, -1};
  return {name.substr(0, slash), std::stoi(name.substr(slash + 1))};
}

// Runs `body(readers, waiter, stop)` for the topic named in args, whatever its type.
template <class F>
int with_topic(const TopicArgs& args, F&& body) {
  bool found = false;
  int rc = 0;
  const auto [base, instance] = split_instance(args.topic);
  auto attempt = [&, base = base, instance = instance](const auto& topic) {
    if (found) return;
    const bool whole = topic.info.name == args.topic;
    const bool one = topic.info.per_instance && instance >= 0 && topic.info.name == base;
    if (!whole && !one) return;
    found = true;
    dds::Waiter waiter;
    runtime::SignalStop stop([&] { waiter.notify(); });
    dds::Participant p(args.participant);
    TopicReaders<std::decay_t<decltype(topic)>> readers(p, topic, whole ? -1 : instance, &waiter);
    rc = body(readers, waiter, stop);
  };
  attempt(dds::kClockTopic);
  attempt(dds::kMocapPoseTopic);
  attempt(dds::kOnboardTopic);
  attempt(dds::kArmStateTopic);
  attempt(dds::kObstacleTopic);
  attempt(dds::kSetpointTopic);
  attempt(dds::kDecisionTopic);
  attempt(dds::kPathTopic);
  attempt(dds::kMissionTopic);
  attempt(dds::kMissionReplyTopic);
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
                           std::string& described, std::optional<RunRecord>* record) {
  auto use = [&](const RunRecord& r) {
    if (record) *record = r;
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
                    static_cast<unsigned long long>(reader.dropped_invalid()));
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
  // Before the mission goes out, so that no answer is missed.
  dds::Reader<decltype(dds::kMissionReplyTopic)> replies(p, dds::kMissionReplyTopic, &waiter);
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
  std::printf("mission %s sent t_ns=%lld to %d of %d readers%s\n", args.command.c_str(),
              static_cast<long long>(sent_ns), writer.matched(), args.expect,
              acked ? ", all acknowledged" : ", NOT all acknowledged");
  std::fflush(stdout);
  if (!acked) return 1;
  // Delivered is not done: a flight-controller bridge may refuse (no proof of life yet, not
  // landed) or fail (PX4 did not arm). Its answer, by our sequence number, says which.
  if (command != msg::MISSION_ARM && command != msg::MISSION_DISARM &&
      command != msg::MISSION_LAND && command != msg::MISSION_ABORT)
    return 0;
  const int bridges = args.bridges >= 0 ? args.bridges : replies.matched();
  if (bridges == 0) return 0;
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000));
  std::map<std::uint32_t, msg::MissionReply> final;  // per bridge: done or refused
  msg::MissionReply r;
  for (;;) {
    const auto seen = waiter.generation();
    while (replies.take(r)) {
      if (r.sequence_number() != m.sequence_number()) continue;  // another mission's
      // Land is taken and done by itself (the disarm follows the landing): its acceptance is
      // final; arm and disarm end done or refused.
      const bool final_answer = r.outcome() != msg::MISSION_REPLY_ACCEPTED ||
                                command == msg::MISSION_LAND || command == msg::MISSION_ABORT;
      if (final_answer) final[r.agent_id()] = r;
    }
    if (static_cast<int>(final.size()) >= bridges) break;
    if (std::chrono::steady_clock::now() >= until) break;
    waiter.wait_until(seen, until);
  }
  int refused = 0;
  for (const auto& [id, a] : final) {
    if (a.outcome() != msg::MISSION_REPLY_REFUSED) continue;
    ++refused;
    std::fprintf(stderr, "coflow mission: %s refused by px4 bridge %u: %s\n", args.command.c_str(),
                 id, a.reason().c_str());
  }
  const int silent = bridges - static_cast<int>(final.size());
  if (silent > 0) {
    std::fprintf(
        stderr,
        "coflow mission: %s: %d of %d flight-controller bridges did not answer within %g s\n",
        args.command.c_str(), silent, bridges, args.timeout_s);
  }
  if (refused > 0 || silent > 0) return 1;
  std::printf("mission %s done by %d of %d flight-controller bridges\n", args.command.c_str(),
              bridges, bridges);
  return 0;
}

int mission_bridges(const RunRecord& r) {
  const config::Node root = config::Node::load_file(r.scenario);
  const int agents = config::load_scenario(root).team.agents;
  const config::RunLayout layout = config::resolve_run_layout(
      root, agents, config::parse_run_clock(r.clock).value_or(config::RunClock::kLockstep));
  return static_cast<int>(
      std::count_if(layout.processes.begin(), layout.processes.end(),
                    [](const auto& p) { return p.role == config::RunProcess::Role::kPx4Bridge; }));
}

int mission_readers(const RunRecord& r) {
  const config::Node root = config::Node::load_file(r.scenario);
  const int agents = config::load_scenario(root).team.agents;
  const config::RunLayout layout = config::resolve_run_layout(
      root, agents, config::parse_run_clock(r.clock).value_or(config::RunClock::kLockstep));
  using Role = config::RunProcess::Role;
  return static_cast<int>(
      std::count_if(layout.processes.begin(), layout.processes.end(), [](const auto& p) {
        return p.role == Role::kPlanner || p.role == Role::kAgent || p.role == Role::kPx4Bridge;
      }));
}

}  // namespace coflow::tools
