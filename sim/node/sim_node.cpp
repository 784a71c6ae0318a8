#include "coflow/sim/node/sim_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "coflow/sim/node/adapter.hpp"
#include "coflow/sim/truth_table.hpp"

namespace coflow::sim {

namespace {

std::vector<std::uint32_t> agent_ids(int n) {
  std::vector<std::uint32_t> ids;
  for (int i = 1; i <= n; ++i) ids.push_back(static_cast<std::uint32_t>(i));
  return ids;
}

node::SourceSettings source_settings(const node::NodeContext& ctx, double answer_window,
                                     double catch_up_s) {
  node::SourceSettings s;
  s.ids = agent_ids(ctx.scenario().team.agents);
  s.tick_s = 1.0 / ctx.run().control_rate_hz;
  s.timeout_s = ctx.run().lockstep_timeout_s;
  s.peer_loss_s = ctx.run().peer_loss_s;
  // Wall clock: the rotors take each agent's answer to the state just published, as a flight
  // controller takes a setpoint that came within its cycle; without the window a command came
  // one or two ticks late by the agent's phase (docs/results.md, "Wall clock").
  s.answer_window_s = answer_window * s.tick_s;
  s.catch_up_s = catch_up_s;
  return s;
}

}  // namespace

SimNode::SimNode(node::NodeContext& ctx)
    : ctx_(ctx),
      settings_(load_sim_settings(ctx.config_root())),
      sim_(ctx.scenario(), settings_.sim),
      n_(sim_.agent_count()),
      tick_s_(1.0 / ctx.run().control_rate_hz),
      ticks_per_record_(static_cast<std::uint64_t>(
          std::max(1.0, std::round(ctx.run().control_rate_hz / ctx.run().record_rate_hz)))),
      onboard_(make_onboard_output(ctx, sim_, settings_)),
      source_(ctx, source_settings(ctx, onboard_->answer_window(settings_.answer_window),
                                   settings_.catch_up_s)),
      poses_(make_pose_output(ctx, settings_, n_)),
      obstacle_w_(ctx.participant(), dds::kObstacleTopic),
      truth_w_(ctx.participant(), dds::kTruthTopic),
      setpoint_r_(ctx.participant(), dds::kSetpointTopic, &ctx.waiter()),
      setpoint_(make_setpoint_input(ctx, setpoint_r_)),
      obstacles_(make_obstacle_repeater(ctx)),
      metrics_(ctx.scenario()),
      sensor_(ctx.scenario().obstacles, ctx.scenario().sensing_range_m),
      agent_pos_(static_cast<std::size_t>(n_)),
      grasp_pos_(static_cast<std::size_t>(n_)) {
  if (!ctx.out_path("truth.csv").empty()) {
    truth_csv_ =
        std::make_unique<runtime::CsvRecorder>(ctx.out_path("truth.csv"), truth_header(n_));
  }
  ticks_ = make_tick_report(ctx, source_, n_);
  // Lockstep: the tick carries the team's answers to the tick before (apply() writes them as
  // they come; idl/clock.idl); the wall clock's carries none.
  const bool lockstep = ctx.layout().lockstep();
  tick_msg_.team().resize(lockstep ? static_cast<std::size_t>(n_) : 0);
  tick_msg_.lockstep(lockstep);
}

bool SimNode::discover() {
  // Every agent answers ticks, the planner and the agents read them, and tick 0's record
  // must not depend on who matched first: the leader's setpoint too.
  // The PX4 path: the bridges read the clock too, and take the onboard state's place.
  const bool ready = source_.wait_discovery(
      onboard_->processes() + 1, [&] { return onboard_->matched() && setpoint_r_.matched() >= 1; },
      [&] {
        return ", " + std::to_string(setpoint_r_.matched()) + " setpoint writers" +
               onboard_->describe_matching();
      });
  if (ready) {
    spdlog::info("discovery complete: {} agents and the planner{}", n_,
                 onboard_->processes() > n_ ? ", and a PX4 bridge each" : "");
  }
  return ready;
}

int SimNode::run() {
  if (!discover()) return ctx_.stop_requested() ? 0 : 1;
  const auto wall_start = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  for (;; ++k) {
    source_.wait_for_tick();
    if (ctx_.stop_requested()) {
      end_ = "stopped by a signal";
      break;
    }
    if (step(k) == Step::kEnd) break;
    source_.tick_done();
  }
  source_.finish(k, static_cast<std::uint64_t>(run_ns()));
  if (truth_csv_) truth_csv_->flush();
  ticks_->flush();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  node::write_text_file(ctx_.out_path("sim_summary.json"), summary(wall_s, k).dump(2));
  spdlog::info("run ended ({}): reached={} sim {:.2f} s in {:.2f} s wall", end_,
               metrics_.summary().reached, sim_.time_s(), wall_s);
  // A fault ends the run with a failure; the time limit or arrival is a clean end.
  return failed_ ? 1 : 0;
}

SimNode::Step SimNode::end_with(const std::string& why, bool failed) {
  end_ = why;
  failed_ = failed;
  return Step::kEnd;
}

// Tick k: its inputs out, the answers in, then the world's step (or, on the stand, none).
SimNode::Step SimNode::step(std::uint64_t k) {
  source_.publish(publish_inputs(k));
  const node::Collected c = source_.collect(
      k, [&](const msg::ActuatorCommand& cmd) { apply(cmd); }, onboard_->while_waiting(run_ns()));
  if (c == node::Collected::kStopped) return end_with("stopped by a signal", false);
  if (c != node::Collected::kComplete) {
    end_with(std::string("lockstep ") + source_.why(c) + " (agents " + source_.missing() + ")",
             true);
    spdlog::error("lockstep fault at step {}: {}", k, end_);
    return Step::kEnd;
  }
  command_faults_ += onboard_->answered(run_ns());
  ticks_->row(k, sim_.time_s());
  setpoint_->take(k);
  if (onboard_->on_stand()) {
    // On the stand: the dynamics wait for PX4 to be armed in OFFBOARD everywhere.
    preflight_ns_ += static_cast<std::int64_t>(std::llround(tick_s_ * 1e9));
    const auto now = std::chrono::steady_clock::now();
    if (!on_stand_seen_) {
      on_stand_seen_ = true;
      stand_since_ = now;
    }
    stood_wall_s_ = std::chrono::duration<double>(now - stand_since_).count();
    const std::string why = onboard_->stand_expired(stood_wall_s_);
    if (why.empty()) return Step::kNext;
    spdlog::error("{}", why);
    return end_with(why, true);
  }
  if (record(k)) return Step::kEnd;
  sense();
  if (sim_.advance(tick_s_) != AdvanceResult::kOk) {
    spdlog::error("the simulation diverged at t={:.3f} s", sim_.time_s());
    return end_with("diverged", true);
  }
  return Step::kNext;
}

// The inputs of tick k, then the tick itself (whose counters say what came before it).
const msg::Clock& SimNode::publish_inputs(std::uint64_t k) {
  msg::Clock& tick = tick_msg_;
  // The cameras' frame before the onboard estimate of the same instant: a wall-clock agent
  // cycles on the onboard state (agent_node.hpp) and finds the pose there already.
  while (sim_.poll_mocap(frame_)) {
    poses_->frame(frame_);
    mocap_frame_ = frame_.frame_number;
  }
  onboard_->publish(k, run_ns(), tick);
  poses_->service();
  if (onboard_->on_stand()) poses_->standing(sim_, k);
  while (sensor_.poll(det_)) {
    const msg::Obstacle o = adapter::to_msg(det_);
    obstacle_w_.write(o);
    obstacles_->sensed(o);
    ++obstacles_known_;
    spdlog::info("obstacle {} sensed at t={:.2f} s ({:.2f} m from its surface)", det_.id,
                 1e-9 * static_cast<double>(det_.first_seen_ns), det_.surface_distance_m);
  }
  // Wall clock: those sensed so far again, every second (obstacle_repeater.hpp).
  obstacles_->repeat(sim_.time_s(), obstacle_w_);
  tick.step(k);
  tick.sample_time_ns(static_cast<std::uint64_t>(run_ns()));
  tick.dt_s(tick_s_);
  tick.mocap_frame(mocap_frame_);
  tick.obstacles_known(obstacles_known_);
  return tick;
}

void SimNode::apply(const msg::ActuatorCommand& c) {
  // The answer goes into the next tick's sample (the barrier accepts ids 1..N only).
  const auto idx = static_cast<std::size_t>(c.agent_id() - 1);
  if (idx < tick_msg_.team().size()) {
    msg::TeamAnswer& a = tick_msg_.team()[idx];
    a.answered(true);
    a.step(c.step());
    a.formation_target_m(c.formation_target_m());
    a.health(c.state_health());
  }
  if (idx < static_cast<std::size_t>(n_)) command_health_[idx] = c.health();
  adapter::from_msg(c, rotors_, arm_);
  command_faults_ += onboard_->command(static_cast<int>(c.agent_id()), rotors_, arm_);
}

bool SimNode::record(std::uint64_t k) {
  for (int i = 1; i <= n_; ++i) {
    agent_pos_[static_cast<std::size_t>(i - 1)] = sim_.agent(i).body.position_m;
    grasp_pos_[static_cast<std::size_t>(i - 1)] = sim_.kinematics(i).ee_position_m;
  }
  RunSample s;
  s.t_s = sim_.time_s();
  s.payload_position_m = sim_.payload().position_m;
  s.payload_velocity_mps = sim_.payload().velocity_mps;
  s.agent_position_m = agent_pos_.data();
  s.grasp_position_m = grasp_pos_.data();
  s.agents = n_;
  s.internal_force_n = sim_.internal_force_norm_n();
  s.max_rotor_speed_ratio = sim_.max_rotor_speed_ratio();
  const msg::CentroidSetpoint& sp = setpoint_->setpoint();
  s.have_setpoint = setpoint_->have();
  s.setpoint_m = adapter::position_xy(sp);
  s.setpoint_kappa_per_m = sp.kappa_per_m();
  s.planner_arrived = setpoint_->have() && sp.status() == msg::PLAN_ARRIVED;
  metrics_.update(s);
  if (k % ticks_per_record_ == 0) {
    truth_w_.write(adapter::truth(sim_, k));
    if (truth_csv_) {
      truth_row(s, row_);
      truth_csv_->row(row_);
    }
  }
  if (metrics_.summary().reached && arrived_at_s_ < 0.0) arrived_at_s_ = s.t_s;
  if (arrived_at_s_ >= 0.0 && s.t_s - arrived_at_s_ >= ctx_.run().settle_time_s) {
    end_ = "arrived";
    return true;
  }
  // A team that has landed (every agent's command says LANDING, the payload has come down
  // and is at rest) ends the run after resting 1 s: nothing more happens, and a run that had
  // lost an agent for good otherwise sat on the ground until max_sim_time_s (the 10 s cut of
  // the Wi-Fi trials: 120 s a flight). Not with PX4, whose own failsafe may hold the team in
  // the air while the agents ask to land (the flight controller decides there).
  constexpr double kRestSpeed_mps = 0.02, kRest_s = 1.0, kDescended_m = 0.1;
  const bool landing = onboard_->landing_ends_run() && n_ > 0 &&
                       std::all_of(command_health_.begin(), command_health_.begin() + n_,
                                   [](std::uint8_t h) { return h == msg::HEALTH_LANDING; });
  if (!landing) {
    landing_from_z_m_ = NAN;
  } else if (std::isnan(landing_from_z_m_)) {
    landing_from_z_m_ = s.payload_position_m.z();
  }
  if (landing && s.payload_position_m.z() < landing_from_z_m_ - kDescended_m &&
      s.payload_velocity_mps.norm() < kRestSpeed_mps) {
    if (landed_at_s_ < 0.0) landed_at_s_ = s.t_s;
  } else {
    landed_at_s_ = -1.0;
  }
  if (landed_at_s_ >= 0.0 && s.t_s - landed_at_s_ >= std::max(kRest_s, ctx_.run().settle_time_s)) {
    end_ = "landed";
    return true;
  }
  return s.t_s >= ctx_.run().max_sim_time_s;
}

// The leader's obstacle sensing, from where it is (before the step).
void SimNode::sense() {
  if (!setpoint_->have()) return;
  const Eigen::Vector3d from =
      settings_.sense_from_payload
          ? sim_.payload().position_m
          : (Eigen::Vector3d() << adapter::desired_xy(setpoint_->setpoint()), 0.0).finished();
  sensor_.update(sim_.time_ns(), from);
}

nlohmann::json SimNode::summary(double wall_s, std::uint64_t ticks) const {
  const RunSummary& r = metrics_.summary();
  nlohmann::json j;
  j["reached"] = r.reached;
  j["arrival_time_s"] = r.reached ? r.arrival_time_s : -1.0;
  j["final_distance_m"] = r.final_distance_m;
  j["final_speed_mps"] = r.final_speed_mps;
  j["min_clearance_m"] = r.min_clearance_m;
  j["min_payload_clearance_m"] = r.min_payload_clearance_m;
  j["max_internal_force_n"] = r.max_internal_force_n;
  j["max_rotor_speed_ratio"] = r.max_rotor_speed_ratio;
  j["max_speed_mps"] = r.max_speed_mps;
  j["max_tracking_error_m"] = r.max_tracking_error_m;
  j["max_altitude_error_m"] = r.max_altitude_error_m;
  j["sim_time_s"] = sim_.time_s();
  j["ticks"] = ticks;
  j["sim_wall_time_s"] = wall_s;
  j["realtime_factor"] = wall_s > 0 ? sim_.time_s() / wall_s : 0.0;
  j["end"] = end_;
  if (end_ == "landed") j["landed_at_s"] = landed_at_s_;  // at rest on the ground from here
  j["lockstep_timeouts"] = source_.timeouts();
  j["lockstep_peers_lost"] = source_.peers_lost();
  j["stale_commands"] = source_.stale_answers();
  j["unknown_command_ids"] = source_.unknown_ids();
  j["command_faults"] = command_faults_;
  j["deadline_misses"] = source_.deadline_misses();
  j["dropped_invalid_commands"] = source_.dropped_invalid();
  j["dropped_invalid_setpoints"] = setpoint_r_.stats().dropped_invalid.load();
  onboard_->summary(j, 1e-9 * static_cast<double>(preflight_ns_));
  if (on_stand_seen_) j["preflight_wall_s"] = stood_wall_s_;  // what px4.arm_within_s counts
  ticks_->summary(j);  // wall clock: when time started, the answer windows
  j["loop"] = {{"overruns", source_.loop_stats().overruns},
               {"caught_up", source_.loop_stats().caught_up},
               {"skipped", source_.loop_stats().skipped},
               {"jitter_max_s", source_.loop_stats().jitter_max_s}};
  return j;
}

}  // namespace coflow::sim
