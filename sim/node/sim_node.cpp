#include "sim_node.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "adapter.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/csv_recorder.hpp"
#include "coflow/runtime/lockstep.hpp"
#include "coflow/runtime/loop_timing.hpp"
#include "coflow/sim/run_metrics.hpp"
#include "sim_settings.hpp"
#include "coflow/mocap/natnet_emitter.hpp"
#include "coflow/mocap/natnet_udp_sender.hpp"

namespace coflow::sim {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::vector<std::string> truth_header(int n) {
  std::vector<std::string> h = {"t", "payload_x", "payload_y", "payload_z"};
  for (int i = 1; i <= n; ++i) {
    for (const char* c : {"_x", "_y", "_z"}) h.push_back("agent" + std::to_string(i) + c);
  }
  h.push_back("internal_force_n");
  h.push_back("max_rotor_speed_ratio");
  h.push_back("payload_vx");
  h.push_back("payload_vy");
  h.push_back("setpoint_x");
  h.push_back("setpoint_y");
  h.push_back("setpoint_kappa");
  return h;
}

}  // namespace

int run_sim_node(node::NodeContext& ctx) {
  const scenario::Scenario& sc = ctx.scenario();
  const node::RunSettings& run = ctx.run();
  SimConfig cfg;
  std::string sense_from;
  NatNetEmitterSettings natnet;
  try {
    cfg = load_sim_config(ctx.config_root());
    sense_from = ctx.config_root().optional_child("sim").optional_string("sense_from", "desired");
    natnet = load_natnet_emitter(ctx.config_root());
    if (sense_from != "desired" && sense_from != "payload")
      ctx.config_root().optional_child("sim").fail("sense_from", "must be desired or payload");
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  Simulator sim(sc, cfg);
  const int n = sim.agent_count();
  const double tick_s = 1.0 / run.control_rate_hz;
  const auto ticks_per_record =
      static_cast<std::uint64_t>(std::max(1.0, std::round(run.control_rate_hz / run.record_rate_hz)));

  dds::Participant& p = ctx.participant();
  dds::Waiter& w = ctx.waiter();
  dds::Writer<decltype(dds::kClockTopic)> clock_w(p, dds::kClockTopic);
  dds::Writer<decltype(dds::kMocapPoseTopic)> mocap_w(p, dds::kMocapPoseTopic);
  dds::Writer<decltype(dds::kOnboardTopic)> onboard_w(p, dds::kOnboardTopic);
  dds::Writer<decltype(dds::kObstacleTopic)> obstacle_w(p, dds::kObstacleTopic);
  dds::Writer<decltype(dds::kTruthTopic)> truth_w(p, dds::kTruthTopic);
  dds::Reader<decltype(dds::kCommandTopic)> command_r(p, dds::kCommandTopic, &w);
  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r(p, dds::kSetpointTopic, &w);

  // Discovery: every agent's command writer and the planner + agents on the clock.
  const auto discovery_until = Clock::now() + 30s;
  // The leader's setpoint too: tick 0's record must not depend on who matched first.
  while (command_r.matched() < n || clock_w.matched() < n + 1 || onboard_w.matched() < n ||
         setpoint_r.matched() < 1) {
    const auto seen = w.generation();
    if (ctx.stop_requested()) return 0;
    if (Clock::now() > discovery_until) {
      spdlog::error("discovery: {} of {} agents' commands, {} of {} clock readers after 30 s",
                    command_r.matched(), n, clock_w.matched(), n + 1);
      return 1;
    }
    clock_w.wait_matched(n + 1, 100ms, w);
    w.wait_for(seen, 50ms);
  }
  spdlog::info("discovery complete: {} agents and the planner", n);

  // The hardware path: poses leave as NatNet over UDP (like Motive) for the bridge, and
  // not on the pose topic, which the bridge then publishes.
  std::unique_ptr<mocap::NatNetUdpSender> natnet_tx;
  std::unique_ptr<mocap::FrameConverter> natnet_convention;
  if (natnet.enabled) {
    mocap::NatNetSenderConfig nc;
    nc.command_port = natnet.command_port;
    nc.data_address = "127.0.0.1";
    nc.data_port = natnet.data_port;
    natnet_tx = std::make_unique<mocap::NatNetUdpSender>(nc);
    mocap::FrameConvention fc;
    fc.up_axis = natnet.up_axis_z ? mocap::UpAxis::kZ : mocap::UpAxis::kY;
    natnet_convention = std::make_unique<mocap::FrameConverter>(fc);
    spdlog::info("NatNet: streaming to 127.0.0.1:{}, commands on {}", natnet.data_port, natnet.command_port);
  }
  mocap::NatNetFrame natnet_frame;
  std::array<mocap::EmitterPose, kMaxAgents> natnet_poses{};
  std::unique_ptr<runtime::CsvRecorder> truth_csv;
  if (!ctx.out_path("truth.csv").empty()) {
    truth_csv = std::make_unique<runtime::CsvRecorder>(ctx.out_path("truth.csv"), truth_header(n));
  }
  std::vector<std::uint32_t> ids;
  for (int i = 1; i <= n; ++i) ids.push_back(static_cast<std::uint32_t>(i));
  runtime::LockstepBarrier barrier(ids);
  RunMetrics metrics(sc);
  // The leader senses from its desired centroid x_c^d (as `coflow plan` does), which the
  // planner publishes with every setpoint; `sim: {sense_from: payload}` uses the truth.
  ObstacleSensor sensor(sc.obstacles, sc.sensing_range_m);
  const bool sense_from_payload = sense_from == "payload";
  std::vector<Eigen::Vector3d> agent_pos(static_cast<std::size_t>(n)), grasp_pos(static_cast<std::size_t>(n));

  msg::ActuatorCommand cmd;
  msg::CentroidSetpoint sp;
  bool have_sp = false;
  RotorVector rotors;
  ArmCommand arm;
  MocapFrame frame;
  ObstacleDetection det;
  std::uint64_t mocap_frame = 0;
  std::uint32_t obstacles_known = 0;
  std::uint64_t command_faults = 0;
  std::uint64_t lockstep_timeouts = 0;
  std::uint64_t resent_ticks = 0;
  auto take_setpoint = [&](std::uint64_t k) {
    msg::CentroidSetpoint got;
    while (setpoint_r.take(got)) {
      if (!ctx.lockstep() || got.step() <= k) {
        sp = got;
        have_sp = true;
      }
    }
    if (!ctx.lockstep() || setpoint_r.matched() == 0) return;
    const Clock::time_point until = Clock::now() + 1s;
    while ((!have_sp || sp.step() < k) && Clock::now() < until && !ctx.stop_requested()) {
      const auto seen = w.generation();
      while (setpoint_r.take(got)) {
        if (got.step() <= k) {
          sp = got;
          have_sp = true;
        }
      }
      if (have_sp && sp.step() >= k) break;
      w.wait_until(seen, until);
    }
  };
  runtime::WallClock wall;
  runtime::LoopSchedule schedule(wall.now_ns(), static_cast<std::int64_t>(tick_s * 1e9));
  double arrived_at_s = -1.0;
  std::string end_reason = "time limit";
  const auto wall_start = Clock::now();
  std::uint64_t k = 0;
  // Wall clock: sim time t is CLOCK_MONOTONIC wall_start_ns + t (the ticks are paced on it).
  const std::int64_t wall_start_ns = wall.now_ns();
  schedule = runtime::LoopSchedule(wall_start_ns, static_cast<std::int64_t>(tick_s * 1e9));
  for (;; ++k) {
    if (!ctx.lockstep()) {
      // Wall clock: tick k starts at its absolute deadline (CLOCK_MONOTONIC, which
      // steady_clock is on Linux); data arriving meanwhile or a stop wakes the wait early.
      const auto deadline = Clock::time_point(std::chrono::nanoseconds(schedule.deadline_ns()));
      while (Clock::now() < deadline && !ctx.stop_requested()) w.wait_until(w.generation(), deadline);
      schedule.cycle_started(wall.now_ns());
    }
    if (ctx.stop_requested()) {
      end_reason = "stopped by a signal";
      break;
    }
    const std::uint64_t t_ns = static_cast<std::uint64_t>(sim.time_ns());
    // Inputs of tick k, then the tick itself (whose counters say what came before it).
    for (int i = 1; i <= n; ++i) onboard_w.write(adapter::onboard(sim, i, k));
    if (natnet_tx) natnet_tx->service_commands();
    while (sim.poll_mocap(frame)) {
      if (natnet_tx) {
        int m = 0;
        for (int b = 1; b < frame.body_count && m < kMaxAgents; ++b, ++m) {
          const MocapSample& smp = frame.samples[static_cast<std::size_t>(b)];
          natnet_poses[static_cast<std::size_t>(m)] = {static_cast<std::int32_t>(smp.body_id), smp.position_m,
                                                       smp.orientation, smp.valid};
        }
        mocap::EmitterTiming timing;
        timing.transmit_ticks = natnet_tx->ticks_now();
        timing.exposure_to_transmit_ticks = static_cast<std::uint64_t>(frame.latency_s * 1e9);
        timing.processing_ticks = timing.exposure_to_transmit_ticks / 2;
        timing.timestamp_s = 1e-9 * static_cast<double>(frame.exposure_time_ns);
        mocap::fill_natnet_frame(natnet_poses.data(), static_cast<std::size_t>(m), *natnet_convention,
                                 static_cast<std::int32_t>(frame.frame_number), timing, natnet_frame);
        natnet_tx->send_frame(natnet_frame);
      } else {
        for (int b = 0; b < frame.body_count; ++b) {
          msg::MocapPose pose = adapter::to_msg(frame, frame.samples[static_cast<std::size_t>(b)]);
          if (!ctx.lockstep()) {
            // Wall clock: stamped on CLOCK_MONOTONIC like the bridge's, so that every process
            // can measure the pipeline from this publication.
            const std::int64_t now_ns = wall.now_ns();
            pose.sample_time_ns(static_cast<std::uint64_t>(now_ns));
            pose.exposure_time_ns(static_cast<std::uint64_t>(now_ns - static_cast<std::int64_t>(frame.latency_s * 1e9)));
          }
          mocap_w.write(pose);
        }
      }
      mocap_frame = frame.frame_number;
    }
    while (sensor.poll(det)) {
      obstacle_w.write(adapter::to_msg(det));
      ++obstacles_known;
      spdlog::info("obstacle {} sensed at t={:.2f} s ({:.2f} m from its surface)", det.id,
                   1e-9 * static_cast<double>(det.first_seen_ns), det.surface_distance_m);
    }
    msg::Clock tick;
    tick.step(k);
    tick.sample_time_ns(t_ns);
    tick.dt_s(tick_s);
    tick.lockstep(ctx.lockstep());
    tick.mocap_frame(mocap_frame);
    tick.obstacles_known(obstacles_known);
    clock_w.write(tick);
    // Commands for tick k.
    if (ctx.lockstep()) {
      barrier.begin(k);
      const Clock::time_point until =
          Clock::now() +
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(run.lockstep_timeout_s));
      Clock::time_point resend_at = Clock::now() + 100ms;
      while (!barrier.complete()) {
        const auto seen = w.generation();
        while (command_r.take(cmd)) {
          if (barrier.arrive(cmd.agent_id(), cmd.step()) == runtime::Arrival::kUnknownId) continue;
          adapter::from_msg(cmd, rotors, arm);
          if (sim.apply_command(static_cast<int>(cmd.agent_id()), rotors, arm) != CommandResult::kOk)
            ++command_faults;
        }
        if (barrier.complete() || ctx.stop_requested()) break;
        // A tick written while a reader was still completing discovery on its side can
        // be lost to it: say the tick again (answered ticks are ignored by the agents).
        if (Clock::now() >= resend_at) {
          for (int i = 1; i <= n; ++i) onboard_w.write(adapter::onboard(sim, i, k));
          clock_w.write(tick);
          ++resent_ticks;
          resend_at = Clock::now() + 100ms;
        }
        if (!w.wait_until(seen, std::min(until, resend_at)) && Clock::now() >= until) {
          ++lockstep_timeouts;
          std::string missing;
          for (auto id : barrier.missing()) missing += " " + std::to_string(id);
          spdlog::error("lockstep fault: no command for step {} from agent(s){} within {} s", k,
                        missing, run.lockstep_timeout_s);
          end_reason = "lockstep time-out (agents" + missing + ")";
          break;
        }
      }
      if (lockstep_timeouts > 0) break;
    } else {
      while (command_r.take(cmd)) {
        adapter::from_msg(cmd, rotors, arm);
        if (sim.apply_command(static_cast<int>(cmd.agent_id()), rotors, arm) != CommandResult::kOk)
          ++command_faults;
      }
    }
    // The setpoint of tick k (lockstep: exactly that one, which the agents have used).
    take_setpoint(k);

    // Record the state at the start of the tick.
    for (int i = 1; i <= n; ++i) {
      agent_pos[static_cast<std::size_t>(i - 1)] = sim.agent(i).body.position_m;
      grasp_pos[static_cast<std::size_t>(i - 1)] = sim.kinematics(i).ee_position_m;
    }
    RunSample s;
    s.t_s = sim.time_s();
    s.payload_position_m = sim.payload().position_m;
    s.payload_velocity_mps = sim.payload().velocity_mps;
    s.agent_position_m = agent_pos.data();
    s.grasp_position_m = grasp_pos.data();
    s.agents = n;
    s.internal_force_n = sim.internal_force_norm_n();
    s.max_rotor_speed_ratio = sim.max_rotor_speed_ratio();
    s.have_setpoint = have_sp;
    s.setpoint_m = adapter::position_xy(sp);
    s.planner_arrived = have_sp && sp.status() == msg::PLAN_ARRIVED;
    metrics.update(s);
    if (k % ticks_per_record == 0) {
      truth_w.write(adapter::truth(sim, k));
      if (truth_csv) {
        std::vector<double> row = {s.t_s, s.payload_position_m.x(), s.payload_position_m.y(),
                                   s.payload_position_m.z()};
        for (int i = 0; i < n; ++i) {
          row.push_back(agent_pos[static_cast<std::size_t>(i)].x());
          row.push_back(agent_pos[static_cast<std::size_t>(i)].y());
          row.push_back(agent_pos[static_cast<std::size_t>(i)].z());
        }
        row.push_back(s.internal_force_n);
        row.push_back(s.max_rotor_speed_ratio);
        row.push_back(s.payload_velocity_mps.x());
        row.push_back(s.payload_velocity_mps.y());
        row.push_back(have_sp ? sp.position_m().x() : std::nan(""));
        row.push_back(have_sp ? sp.position_m().y() : std::nan(""));
        row.push_back(have_sp ? sp.kappa_per_m() : std::nan(""));
        truth_csv->row(row);
      }
    }
    if (metrics.summary().reached && arrived_at_s < 0.0) arrived_at_s = s.t_s;
    if (arrived_at_s >= 0.0 && s.t_s - arrived_at_s >= run.settle_time_s) {
      end_reason = "arrived";
      break;
    }
    if (s.t_s >= run.max_sim_time_s) break;
    if (have_sp) {
      const Eigen::Vector3d from =
          sense_from_payload ? sim.payload().position_m
                             : (Eigen::Vector3d() << adapter::desired_xy(sp), 0.0).finished();
      sensor.update(sim.time_ns(), from);
    }

    if (sim.advance(tick_s) != AdvanceResult::kOk) {
      spdlog::error("the simulation diverged at t={:.3f} s", sim.time_s());
      end_reason = "diverged";
      break;
    }
    if (!ctx.lockstep()) schedule.cycle_finished(wall.now_ns());
  }
  msg::Clock done;
  done.step(k);
  done.sample_time_ns(static_cast<std::uint64_t>(sim.time_ns()));
  done.finished(true);
  clock_w.write(done);
  clock_w.wait_acked(2s);  // the others stop on it: make sure they have it
  if (truth_csv) truth_csv->flush();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const RunSummary& r = metrics.summary();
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
  j["sim_time_s"] = sim.time_s();
  j["ticks"] = k;
  j["sim_wall_time_s"] = wall_s;
  j["realtime_factor"] = wall_s > 0 ? sim.time_s() / wall_s : 0.0;
  if (!ctx.lockstep()) j["wall_start_ns"] = wall_start_ns;
  j["end"] = end_reason;
  j["lockstep_timeouts"] = lockstep_timeouts;
  j["resent_ticks"] = resent_ticks;
  j["command_faults"] = command_faults;
  j["deadline_misses"] = command_r.stats().deadline_missed.load();
  j["dropped_invalid_commands"] = command_r.stats().dropped_invalid.load();
  j["loop"] = {{"overruns", schedule.stats().overruns}, {"jitter_max_s", schedule.stats().jitter_max_s}};
  node::write_text_file(ctx.out_path("sim_summary.json"), j.dump(2));
  spdlog::info("run ended ({}): reached={} sim {:.2f} s in {:.2f} s wall", end_reason, r.reached,
               sim.time_s(), wall_s);
  // A fault ends the run with a failure; the time limit or arrival is a clean end.
  return (lockstep_timeouts > 0 || end_reason == "diverged") ? 1 : 0;
}

}  // namespace coflow::sim
