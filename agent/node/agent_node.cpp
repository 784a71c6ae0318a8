// coflow_agent: formation with the peers, IK, control and mixing for one manipulator.
// Lockstep: tick k is answered from exactly the inputs of tick k (the setpoint and the
// onboard state of k, the peers' states of k-1), whatever order DDS delivered them in.
#include "agent_node.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "adapter.hpp"
#include "coflow/dds/endpoints.hpp"

namespace coflow::agent {

namespace {
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;
}  // namespace

int run_agent_node(node::NodeContext& ctx) {
  const scenario::Scenario& sc = ctx.scenario();
  const int id = ctx.options().id;
  const int n = sc.team.agents;
  const AgentConfig cfg = make_agent_config(sc, id - 1);
  AgentCore core(cfg);
  const int arm_dof = sc.manipulator.arm_dof;

  dds::Participant& p = ctx.participant();
  dds::Waiter& w = ctx.waiter();
  dds::Reader<decltype(dds::kClockTopic)> clock_r(p, dds::kClockTopic, &w);
  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r(p, dds::kSetpointTopic, &w);
  dds::Reader<decltype(dds::kOnboardTopic)> onboard_r(p, dds::kOnboardTopic, &w);
  // Depth 4 per peer: a fast peer's answer to tick k must not push out its k-1.
  dds::QosTiming peers_qos;
  peers_qos.history_depth = 4;
  dds::Reader<decltype(dds::kAgentStateTopic)> peers_r(p, dds::kAgentStateTopic, &w, peers_qos);
  dds::Writer<decltype(dds::kAgentStateTopic)> state_w(p, dds::kAgentStateTopic);
  dds::Writer<decltype(dds::kCommandTopic)> command_w(p, dds::kCommandTopic);

  msg::Clock tick;
  msg::CentroidSetpoint sp_msg;
  msg::OnboardState onboard_msg;
  msg::AgentState peer_msg;
  bool have_sp = false, have_onboard = false, started = false;
  std::array<std::int64_t, kMaxAgents> peer_step{};
  peer_step.fill(-1);
  std::array<std::array<Eigen::Vector3d, 2>, kMaxAgents> peer_target{};
  std::array<std::array<std::int64_t, 2>, kMaxAgents> peer_slot_step{};
  for (auto& s : peer_slot_step) s.fill(-1);
  AgentInput in;
  std::uint64_t dropped_other_ids = 0, input_timeouts = 0, saturated_ticks = 0, ticks = 0;
  double dt_s = 1.0 / ctx.run().control_rate_hz;

  auto take_inputs = [&] {
    if (setpoint_r.take_latest(sp_msg)) have_sp = true;
    msg::OnboardState o;
    while (onboard_r.take(o)) {
      if (o.agent_id() == static_cast<std::uint32_t>(id)) {
        onboard_msg = o;
        have_onboard = true;
      }
    }
    while (peers_r.take(peer_msg)) {
      const auto pid = peer_msg.agent_id();
      if (pid < 1 || static_cast<int>(pid) > n) {
        ++dropped_other_ids;  // an id outside the team: never reaches the core
        continue;
      }
      if (static_cast<int>(pid) == id) continue;
      const auto idx = static_cast<std::size_t>(pid - 1);
      // Kept by step parity: at tick k a fast peer may already have answered k, but
      // tick k must use its state of k-1 (lockstep determinism).
      const auto slot = static_cast<std::size_t>(peer_msg.step() % 2);
      peer_target[idx][slot] = adapter::target_of(peer_msg);
      peer_slot_step[idx][slot] = static_cast<std::int64_t>(peer_msg.step());
      peer_step[idx] = std::max(peer_step[idx], static_cast<std::int64_t>(peer_msg.step()));
    }
  };
  // Lockstep: are the inputs of tick k all here?
  auto inputs_of = [&](std::uint64_t k) {
    if (!have_onboard || onboard_msg.step() < k) return false;
    if (!have_sp || sp_msg.step() < k) return false;
    for (int i = 1; i <= n; ++i) {
      if (i == id || k == 0) continue;
      if (peer_step[static_cast<std::size_t>(i - 1)] < static_cast<std::int64_t>(k) - 1) return false;
    }
    return true;
  };

  std::int64_t last_answered = -1;
  msg::AgentState last_state;
  msg::ActuatorCommand last_command;
  bool finished = false;
  while (!finished && !ctx.stop_requested()) {
    const auto seen = w.generation();
    if (!clock_r.take(tick)) {
      w.wait_for(seen, 200ms);
      continue;
    }
    if (tick.finished()) break;
    if (static_cast<std::int64_t>(tick.step()) <= last_answered) {
      // A repeated tick: the simulator or a peer lost our answer; say it again.
      state_w.write(last_state);
      command_w.write(last_command);
      continue;
    }
    dt_s = tick.dt_s() > 0.0 ? tick.dt_s() : dt_s;
    const auto until = SteadyClock::now() + std::chrono::duration<double>(ctx.run().lockstep_timeout_s);
    take_inputs();
    while (ctx.lockstep() && !inputs_of(tick.step()) && !ctx.stop_requested()) {
      const auto s2 = w.generation();
      take_inputs();
      if (inputs_of(tick.step())) break;
      if (!w.wait_until(s2, until) && SteadyClock::now() >= until) {
        ++input_timeouts;
        spdlog::warn("tick {}: inputs incomplete after {} s (onboard {}, setpoint {})", tick.step(),
                     ctx.run().lockstep_timeout_s, have_onboard ? onboard_msg.step() : 0,
                     have_sp ? sp_msg.step() : 0);
        break;
      }
    }
    if (!have_onboard || !have_sp) continue;  // nothing to control from yet
    // Peers: lockstep uses each peer's state of tick k-1; wall uses the newest.
    for (int i = 1; i <= n; ++i) {
      const auto idx = static_cast<std::size_t>(i - 1);
      in.peer_valid[idx] = false;
      if (i == id) continue;
      const std::int64_t want = ctx.lockstep() ? static_cast<std::int64_t>(tick.step()) - 1 : peer_step[idx];
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (want >= 0 && peer_slot_step[idx][slot] == want) {
          in.peer_target_m[idx] = peer_target[idx][slot];
          in.peer_valid[idx] = true;
        }
      }
    }
    in.state = adapter::from_msg(onboard_msg, arm_dof);
    in.setpoint = adapter::from_msg(sp_msg);
    if (!started) {
      core.reset(in.state);
      started = true;
    }
    const ActuatorCommand c = core.step(in, dt_s);
    if (c.saturation_flags != 0) ++saturated_ticks;
    const std::uint8_t health = msg::HEALTH_OK;
    last_state = adapter::state_msg(c, in.state, static_cast<std::uint32_t>(id), tick.step(),
                                    tick.sample_time_ns(), health);
    last_command = adapter::to_msg(c, static_cast<std::uint32_t>(id), tick.step(),
                                   tick.sample_time_ns(), health);
    state_w.write(last_state);
    command_w.write(last_command);
    last_answered = static_cast<std::int64_t>(tick.step());
    ++ticks;
  }
  nlohmann::json j;
  j["id"] = id;
  j["ticks"] = ticks;
  j["input_timeouts"] = input_timeouts;
  j["saturated_ticks"] = saturated_ticks;
  j["dropped_unknown_peer_ids"] = dropped_other_ids;
  j["deadline_misses"] = setpoint_r.stats().deadline_missed.load() + onboard_r.stats().deadline_missed.load();
  j["dropped_invalid"] = setpoint_r.stats().dropped_invalid.load() +
                         onboard_r.stats().dropped_invalid.load() + peers_r.stats().dropped_invalid.load();
  node::write_text_file(ctx.out_path(ctx.name() + "_summary.json"), j.dump(2));
  spdlog::info("agent {} done after {} ticks", id, ticks);
  return 0;
}

}  // namespace coflow::agent
