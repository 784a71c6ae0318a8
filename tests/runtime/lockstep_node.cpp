// A small process for the multi-process lockstep test, built from the classes the
// simulator and the agents ship with (node::TickSource, node::follow_ticks), so that the
// test exercises their protocol, time-outs and peer-loss detection:
//   --role clock --ids 1,2 --ticks N   publishes ticks, waits for every id's answer
//   --role agent --id I                answers every tick, checks they arrive in order
// Readiness and results are printed as single lines the test waits for.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "coflow/node/context.hpp"
#include "coflow/node/tick_source.hpp"
#include "coflow/node/ticks.hpp"

namespace {

namespace node = coflow::node;
namespace cdds = coflow::dds;
namespace msg = coflow::msg;

void say(const std::string& line) {
  std::cout << line << std::endl;  // flushed: the test reads it through a pipe
}

std::int64_t mono_ns() { return coflow::runtime::WallClock().now_ns(); }

int run_clock(node::NodeContext& ctx, const std::vector<std::uint32_t>& ids, std::uint64_t ticks) {
  node::SourceSettings s;
  s.ids = ids;
  s.timeout_s = ctx.run().lockstep_timeout_s;
  s.peer_loss_s = ctx.run().peer_loss_s;
  s.discovery_timeout_s = 10.0;
  node::TickSource source(ctx, s);
  const int n = static_cast<int>(ids.size());
  // Every agent both reads ticks and answers them.
  if (!source.wait_discovery(
          n, [] { return true; }, [] { return std::string(); })) {
    say("FAULT discovery clock_readers=" + std::to_string(source.clock_readers()));
    return 3;
  }
  say("READY");
  msg::Clock tick;
  tick.lockstep(true);
  tick.dt_s(0.005);
  for (std::uint64_t k = 0; !ctx.stop_requested(); ++k) {
    tick.step(k);
    tick.sample_time_ns(k * 5000000ULL);
    source.publish(tick);
    const node::Collected c = source.collect(k, [](const msg::ActuatorCommand&) {});
    if (c == node::Collected::kStopped) break;
    if (c != node::Collected::kComplete) {
      std::ostringstream line;
      line << "PEER_LOST via=" << (c == node::Collected::kPeerLost ? "liveliness" : "timeout")
           << " step=" << k << " t_ns=" << mono_ns() << " missing=" << source.missing();
      say(line.str());
      source.finish(k, k * 5000000ULL);
      return 4;
    }
    if (k + 1 == ticks) say("LOCKSTEP_DONE ticks=" + std::to_string(ticks));
  }
  source.finish(0, 0);
  return 0;
}

// Answers every tick at once; counts ticks that skipped one.
class EchoAgent final : public node::TickSteps {
 public:
  EchoAgent(node::NodeContext& ctx, std::uint32_t id)
      : commands_(ctx.participant(), cdds::kCommandTopic.of(static_cast<int>(id))) {
    cmd_.agent_id(id);
    cmd_.rotor_count(4);
  }
  void take_inputs(std::int64_t) override {}
  bool inputs_complete(const node::Tick&) const override { return true; }
  std::string missing_inputs(const node::Tick&) const override { return "nothing"; }
  bool answer(const node::Tick& t) override {
    if (static_cast<std::int64_t>(t.step) != last_ + 1) ++out_of_order_;
    last_ = static_cast<std::int64_t>(t.step);
    cmd_.step(t.step);
    cmd_.sample_time_ns(static_cast<std::uint64_t>(t.now_ns));
    cmd_.rotor_speed_rad_s()[0] = static_cast<double>(t.step);
    commands_.write(cmd_);
    return true;
  }
  void keep_alive() override { commands_.assert_liveliness(); }
  std::uint64_t out_of_order() const { return out_of_order_; }

 private:
  cdds::Writer<decltype(cdds::kCommandTopic)> commands_;
  msg::ActuatorCommand cmd_;
  std::int64_t last_{-1};
  std::uint64_t out_of_order_{0};
};

int run_agent(node::NodeContext& ctx, std::uint32_t id) {
  EchoAgent agent(ctx, id);
  say("READY agent=" + std::to_string(id));
  const node::FollowStats st = node::follow_ticks(ctx, agent);
  say("AGENT_DONE agent=" + std::to_string(id) + " answered=" + std::to_string(st.answered) +
      " out_of_order=" + std::to_string(agent.out_of_order()) + " end=" + st.end +
      " t_ns=" + std::to_string(mono_ns()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coflow lockstep test node"};
  std::string role;
  std::vector<std::uint32_t> ids;
  std::uint32_t id = 0;
  std::uint64_t ticks = 100;
  int timeout_ms = 2000;
  double peer_loss_s = 0.15;
  node::CommonOptions options;
  app.add_option("--role", role)->required()->check(CLI::IsMember({"clock", "agent"}));
  app.add_option("--ids", ids)->delimiter(',');
  app.add_option("--id", id);
  app.add_option("--ticks", ticks);
  app.add_option("--timeout-ms", timeout_ms);
  app.add_option("--peer-loss-s", peer_loss_s);
  app.add_option("--domain", options.dds.domain_id)->check(CLI::Range(0, 232));
  app.add_option("--topic-prefix", options.dds.topic_prefix);
  CLI11_PARSE(app, argc, argv);
  options.log_level = "warn";
  options.id = static_cast<int>(id);
  coflow::scenario::Scenario sc;
  sc.team.agents = role == "clock" ? static_cast<int>(ids.size()) : 2;
  node::RunSettings run;
  run.lockstep_timeout_s = 1e-3 * timeout_ms;
  run.peer_loss_s = peer_loss_s;
  try {
    auto ctx = node::NodeContext::make("lockstep_" + role, options, sc, run);
    const int rc = role == "clock" ? run_clock(*ctx, ids, ticks) : run_agent(*ctx, id);
    coflow::runtime::flush_logging();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
