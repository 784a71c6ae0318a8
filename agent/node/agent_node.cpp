// coflow_agent: formation with the peers, IK, control and mixing for one manipulator,
// under the failsafe supervisor.
//
// Lockstep: tick k is answered from exactly the inputs of tick k (the setpoint and the
// onboard state of k, the peers' states of k-1), whatever order DDS delivered them in;
// input ages are in sim time, so a fault is as repeatable as the rest.
// Wall clock: the agent runs its own loop at the control rate on CLOCK_MONOTONIC, phase-
// locked to its motion-capture pose: a new pose is acted on at once (this is the latency
// that matters on hardware), and the period elapses from there. The simulator's clock
// topic is read only for the end of a run; on hardware there is none.
#include "agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "adapter.hpp"
#include "coflow/agent/failsafe.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/stats.hpp"

namespace coflow::agent {

namespace {
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

FailsafeParams load_failsafe(const config::Node& root) {
  const config::Node f = root.optional_child("failsafe");
  f.reject_unknown({"setpoint_timeout_s", "mocap_timeout_s", "peer_timeout_s", "land_after_s",
                    "resume_after_s", "resume_max_jump_m", "brake_decel_mps2", "land_speed_mps",
                    "land_accel_mps2", "land_altitude_m"});
  FailsafeParams p;
  p.setpoint_timeout_s = f.optional_double("setpoint_timeout_s", p.setpoint_timeout_s, 0.005, 10.0);
  p.mocap_timeout_s = f.optional_double("mocap_timeout_s", p.mocap_timeout_s, 0.005, 10.0);
  p.peer_timeout_s = f.optional_double("peer_timeout_s", p.peer_timeout_s, 0.005, 10.0);
  p.land_after_s = f.optional_double("land_after_s", p.land_after_s, 0.01, 600.0);
  p.resume_after_s = f.optional_double("resume_after_s", p.resume_after_s, 0.0, 60.0);
  p.resume_max_jump_m = f.optional_double("resume_max_jump_m", p.resume_max_jump_m, 1e-4, 10.0);
  p.brake_decel_mps2 = f.optional_double("brake_decel_mps2", p.brake_decel_mps2, 0.01, 20.0);
  p.land_speed_mps = f.optional_double("land_speed_mps", p.land_speed_mps, 0.01, 5.0);
  p.land_accel_mps2 = f.optional_double("land_accel_mps2", p.land_accel_mps2, 0.01, 20.0);
  p.land_altitude_m = f.optional_double("land_altitude_m", p.land_altitude_m, -100.0, 1000.0);
  return p;
}

}  // namespace

int run_agent_node(node::NodeContext& ctx) {
  const scenario::Scenario& sc = ctx.scenario();
  const int id = ctx.options().id;
  const int n = sc.team.agents;
  FailsafeParams fp;
  try {
    fp = load_failsafe(ctx.config_root());
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  if (const char* bad = validate(fp)) {
    spdlog::error("failsafe config: {} is out of range", bad);
    return 2;
  }
  // Lockstep has no pose stream to watch: the onboard state of tick k is the position.
  fp.monitor_mocap = !ctx.lockstep();
  Failsafe failsafe(fp, n, id - 1);
  const AgentConfig cfg = make_agent_config(sc, id - 1);
  AgentCore core(cfg);
  const int arm_dof = sc.manipulator.arm_dof;

  dds::Participant& p = ctx.participant();
  dds::Waiter& w = ctx.waiter();
  dds::Reader<decltype(dds::kClockTopic)> clock_r(p, dds::kClockTopic, &w);
  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r(p, dds::kSetpointTopic, &w);
  dds::Reader<decltype(dds::kOnboardTopic)> onboard_r(p, dds::kOnboardTopic, &w);
  // Lockstep does not watch the pose stream (the onboard state of tick k is the
  // position): no reader, no deliveries to wake this process.
  std::unique_ptr<dds::Reader<decltype(dds::kMocapPoseTopic)>> mocap_r;
  if (!ctx.lockstep()) mocap_r = std::make_unique<dds::Reader<decltype(dds::kMocapPoseTopic)>>(p, dds::kMocapPoseTopic, &w);
  // Depth 4 per peer: a fast peer's answer to tick k must not push out its k-1.
  dds::QosTiming peers_qos;
  peers_qos.history_depth = 4;
  dds::Reader<decltype(dds::kAgentStateTopic)> peers_r(p, dds::kAgentStateTopic, &w, peers_qos);
  // A person's commands (coflow mission ...): hold, go, land, abort.
  dds::Reader<decltype(dds::kMissionTopic)> mission_r(p, dds::kMissionTopic, &w);
  dds::Writer<decltype(dds::kAgentStateTopic)> state_w(p, dds::kAgentStateTopic);
  dds::Writer<decltype(dds::kCommandTopic)> command_w(p, dds::kCommandTopic);

  runtime::WallClock wall;
  const bool lockstep = ctx.lockstep();
  msg::Clock tick;
  msg::CentroidSetpoint sp_msg;
  msg::OnboardState onboard_msg;
  msg::AgentState peer_msg;
  msg::MocapPose pose_msg, own_pose;
  bool have_sp = false, have_onboard = false, have_pose = false, new_pose = false;
  std::array<std::int64_t, kMaxAgents> peer_step{};
  peer_step.fill(-1);
  std::array<std::array<Eigen::Vector3d, 2>, kMaxAgents> peer_target{};
  std::array<std::array<std::int64_t, 2>, kMaxAgents> peer_slot_step{};
  for (auto& s : peer_slot_step) s.fill(-1);
  std::array<std::array<FlightMode, 2>, kMaxAgents> peer_slot_mode{};
  std::array<FlightMode, kMaxAgents> peer_mode_now{};
  std::array<std::int64_t, kMaxAgents> peer_heard_now{};
  peer_heard_now.fill(-1);
  AgentInput in;
  FailsafeInputs fin;
  std::uint64_t dropped_other_ids = 0, input_timeouts = 0, saturated_ticks = 0, ticks = 0;
  std::uint64_t pose_cycles = 0, timer_cycles = 0, overruns = 0;
  double dt_s = 1.0 / ctx.run().control_rate_hz;
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / ctx.run().control_rate_hz));
  std::vector<double> pose_to_command_s;
  pose_to_command_s.reserve(1u << 16);
  nlohmann::json events = nlohmann::json::array();

  // Drains the readers; `now_ns` stamps what arrived (sim time in lockstep).
  auto take_inputs = [&](std::int64_t now_ns) {
    if (setpoint_r.take_latest(sp_msg)) {
      have_sp = true;
      fin.setpoint_heard_ns = now_ns;
    }
    msg::Mission mission;
    while (mission_r.take(mission)) {
      adapter::apply_mission(mission, fin.operator_hold, fin.operator_land);
      spdlog::warn("MISSION agent={} seq={} command={}", id, mission.sequence_number(),
                   static_cast<int>(mission.command()));
    }
    msg::OnboardState o;
    while (onboard_r.take(o)) {
      if (o.agent_id() == static_cast<std::uint32_t>(id)) {
        onboard_msg = o;
        have_onboard = true;
      }
    }
    while (mocap_r && mocap_r->take(pose_msg)) {
      if (pose_msg.body_id() != static_cast<std::uint32_t>(id) || !pose_msg.valid()) continue;
      own_pose = pose_msg;
      have_pose = new_pose = true;
      fin.mocap_heard_ns = now_ns;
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
      peer_slot_mode[idx][slot] = adapter::mode_of(peer_msg.health());
      if (static_cast<std::int64_t>(peer_msg.step()) > peer_step[idx]) {
        peer_step[idx] = static_cast<std::int64_t>(peer_msg.step());
        peer_mode_now[idx] = adapter::mode_of(peer_msg.health());
      }
      peer_heard_now[idx] = now_ns;
    }
  };
  // Lockstep: are the inputs of tick k all here?
  auto inputs_of = [&](std::uint64_t k) {
    if (!have_onboard || onboard_msg.step() < k) return false;
    if (!have_sp || sp_msg.step() < k) return false;
    // Exactly each peer's state of k-1 (a faster peer's k does not stand in for it).
    for (int i = 1; i <= n; ++i) {
      if (i == id || k == 0) continue;
      if (peer_slot_step[static_cast<std::size_t>(i - 1)][(k + 1) % 2] != static_cast<std::int64_t>(k) - 1) return false;
    }
    return true;
  };

  std::uint32_t logged_faults = 0;
  constexpr std::int64_t kFaultLogInterval_ns = 100'000'000;
  std::int64_t faults_logged_ns = -kFaultLogInterval_ns;
  std::uint64_t liveliness_overrides = 0;  // cycles a fresh sample outvoted a liveliness count
  int overridden_run = 0;
  msg::AgentState last_state, prev_state;  // our states of the last two answered ticks
  msg::ActuatorCommand last_command;
  // One control cycle at `now_ns` (the run's clock), answering `step`.
  auto cycle = [&](std::int64_t now_ns, std::uint64_t step, std::uint64_t t_ns) {
    fin.now_ns = now_ns;
    fin.setpoint = adapter::from_msg(sp_msg);
    // Liveliness on the wall clock only: a lockstep process may legitimately wait for a
    // tick longer than a lease, and its inputs of tick k are waited for anyway.
    // Reader::alive_writers: liveliness, or samples since its last report of a loss; a
    // writer gone is also caught by its samples' age.
    fin.setpoint_alive = lockstep || setpoint_r.alive_writers() > 0;
    const bool peers_alive = lockstep || peers_r.alive_writers() >= n;  // ours included
    const bool overridden = !lockstep && (setpoint_r.liveliness_outvoted() || peers_r.liveliness_outvoted());
    for (int i = 0; i < n; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      fin.peer_alive[idx] = peers_alive;
      if (!lockstep) fin.peer_mode[idx] = peer_mode_now[idx];
      if (lockstep) {
        // Tick k sees a peer exactly as its state of k-1 says (never a faster peer's k).
        const auto slot = static_cast<std::size_t>((step + 1) % 2);
        const bool here = step > 0 && peer_slot_step[idx][slot] == static_cast<std::int64_t>(step) - 1;
        if (here) {
          fin.peer_heard_ns[idx] = now_ns;
          fin.peer_mode[idx] = peer_slot_mode[idx][slot];
        }
      } else {
        fin.peer_heard_ns[idx] = peer_heard_now[idx];
      }
    }
    // Ten cycles in a row is no callback still in flight: the count is stuck.
    overridden_run = overridden ? overridden_run + 1 : 0;
    if (overridden) ++liveliness_overrides;
    if (overridden_run == 10) {
      spdlog::warn("a liveliness count says a writer is gone while its samples keep coming: trusting the samples");
    }
    const FailsafeOutput& fs = failsafe.step(fin, dt_s);
    if (fs.changed) {
      char names[96];
      fault_names(fs.faults, names, sizeof names);
      spdlog::warn("FAILSAFE agent={} mode={} faults={} t_ns={} step={}", id, to_string(fs.mode), names, now_ns,
                   step);
      events.push_back({{"t_ns", now_ns}, {"step", step}, {"mode", to_string(fs.mode)}, {"faults", names}});
      logged_faults = fs.faults;
      faults_logged_ns = now_ns;
    } else if (fs.faults != logged_faults && now_ns - faults_logged_ns >= kFaultLogInterval_ns) {
      // Same mode, other causes (say, holding at start-up for a peer, then for the
      // leader): an operator asking why the team will not go reads it here. At most one
      // line per interval, with the set as it is then, so a flickering input cannot
      // flood the log.
      char names[96];
      fault_names(fs.faults, names, sizeof names);
      spdlog::info("agent {} still {}, faults now {} t_ns={} step={}", id, to_string(fs.mode), names, now_ns, step);
      logged_faults = fs.faults;
      faults_logged_ns = now_ns;
    }
    if (!have_onboard || !fs.have_setpoint) return false;  // nothing to control from yet
    // Peers: lockstep uses each peer's state of tick k-1; wall uses the newest fresh one.
    for (int i = 1; i <= n; ++i) {
      const auto idx = static_cast<std::size_t>(i - 1);
      in.peer_valid[idx] = false;
      if (i == id) continue;
      const std::int64_t want = lockstep ? static_cast<std::int64_t>(step) - 1 : peer_step[idx];
      const bool fresh = lockstep || (peer_heard_now[idx] >= 0 &&
                                      now_ns - peer_heard_now[idx] <= static_cast<std::int64_t>(fp.peer_timeout_s * 1e9));
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (fresh && want >= 0 && peer_slot_step[idx][slot] == want) {
          in.peer_target_m[idx] = peer_target[idx][slot];
          in.peer_valid[idx] = true;
        }
      }
    }
    in.state = adapter::from_msg(onboard_msg, arm_dof);
    const bool pose_fresh = !lockstep && have_pose &&
                            now_ns - fin.mocap_heard_ns <= static_cast<std::int64_t>(fp.mocap_timeout_s * 1e9);
    // On the wall clock the pose is the position; the onboard estimate stands in for it
    // only while the pose is stale (and the failsafe is holding or landing).
    if (pose_fresh) {
      in.state.position_m = adapter::position_of(own_pose);
    }
    in.setpoint = fs.setpoint;
    if (ticks == 0) core.reset(in.state);
    const ActuatorCommand c = core.step(in, dt_s);
    if (c.saturation_flags != 0) ++saturated_ticks;
    const std::uint8_t health = adapter::health_of(fs.mode);
    prev_state = last_state;
    last_state = adapter::state_msg(c, in.state, static_cast<std::uint32_t>(id), step, t_ns, health);
    last_command = adapter::to_msg(c, static_cast<std::uint32_t>(id), step, t_ns, health);
    last_command.source_pose_time_ns(pose_fresh ? own_pose.sample_time_ns() : 0);
    state_w.write(last_state);
    command_w.write(last_command);
    ++ticks;
    return true;
  };

  bool finished = false;
  if (lockstep) {
    std::int64_t last_answered = -1;
    while (!finished && !ctx.stop_requested()) {
      const auto seen = w.generation();
      if (!clock_r.take(tick)) {
        w.wait_for(seen, 200ms);
        continue;
      }
      if (tick.finished()) break;
      if (static_cast<std::int64_t>(tick.step()) <= last_answered) {
        // A repeated tick: the simulator or a peer lost our answer; say it again. A peer
        // still on this tick needs our state of the tick before, and the writer keeps only
        // the last two samples, so repeat both in order (repeating only the newest would
        // push out the very sample the peer is missing).
        if (ticks > 1) state_w.write(prev_state);
        state_w.write(last_state);
        command_w.write(last_command);
        continue;
      }
      dt_s = tick.dt_s() > 0.0 ? tick.dt_s() : dt_s;
      const auto now_ns = static_cast<std::int64_t>(tick.sample_time_ns());
      const auto until = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(ctx.run().lockstep_timeout_s));
      take_inputs(now_ns);
      auto resend_at = SteadyClock::now() + 100ms;
      while (!inputs_of(tick.step()) && !ctx.stop_requested()) {
        const auto s2 = w.generation();
        take_inputs(now_ns);
        if (inputs_of(tick.step())) break;
        // Our state of k-1 is an input of the leader's and the peers' tick k: one written
        // while their reader was still matching is lost to it, so say it again.
        if (SteadyClock::now() >= resend_at) {
          if (ticks > 0) state_w.write(last_state);
          resend_at = SteadyClock::now() + 100ms;
        }
        if (!w.wait_until(s2, std::min(until, resend_at)) && SteadyClock::now() >= until) {
          ++input_timeouts;
          spdlog::warn("tick {}: inputs incomplete after {} s (onboard {}, setpoint {})", tick.step(),
                       ctx.run().lockstep_timeout_s, have_onboard ? onboard_msg.step() : 0,
                       have_sp ? sp_msg.step() : 0);
          break;
        }
      }
      if (cycle(now_ns, tick.step(), tick.sample_time_ns())) last_answered = static_cast<std::int64_t>(tick.step());
    }
  } else {
    std::int64_t next_ns = wall.now_ns();
    std::uint64_t step = 0;
    while (!finished && !ctx.stop_requested()) {
      const auto seen = w.generation();
      while (clock_r.take(tick)) finished = finished || tick.finished();
      if (finished) break;
      std::int64_t now_ns = wall.now_ns();
      take_inputs(now_ns);
      const bool pose_due = new_pose;
      if (pose_due || now_ns >= next_ns) {
        if (!pose_due && now_ns >= next_ns + period_ns) ++overruns;
        new_pose = false;
        if (cycle(now_ns, step, static_cast<std::uint64_t>(now_ns))) {
          ++step;
          if (pose_due && last_command.source_pose_time_ns() != 0) {
            pose_to_command_s.push_back(1e-9 * static_cast<double>(wall.now_ns() - static_cast<std::int64_t>(last_command.source_pose_time_ns())));
          }
        }
        pose_due ? ++pose_cycles : ++timer_cycles;
        // Phase-locked to the pose: the period runs from the cycle a pose started.
        next_ns = pose_due ? now_ns + period_ns : std::max(next_ns + period_ns, now_ns + period_ns / 2);
        continue;
      }
      w.wait_until(seen, SteadyClock::time_point(std::chrono::nanoseconds(next_ns)));
    }
  }

  nlohmann::json j;
  j["id"] = id;
  j["clock"] = lockstep ? "lockstep" : "wall";
  j["ticks"] = ticks;
  j["input_timeouts"] = input_timeouts;
  j["saturated_ticks"] = saturated_ticks;
  j["dropped_unknown_peer_ids"] = dropped_other_ids;
  j["deadline_misses"] = setpoint_r.stats().deadline_missed.load() + onboard_r.stats().deadline_missed.load();
  j["dropped_invalid"] = setpoint_r.stats().dropped_invalid.load() + onboard_r.stats().dropped_invalid.load() +
                         peers_r.stats().dropped_invalid.load() + (mocap_r ? mocap_r->stats().dropped_invalid.load() : 0);
  j["liveliness_overrides"] = liveliness_overrides;
  j["final_mode"] = to_string(failsafe.output().mode);
  {
    char names[96];
    j["final_faults"] = fault_names(failsafe.output().faults, names, sizeof names);
  }
  j["failsafe_events"] = events;
  if (!lockstep) {
    j["loop"] = {{"pose_cycles", pose_cycles}, {"timer_cycles", timer_cycles}, {"overruns", overruns}};
    j["pose_to_command_s"] = {{"count", pose_to_command_s.size()},
                              {"p50", runtime::percentile(pose_to_command_s, 0.50)},
                              {"p99", runtime::percentile(pose_to_command_s, 0.99)},
                              {"max", runtime::percentile(pose_to_command_s, 1.0)}};
  }
  node::write_text_file(ctx.out_path(ctx.name() + "_summary.json"), j.dump(2));
  spdlog::info("agent {} done after {} ticks ({})", id, ticks, to_string(failsafe.output().mode));
  return 0;
}

}  // namespace coflow::agent
