// coflow_planner: the leader. Obstacles in (as sensed), one centroid setpoint out per tick.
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
  dds::Writer<decltype(dds::kSetpointTopic)> setpoint_w(p, dds::kSetpointTopic);
  dds::Writer<decltype(dds::kPathTopic)> path_w(p, dds::kPathTopic);

  msg::Clock tick;
  msg::Obstacle ob;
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
      scenario::Obstacle o{{ob.center_m().x(), ob.center_m().y()}, ob.radius_m()};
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
  std::int64_t last_step = -1;
  msg::CentroidSetpoint last_msg;
  bool have_last = false;
  bool finished = false;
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
      // Lockstep: the tick says how many obstacles were reported before it; wait for them
      // (bounded) so that every run sees them at the same tick.
      const auto until = SteadyClock::now() + std::chrono::duration<double>(ctx.run().lockstep_timeout_s);
      take_obstacles();
      while (ctx.lockstep() && obstacles_seen < tick.obstacles_known() && SteadyClock::now() < until) {
        const auto s2 = w.generation();
        take_obstacles();
        if (obstacles_seen >= tick.obstacles_known()) break;
        ++input_waits;
        w.wait_until(s2, until);
      }
      const std::int64_t t0 = wall.now_ns();
      const Setpoint sp = planner.step(cfg.dt_s);
      busy_max_s = std::max(busy_max_s, 1e-9 * static_cast<double>(wall.now_ns() - t0));
      if (sp.velocity_mps.norm() >= cfg.kappa_min_speed_mps) {
        max_kappa = std::max(max_kappa, std::fabs(sp.kappa_per_m));
      }
      max_speed = std::max(max_speed, sp.velocity_mps.norm());
      last_msg = adapter::to_msg(sp, planner.desired_position_m(), sc.altitude_m, tick.step(),
                                 tick.sample_time_ns());
      have_last = true;
      setpoint_w.write(last_msg);
      ++ticks;
    }
    if (!ticked && !finished) w.wait_for(seen, 200ms);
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
  j["deadline_misses"] = 0;
  j["dropped_invalid"] = obstacle_r.stats().dropped_invalid.load() + clock_r.stats().dropped_invalid.load();
  node::write_text_file(ctx.out_path("planner_summary.json"), j.dump(2));
  spdlog::info("planner done: {} after {} ticks, {} replans", to_string(planner.status()), ticks,
               planner.replans());
  return 0;
}

}  // namespace coflow::planner
