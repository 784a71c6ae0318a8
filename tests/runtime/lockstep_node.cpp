// A small process built on the coflow runtime, for the multi-process lockstep test:
//   --role clock --ids 1,2 --ticks N   publishes ticks, waits for every id's answer
//   --role agent --id I                answers every tick, checks they arrive in order
// Readiness and results are printed as single lines the test waits for.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/lockstep.hpp"
#include "coflow/runtime/process.hpp"

namespace {

using namespace std::chrono_literals;
namespace cdds = coflow::dds;
namespace msg = coflow::msg;
using ClockTopic = decltype(cdds::kClockTopic);
using CommandTopic = decltype(cdds::kCommandTopic);

void say(const std::string& line) {
  std::cout << line << std::endl;  // flushed: the test reads it through a pipe
}

std::int64_t mono_ns() { return coflow::runtime::WallClock().now_ns(); }

int run_clock(cdds::Participant& p, cdds::Waiter& w, const std::vector<std::uint32_t>& ids,
              std::uint64_t ticks, int timeout_ms, coflow::runtime::SignalStop& stop) {
  cdds::Writer<ClockTopic> clock(p, cdds::kClockTopic);
  cdds::Reader<CommandTopic> commands(p, cdds::kCommandTopic, &w);
  const int n = static_cast<int>(ids.size());
  // Every agent both reads ticks and answers them (a tool reading ticks as well does not
  // count as an agent).
  const auto discovery_until = std::chrono::steady_clock::now() + 10s;
  while (clock.matched() < n || commands.matched() < n) {
    const auto seen = w.generation();
    if (std::chrono::steady_clock::now() > discovery_until) {
      say("FAULT discovery clock_matched=" + std::to_string(clock.matched()) +
          " commands_matched=" + std::to_string(commands.matched()));
      return 3;
    }
    clock.wait_matched(n, 100ms, w);
    w.wait_for(seen, 50ms);
  }
  say("READY");
  coflow::runtime::LockstepBarrier barrier(ids);
  msg::ActuatorCommand cmd;
  msg::Clock tick;
  // Reports who did not answer step k, tells the others the run is over, returns 4.
  auto peer_lost = [&](const char* via, std::uint64_t k) {
    std::ostringstream s;
    s << "PEER_LOST via=" << via << " step=" << k << " t_ns=" << mono_ns() << " missing=";
    for (auto id : barrier.missing()) s << id << ' ';
    say(s.str());
    tick.finished(true);
    clock.write(tick);
    clock.wait_acked(2s);
    return 4;
  };
  tick.lockstep(true);
  tick.dt_s(0.005);
  using Clock = std::chrono::steady_clock;
  Clock::time_point lost_since{};
  for (std::uint64_t k = 0; !stop.stop_requested(); ++k) {
    barrier.begin(k);
    tick.step(k);
    tick.sample_time_ns(k * 5000000ULL);
    clock.write(tick);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    auto resend_at = std::chrono::steady_clock::now() + 100ms;
    while (!barrier.complete()) {
      const auto seen = w.generation();
      while (commands.take(cmd)) barrier.arrive(cmd.agent_id(), cmd.step());
      if (barrier.complete()) break;
      // A peer whose liveliness is gone will not answer: report it once the loss has
      // lasted three 50 ms leases (a live process starved on a loaded machine comes back
      // within that; a killed one does not). Reader::alive_writers counts a writer heard
      // since the last loss, whatever Fast DDS's count says.
      if (commands.alive_writers() < n && commands.stats().liveliness_lost > 0) {
        if (lost_since == Clock::time_point{}) lost_since = Clock::now();
        if (Clock::now() - lost_since >= 150ms) return peer_lost("liveliness", k);
      } else {
        lost_since = {};
      }
      // A tick written before a reader finished matching on its side is lost to it
      // (volatile readers start after it): say the tick again, as coflow_sim does.
      if (std::chrono::steady_clock::now() >= resend_at) {
        clock.write(tick);
        resend_at = std::chrono::steady_clock::now() + 100ms;
      }
      const auto wake = lost_since == Clock::time_point{} ? std::min(until, resend_at)
                                                          : std::min({until, resend_at, lost_since + 150ms});
      if (!w.wait_until(seen, wake) && std::chrono::steady_clock::now() >= until) {
        return peer_lost("timeout", k);
      }
    }
    if (k + 1 == ticks) say("LOCKSTEP_DONE ticks=" + std::to_string(ticks));
  }
  tick.finished(true);
  clock.write(tick);
  clock.wait_acked(2s);
  return 0;
}

int run_agent(cdds::Participant& p, cdds::Waiter& w, std::uint32_t id,
              coflow::runtime::SignalStop& stop) {
  cdds::Reader<ClockTopic> clock(p, cdds::kClockTopic, &w);
  cdds::Writer<CommandTopic> commands(p, cdds::kCommandTopic);
  msg::Clock tick;
  msg::ActuatorCommand cmd;
  cmd.agent_id(id);
  cmd.rotor_count(4);
  std::uint64_t answered = 0;
  std::uint64_t out_of_order = 0;
  std::int64_t last = -1;
  say("READY agent=" + std::to_string(id));
  while (!stop.stop_requested()) {
    const auto seen = w.generation();
    bool took = false;
    while (clock.take(tick)) {
      took = true;
      if (tick.finished()) {
        say("AGENT_DONE agent=" + std::to_string(id) + " answered=" + std::to_string(answered) +
            " out_of_order=" + std::to_string(out_of_order) + " t_ns=" + std::to_string(mono_ns()));
        return 0;
      }
      if (static_cast<std::int64_t>(tick.step()) <= last) {
        commands.write(cmd);  // a repeated tick: our answer was lost, say it again
        continue;
      }
      if (static_cast<std::int64_t>(tick.step()) != last + 1) ++out_of_order;
      last = static_cast<std::int64_t>(tick.step());
      cmd.step(tick.step());
      cmd.sample_time_ns(tick.sample_time_ns());
      cmd.rotor_speed_rad_s()[0] = static_cast<double>(tick.step());
      commands.write(cmd);
      ++answered;
    }
    // Waiting for a tick is not being dead: assert liveliness well within the 50 ms lease
    // (a tick lost to a reader still matching is only repeated after 100 ms).
    if (!took) commands.assert_liveliness();
    w.wait_for(seen, 10ms);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cdds::Waiter waiter;
  coflow::runtime::SignalStop stop([&] { waiter.notify(); });
  CLI::App app{"coflow lockstep test node"};
  std::string role;
  std::vector<std::uint32_t> ids;
  std::uint32_t id = 0;
  std::uint64_t ticks = 100;
  int timeout_ms = 2000;
  cdds::ParticipantOptions options;
  app.add_option("--role", role)->required()->check(CLI::IsMember({"clock", "agent"}));
  app.add_option("--ids", ids)->delimiter(',');
  app.add_option("--id", id);
  app.add_option("--ticks", ticks);
  app.add_option("--timeout-ms", timeout_ms);
  app.add_option("--domain", options.domain_id)->check(CLI::Range(0, 232));
  app.add_option("--topic-prefix", options.topic_prefix);
  CLI11_PARSE(app, argc, argv);
  try {
    coflow::runtime::init_logging({"lockstep_" + role, "", "warn"});
    cdds::Participant p(options);
    const int rc = role == "clock" ? run_clock(p, waiter, ids, ticks, timeout_ms, stop)
                                   : run_agent(p, waiter, id, stop);
    coflow::runtime::flush_logging();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
