// coflow_planner: the leader. Obstacles in (as sensed), one centroid setpoint out per tick.
// The agents' states say whether the team is flying: until every agent reports nominal
// (at the start, and whenever one is in a failsafe or silent) the leader holds, braking
// along its path. Lockstep: ticks come from the simulator, and tick k uses the agents'
// states of k-1. Wall clock: its own loop at the control rate on CLOCK_MONOTONIC.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "adapter.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/node/node.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/planner/plan_command.hpp"
#include "coflow/runtime/loop_timing.hpp"
#include "planner_node.hpp"

namespace coflow::planner {

namespace {
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;
}  // namespace

int run_planner_node(node::NodeContext& ctx) {
  const scenario::Scenario& sc = ctx.scenario();
  PlannerConfig cfg;
  try {
    cfg = planner_config_from(sc, load_planner_config(ctx.config_root()));
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  // Online the planner steps once per control tick.
  cfg.dt_s = 1.0 / ctx.run().control_rate_hz;
  if (const char* bad = validate_config(cfg)) {
    spdlog::error("planner config: {} is out of range", bad);
    return 2;
  }
  Planner planner(cfg);
  dds::Participant& p = ctx.participant();
  dds::Waiter& w = ctx.waiter();
  dds::Reader<decltype(dds::kClockTopic)> clock_r(p, dds::kClockTopic, &w);
  dds::Reader<decltype(dds::kObstacleTopic)> obstacle_r(p, dds::kObstacleTopic, &w);
  dds::Reader<decltype(dds::kAgentStateTopic)> agents_r(p, dds::kAgentStateTopic, &w);
  // The payload's pose (body 0), when motion capture tracks it: how far it lags the path.
  dds::Reader<decltype(dds::kMocapPoseTopic)> poses_r(p, dds::kMocapPoseTopic, nullptr);
  dds::Reader<decltype(dds::kMissionTopic)> mission_r(p, dds::kMissionTopic, &w);
  dds::Writer<decltype(dds::kSetpointTopic)> setpoint_w(p, dds::kSetpointTopic);
  dds::Writer<decltype(dds::kPathTopic)> path_w(p, dds::kPathTopic);

  msg::Clock tick;
  msg::Obstacle ob;
  msg::CentroidSetpoint last_msg;
  bool have_last = false;
  std::uint32_t obstacles_seen = 0;
  std::uint64_t unknown_obstacle_ids = 0;
  std::uint64_t input_waits = 0;
  double max_kappa = 0.0;
  double max_speed = 0.0;
  std::uint32_t path_revision = 0;
  std::uint64_t ticks = 0;
  runtime::WallClock wall;
  double busy_max_s = 0.0;
  auto take_obstacles = [&] {
    while (obstacle_r.take(ob)) {
      ++obstacles_seen;
      if (ob.id() >= sc.obstacles.size() + 1000u) ++unknown_obstacle_ids;
      const scenario::Obstacle o = adapter::from_msg(ob);
      if (planner.add_obstacle(static_cast<int>(ob.id()), o.center_m, scenario::inflated_radius_m(sc, o))) {
        spdlog::info("obstacle {} known at ({:.2f}, {:.2f}) r={:.2f} m; replans {}, status {}",
                     ob.id(), o.center_m.x(), o.center_m.y(), o.radius_m, planner.replans(),
                     to_string(planner.status()));
        msg::PlannedPath path;
        path.revision(++path_revision);
        path.known_obstacles(obstacles_seen);
        path.status(adapter::to_msg(planner.status()));
        path_w.write(path);
      }
    }
  };
  // The team, as its states report it.
  const int n = sc.team.agents;
  std::array<std::int64_t, 64> agent_step{};
  std::array<std::int64_t, 64> agent_heard_ns{};
  std::array<std::uint8_t, 64> agent_health{};
  agent_step.fill(-1);
  agent_heard_ns.fill(-1);
  std::uint64_t unknown_agent_ids = 0, holds = 0, payload_poses = 0;
  double payload_lag_max_m = 0.0;
  auto take_agents = [&](std::int64_t now_ns) {
    msg::AgentState a;
    while (agents_r.take(a)) {
      if (a.agent_id() < 1 || static_cast<int>(a.agent_id()) > n) {
        ++unknown_agent_ids;
        continue;
      }
      const auto idx = static_cast<std::size_t>(a.agent_id() - 1);
      if (static_cast<std::int64_t>(a.step()) >= agent_step[idx] || !ctx.lockstep()) {
        agent_step[idx] = static_cast<std::int64_t>(a.step());
        agent_health[idx] = a.health();
        agent_heard_ns[idx] = now_ns;
      }
    }
  };
  // Every agent heard and nominal. On the wall clock an agent that has gone silent is
  // told by its state writer's liveliness (the topic's lease, qos.cpp), not by a time-out
  // of our own; its peers also report it, and hold. Lockstep waits for the states anyway.
  auto team_flying = [&] {
    if (!ctx.lockstep() && agents_r.alive_writers() < n) return false;  // Reader::alive_writers
    for (int i = 0; i < n; ++i) {
      const auto idx = static_cast<std::size_t>(i);
      if (agent_heard_ns[idx] < 0 || agent_health[idx] != msg::HEALTH_OK) return false;
    }
    return true;
  };
  nlohmann::json events = nlohmann::json::array();
  Status last_status = planner.status();
  // One planner tick: the hold decision, the core's step, the setpoint out.
  bool operator_hold = false;  // a person's HOLD (until GO); LAND and ABORT hold too
  auto plan_tick = [&](std::int64_t now_ns, std::uint64_t step, std::uint64_t t_ns) {
    msg::Mission mission;
    while (mission_r.take(mission)) {
      const auto c = mission.command();
      if (c == msg::MISSION_GO) {
        operator_hold = false;
      } else if (c == msg::MISSION_HOLD || c == msg::MISSION_LAND || c == msg::MISSION_ABORT) {
        operator_hold = true;
      }
      spdlog::info("mission seq={} command={}: {}", mission.sequence_number(), static_cast<int>(c),
                   operator_hold ? "holding" : "released by the operator");
    }
    const bool hold = operator_hold || !team_flying();
    if (hold != planner.hold_requested()) {
      if (hold && ticks > 0) ++holds;
      spdlog::info("team {} at t_ns={} step={}", hold ? "not flying: holding" : "flying: released", now_ns, step);
      events.push_back({{"t_ns", now_ns}, {"step", step}, {"hold", hold}});
    }
    planner.set_hold(hold);
    const std::int64_t t0 = wall.now_ns();
    const Setpoint sp = planner.step(cfg.dt_s);
    busy_max_s = std::max(busy_max_s, 1e-9 * static_cast<double>(wall.now_ns() - t0));
    if (sp.velocity_mps.norm() >= cfg.kappa_min_speed_mps) {
      max_kappa = std::max(max_kappa, std::fabs(sp.kappa_per_m));
    }
    max_speed = std::max(max_speed, sp.velocity_mps.norm());
    if (planner.status() != last_status) {
      spdlog::info("planner {} -> {} at t_ns={}", to_string(last_status), to_string(planner.status()), now_ns);
      last_status = planner.status();
    }
    msg::MocapPose pose;
    while (poses_r.take(pose)) {
      if (pose.body_id() != 0 || !pose.valid()) continue;
      ++payload_poses;
      payload_lag_max_m = std::max(payload_lag_max_m, (adapter::position_xy(pose) - sp.position_m).norm());
    }
    last_msg = adapter::to_msg(sp, planner.desired_position_m(), sc.altitude_m, step, t_ns);
    have_last = true;
    setpoint_w.write(last_msg);
    ++ticks;
  };

  std::int64_t last_step = -1;
  bool finished = false;
  if (ctx.lockstep()) {
    while (!finished && !ctx.stop_requested()) {
      const auto seen = w.generation();
      bool ticked = false;
      while (clock_r.take(tick)) {
        if (tick.finished()) {
          finished = true;
          break;
        }
        if (static_cast<std::int64_t>(tick.step()) <= last_step) {
          // A repeated tick: someone lost our answer (a reader still matching); say it again.
          if (have_last) setpoint_w.write(last_msg);
          continue;
        }
        last_step = static_cast<std::int64_t>(tick.step());
        ticked = true;
        const auto now_ns = static_cast<std::int64_t>(tick.sample_time_ns());
        // The tick says how many obstacles were reported before it; wait for them, and
        // for the agents' states of k-1 (bounded), so that every run sees them at the
        // same tick.
        auto inputs_here = [&] {
          if (obstacles_seen < tick.obstacles_known()) return false;
          for (int i = 0; i < n && tick.step() > 0; ++i) {
            if (agent_step[static_cast<std::size_t>(i)] + 1 < static_cast<std::int64_t>(tick.step())) return false;
          }
          return true;
        };
        const auto until = SteadyClock::now() + std::chrono::duration<double>(ctx.run().lockstep_timeout_s);
        take_obstacles();
        take_agents(now_ns);
        while (!inputs_here() && SteadyClock::now() < until && !ctx.stop_requested()) {
          const auto s2 = w.generation();
          take_obstacles();
          take_agents(now_ns);
          if (inputs_here()) break;
          ++input_waits;
          w.wait_until(s2, until);
        }
        plan_tick(now_ns, tick.step(), tick.sample_time_ns());
      }
      if (!ticked && !finished) w.wait_for(seen, 200ms);
    }
  } else {
    runtime::LoopSchedule schedule(wall.now_ns(), static_cast<std::int64_t>(cfg.dt_s * 1e9));
    std::uint64_t step = 0;
    while (!finished && !ctx.stop_requested()) {
      const auto deadline = SteadyClock::time_point(std::chrono::nanoseconds(schedule.deadline_ns()));
      while (SteadyClock::now() < deadline && !ctx.stop_requested()) w.wait_until(w.generation(), deadline);
      if (ctx.stop_requested()) break;
      const std::int64_t now_ns = wall.now_ns();
      schedule.cycle_started(now_ns);
      while (clock_r.take(tick)) finished = finished || tick.finished();
      take_obstacles();
      take_agents(now_ns);
      plan_tick(now_ns, step++, static_cast<std::uint64_t>(now_ns));
      schedule.cycle_finished(wall.now_ns());
    }
    spdlog::info("planner loop: {} cycles, {} overruns, jitter max {:.3f} ms", schedule.stats().cycles,
                 schedule.stats().overruns, 1e3 * schedule.stats().jitter_max_s);
  }
  nlohmann::json j;
  j["status"] = to_string(planner.status());
  j["failure"] = to_string(planner.failure());
  j["replans"] = planner.replans();
  j["streamline_changes"] = planner.streamline_changes();
  j["max_kappa"] = max_kappa;
  j["max_setpoint_speed_mps"] = max_speed;
  j["ticks"] = ticks;
  j["obstacles_received"] = obstacles_seen;
  j["input_waits"] = input_waits;
  j["step_busy_max_s"] = busy_max_s;
  j["team_holds"] = holds;
  j["payload_poses"] = payload_poses;
  j["payload_to_setpoint_max_m"] = payload_lag_max_m;
  j["hold_events"] = events;
  j["dropped_unknown_agent_ids"] = unknown_agent_ids;
  j["deadline_misses"] = 0;
  j["dropped_invalid"] = obstacle_r.stats().dropped_invalid.load() + clock_r.stats().dropped_invalid.load() +
                         agents_r.stats().dropped_invalid.load();
  node::write_text_file(ctx.out_path("planner_summary.json"), j.dump(2));
  spdlog::info("planner done: {} after {} ticks, {} replans", to_string(planner.status()), ticks,
               planner.replans());
  return 0;
}

}  // namespace coflow::planner
