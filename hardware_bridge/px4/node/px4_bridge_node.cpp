#include "px4_bridge_node.hpp"

#include <cmath>

#include "coflow/dds/eigen.hpp"
#include "coflow/dds/validate.hpp"
#include "coflow/node/main.hpp"
#include "coflow/px4/status.hpp"

namespace coflow::px4::node {

namespace {

// A mission older than this on the host's monotonic clock is a replay, not an operator now.
constexpr double kMissionMaxAge_s = 2.0;

OperatorCommand operator_command(std::uint8_t mission) {
  switch (mission) {
    case msg::MISSION_ARM:
      return OperatorCommand::kArm;
    case msg::MISSION_DISARM:
      return OperatorCommand::kDisarm;
    case msg::MISSION_LAND:
    case msg::MISSION_ABORT:
      return OperatorCommand::kLand;
    default:
      return OperatorCommand::kNone;  // go and hold are the planner's and the agents'
  }
}

std::uint8_t worse(std::uint8_t a, std::uint8_t b) { return a > b ? a : b; }

MotorMap motor_map_for(const vehicle::RotorParams& rotors, scenario::Airframe airframe,
                       ControlMode mode) {
  if (mode != ControlMode::kDirectActuator) return {};
  // Direct actuator control flies a vehicle built with coflow's spins (docs/hardware.md).
  const MotorMapResult m =
      make_motor_map(rotors, with_reversed_spins(px4_default_geometry(airframe)));
  if (m.error != MotorMapError::kNone) {
    throw coflow::node::BadInput(std::string("coflow_px4_bridge: motor map: ") +
                                 to_string(m.error) + " (rotor " + std::to_string(m.rotor) + ")");
  }
  return m.map;
}

}  // namespace

template <Release R>
Px4BridgeNode<R>::Px4BridgeNode(coflow::node::NodeContext& ctx, const BridgeOptions& options)
    : ctx_(ctx),
      opt_(options),
      id_(ctx.options().id),
      arm_dof_(ctx.scenario().manipulator.arm_dof),
      rotors_(vehicle::rotor_params_from(ctx.scenario().manipulator)),
      map_(motor_map_for(rotors_, ctx.scenario().manipulator.airframe, options.mode)),
      builder_(std::make_unique<SetpointBuilder>(rotors_, map_)),
      clock_(make_bridge_clock(ctx)),
      command_r_(ctx.participant(), dds::kCommandTopic.of(ctx.options().id), &ctx.waiter()),
      mission_r_(ctx.participant(), dds::kMissionTopic, &ctx.waiter()),
      arm_r_(ctx.participant(), dds::kArmStateTopic.of(ctx.options().id), &ctx.waiter()),
      onboard_w_(ctx.participant(), dds::kOnboardTopic.of(ctx.options().id)),
      reply_w_(ctx.participant(), dds::kMissionReplyTopic),
      odometry_r_(ctx.participant(), P::VehicleOdometry::in(options.ns), &ctx.waiter()),
      status_r_(ctx.participant(), P::VehicleStatus::in(options.ns), &ctx.waiter()),
      mode_w_(ctx.participant(), P::OffboardControlMode::in(options.ns)),
      vcmd_w_(ctx.participant(), P::VehicleCommand::in(options.ns)) {
  if (opt_.mode == ControlMode::kDirectActuator) {
    motors_w_ = std::make_unique<dds::Writer<typename P::ActuatorMotors>>(
        ctx.participant(), P::ActuatorMotors::in(opt_.ns));
  } else {
    thrust_w_ = std::make_unique<dds::Writer<typename P::VehicleThrustSetpoint>>(
        ctx.participant(), P::VehicleThrustSetpoint::in(opt_.ns));
    torque_w_ = std::make_unique<dds::Writer<typename P::VehicleTorqueSetpoint>>(
        ctx.participant(), P::VehicleTorqueSetpoint::in(opt_.ns));
  }
  spdlog::info("PX4 {} vehicle '{}', mode {}: reading {} and {}", to_string(R), opt_.ns,
               to_string(opt_.mode), odometry_r_.name(), status_r_.name());
}

template <Release R>
int Px4BridgeNode<R>::run() {
  const coflow::node::FollowStats follow = coflow::node::follow_ticks(ctx_, *this);
  coflow::node::write_text_file(ctx_.out_path(ctx_.name() + "_summary.json"),
                                summary(follow).dump(2));
  spdlog::info("px4 bridge {} done after {} ticks (phase {})", id_, follow.answered,
               to_string(arming_.phase()));
  return 0;
}

template <Release R>
void Px4BridgeNode<R>::take_px4(std::int64_t now_ns) {
  typename W::VehicleOdometry om;
  while (odometry_r_.take(om)) {
    Px4Odometry o;
    io::to_core(om, o);
    if (const char* why = invalid_reason(o)) {
      // PX4 marks invalid data with NaN: such a sample never reaches the agent.
      if (n_.odometry_dropped++ % 100 == 0)
        spdlog::warn("PX4 odometry dropped ({}), {} so far", why, n_.odometry_dropped);
      dropped_since_state_ = true;
      continue;
    }
    odom_ = o;
    estimate_ = to_onboard(o);
    in_.odometry_seen = true;
    in_.odometry_rx_ns = now_ns;
  }
  typename W::VehicleStatus sm;
  while (status_r_.take(sm)) {
    Px4Status s;
    const char* why = nullptr;
    if (!io::to_core(sm, s, &why) || (why = invalid_reason(R, s)) != nullptr) {
      if (n_.status_dropped++ % 100 == 0)
        spdlog::warn("PX4 status dropped ({}), {} so far", why, n_.status_dropped);
      dropped_since_state_ = true;
      continue;
    }
    in_.status = s;
    in_.status_seen = true;
    in_.status_rx_ns = now_ns;
  }
}

template <Release R>
void Px4BridgeNode<R>::take_mission(std::int64_t now_ns) {
  msg::Mission m;
  const std::int64_t wall_now_ns = runtime::WallClock().now_ns();
  while (mission_r_.take(m)) {
    const OperatorCommand c = operator_command(m.command());
    if (c == OperatorCommand::kNone) continue;
    // coflow mission stamps with the host's monotonic clock; its age on that clock says
    // whether this is the operator now or a replay. On the run clock the request is then
    // as old as that (lockstep: issued when it arrived; bridge_clock.hpp).
    const double age_s =
        1e-9 * static_cast<double>(wall_now_ns - static_cast<std::int64_t>(m.sample_time_ns()));
    in_.request.valid = true;
    in_.request.sequence = m.sequence_number();
    in_.request.command = c;
    in_.request.issued_ns = age_s > kMissionMaxAge_s || age_s < -1.0
                                ? now_ns - static_cast<std::int64_t>(1e10)
                                : clock_->issued_ns(now_ns, age_s);
    spdlog::warn("MISSION px4_bridge={} seq={} command={} age_s={:.3f}", id_, m.sequence_number(),
                 static_cast<int>(m.command()), age_s);
  }
}

template <Release R>
void Px4BridgeNode<R>::take_inputs(std::int64_t now_ns) {
  take_px4(now_ns);
  take_mission(now_ns);
  msg::ActuatorCommand c;
  while (command_r_.take(c)) {
    if (c.agent_id() != static_cast<std::uint32_t>(id_)) {
      ++n_.other_ids;
      continue;
    }
    for (int k = 0; k < vehicle::kMaxRotors; ++k)
      omega_[static_cast<std::size_t>(k)] = c.rotor_speed_rad_s()[static_cast<std::size_t>(k)];
    if (const char* why = builder_->invalid_reason(omega_.data(), c.rotor_count())) {
      if (n_.commands_dropped++ % 100 == 0)
        spdlog::warn("agent command not sent ({}), {} so far", why, n_.commands_dropped);
      continue;
    }
    cmd_ = c;
    in_.command_seen = true;
    in_.command_rx_ns = now_ns;
    in_.agent_health = c.health();
  }
  msg::OnboardState a;
  while (arm_r_.take(a)) {
    if (a.agent_id() != static_cast<std::uint32_t>(id_)) continue;
    arm_ = a;
    have_arm_ = true;
    arm_rx_ns_ = now_ns;
  }
}

template <Release R>
bool Px4BridgeNode<R>::inputs_complete(const coflow::node::Tick& t) const {
  const auto us = static_cast<std::uint64_t>(t.now_ns / 1000);
  if (!in_.odometry_seen || odom_.timestamp_sample_us < us) return false;
  if (!in_.status_seen || in_.status.timestamp_us < us) return false;
  if (arm_dof_ > 0 && (!have_arm_ || arm_.step() < t.step)) return false;
  // The agent's answer to the previous tick (it answers tick k from our state of k).
  if (t.step > 0 && (!in_.command_seen || cmd_.step() + 1 < t.step)) return false;
  return true;
}

template <Release R>
std::string Px4BridgeNode<R>::missing_inputs(const coflow::node::Tick& t) const {
  std::string s =
      "odometry " +
      (in_.odometry_seen ? std::to_string(odom_.timestamp_sample_us) + " us" : std::string("none"));
  s += ", status " +
       (in_.status_seen ? std::to_string(in_.status.timestamp_us) + " us" : std::string("none"));
  s += ", arm state " + (have_arm_ ? std::to_string(arm_.step()) : std::string("none"));
  s += ", agent command " + (in_.command_seen ? std::to_string(cmd_.step()) : std::string("none"));
  s += " (tick " + std::to_string(t.step) + " at " + std::to_string(t.now_ns / 1000) + " us)";
  return s;
}

template <Release R>
void Px4BridgeNode<R>::send_vehicle_command(Px4Request r, std::uint64_t us) {
  if (r == Px4Request::kNone) return;
  const Px4Command c = r == Px4Request::kSetOffboard
                           ? io::set_offboard_command(in_.status)
                           : io::arm_command(in_.status, r == Px4Request::kArm);
  typename W::VehicleCommand m;
  if (!io::from_core(c, us, m)) return;
  vcmd_w_.write(m);
  ++n_.vehicle_commands_sent;
  spdlog::info("VEHICLE_COMMAND px4_bridge={} command={} param1={} to system {}", id_, c.command,
               c.param1, static_cast<int>(c.target_system));
}

template <Release R>
void Px4BridgeNode<R>::send_setpoints(std::uint64_t us) {
  for (int k = 0; k < vehicle::kMaxRotors; ++k)
    omega_[static_cast<std::size_t>(k)] = cmd_.rotor_speed_rad_s()[static_cast<std::size_t>(k)];
  if (motors_w_) {
    typename W::ActuatorMotors m;
    io::from_core(builder_->motors(omega_.data()), us, m);
    motors_w_->write(m);
  } else {
    typename W::VehicleThrustSetpoint th;
    typename W::VehicleTorqueSetpoint tq;
    io::from_core(builder_->thrust_torque(omega_.data()), us, th, tq);
    thrust_w_->write(th);
    torque_w_->write(tq);
  }
  ++n_.setpoints_sent;
}

template <Release R>
void Px4BridgeNode<R>::publish_onboard(const coflow::node::Tick& t, const ArmingOutput& out) {
  if (!in_.odometry_seen) return;  // nothing to say about the vehicle yet
  msg::OnboardState o;
  o.agent_id(static_cast<std::uint32_t>(id_));
  o.step(t.step);
  o.sample_time_ns(static_cast<std::uint64_t>(t.now_ns));
  o.position_m(dds::to_msg(estimate_.position_m));
  o.velocity_mps(dds::to_msg(estimate_.velocity_mps));
  o.orientation(dds::to_msg(estimate_.orientation));
  o.angular_velocity_rad_s(dds::to_msg(estimate_.angular_velocity_rad_s));
  std::uint8_t health = out.health;
  std::uint32_t faults = 0;
  if ((out.faults & fault::kPx4StatusStale) != 0) faults |= msg::HW_FAULT_PX4_STATUS_STALE;
  if ((out.faults & fault::kOdometryStale) != 0) faults |= msg::HW_FAULT_ODOMETRY_STALE;
  if ((out.faults & fault::kPx4Failsafe) != 0) faults |= msg::HW_FAULT_PX4_FAILSAFE;
  if ((out.faults & fault::kPx4InControl) != 0) faults |= msg::HW_FAULT_PX4_IN_CONTROL;
  if (dropped_since_state_) faults |= msg::HW_FAULT_PX4_SAMPLES_DROPPED;
  if (out.phase == ArmingPhase::kDisarmed || out.phase == ArmingPhase::kSwitchingToOffboard ||
      out.phase == ArmingPhase::kArming || out.phase == ArmingPhase::kDisarming) {
    faults |= msg::HW_NOT_FLYING;
  }
  dropped_since_state_ = false;
  if (arm_dof_ > 0) {
    const bool stale = !have_arm_ || clock_->arm_state_stale(t.now_ns, arm_rx_ns_);
    if (stale) {
      ++n_.arm_states_stale;
      faults |= msg::HW_FAULT_ARM_STATE_STALE;
      health = msg::HEALTH_FAULT;
    } else {
      o.joint_count(arm_.joint_count());
      o.joints_rad(arm_.joints_rad());
      o.joint_rates_rad_s(arm_.joint_rates_rad_s());
      faults |= arm_.hardware_faults();
      health = worse(health, arm_.health());
    }
  }
  o.health(health);
  o.hardware_faults(faults);
  onboard_w_.write(o);
  ++n_.onboard_published;
}

template <Release R>
void Px4BridgeNode<R>::log_transitions(const ArmingOutput& out, const coflow::node::Tick& t) {
  if (out.refusal != Refusal::kNone) {
    spdlog::warn("REFUSED px4_bridge={} {} t_ns={}", id_, to_string(out.refusal), t.now_ns);
    events_.push_back({{"t_ns", t.now_ns}, {"refused", to_string(out.refusal)}});
  }
  if (out.phase != logged_phase_ || out.health != logged_health_ || first_answer_) {
    spdlog::warn("PX4 px4_bridge={} phase={} health={} faults={} t_ns={} step={}", id_,
                 to_string(out.phase), static_cast<int>(out.health), out.faults, t.now_ns, t.step);
    events_.push_back({{"t_ns", t.now_ns},
                       {"step", t.step},
                       {"phase", to_string(out.phase)},
                       {"health", out.health},
                       {"faults", out.faults}});
    logged_phase_ = out.phase;
    logged_health_ = out.health;
    first_answer_ = false;
  }
}

template <Release R>
void Px4BridgeNode<R>::send_replies(const ArmingOutput& out) {
  for (int k = 0; k < out.reply_count; ++k) {
    const RequestReply& r = out.replies[static_cast<std::size_t>(k)];
    msg::MissionReply m;
    m.sample_time_ns(static_cast<std::uint64_t>(runtime::WallClock().now_ns()));
    m.sequence_number(r.sequence);
    m.agent_id(static_cast<std::uint32_t>(id_));
    m.command(r.command == OperatorCommand::kArm      ? msg::MISSION_ARM
              : r.command == OperatorCommand::kDisarm ? msg::MISSION_DISARM
                                                      : msg::MISSION_LAND);
    m.outcome(r.outcome == ReplyOutcome::kAccepted ? msg::MISSION_REPLY_ACCEPTED
              : r.outcome == ReplyOutcome::kDone   ? msg::MISSION_REPLY_DONE
                                                   : msg::MISSION_REPLY_REFUSED);
    if (r.outcome == ReplyOutcome::kRefused) m.reason(to_string(r.why));
    reply_w_.write(m);
    spdlog::info("MISSION_REPLY px4_bridge={} seq={} outcome={} reason='{}'", id_, r.sequence,
                 static_cast<int>(m.outcome()), m.reason());
  }
}

template <Release R>
bool Px4BridgeNode<R>::answer(const coflow::node::Tick& t) {
  in_.now_ns = t.now_ns;
  in_.px4_reads_setpoints =
      motors_w_ ? motors_w_->matched() > 0 : thrust_w_->matched() > 0 && torque_w_->matched() > 0;
  if (in_.odometry_seen)
    in_.landed = land_.update(t.now_ns, estimate_.position_m, estimate_.velocity_mps);
  const ArmingOutput out = arming_.step(in_);
  if (out.armed_event) land_.set_ground(estimate_.position_m.z());
  log_transitions(out, t);
  send_replies(out);
  const std::uint64_t us = clock_->stamp_us(t);
  // The setpoints and the command first, the proof of life last: a stand-in that has the
  // OffboardControlMode of a tick has (nearly always) the rest of it too.
  send_vehicle_command(out.send, us);
  if (out.publish_setpoints && in_.command_seen) send_setpoints(us);
  if (out.stream_offboard_mode) {
    typename W::OffboardControlMode m;
    if (io::from_core(offboard_flags(opt_.mode), us, m)) {
      mode_w_.write(m);
      ++n_.offboard_modes_sent;
    }
  }
  publish_onboard(t, out);
  return true;
}

template <Release R>
nlohmann::json Px4BridgeNode<R>::summary(const coflow::node::FollowStats& follow) const {
  nlohmann::json j;
  j["id"] = id_;
  j["clock"] = coflow::config::to_string(ctx_.layout().clock);
  j["px4_release"] = std::string(to_string(R));
  j["namespace"] = opt_.ns;
  j["mode"] = std::string(to_string(opt_.mode));
  follow.to_json(j);
  j["final_phase"] = to_string(arming_.phase());
  j["odometry_dropped"] = n_.odometry_dropped;
  j["status_dropped"] = n_.status_dropped;
  j["commands_dropped"] = n_.commands_dropped;
  j["other_ids"] = n_.other_ids;
  j["setpoints_sent"] = n_.setpoints_sent;
  j["offboard_modes_sent"] = n_.offboard_modes_sent;
  j["vehicle_commands_sent"] = n_.vehicle_commands_sent;
  j["onboard_published"] = n_.onboard_published;
  j["arm_states_stale"] = n_.arm_states_stale;
  j["requests_accepted"] = arming_.counters().requests_accepted;
  j["requests_refused"] = arming_.counters().requests_refused;
  j["attempts_failed"] = arming_.counters().attempts_failed;
  j["incompatible_qos"] =
      odometry_r_.stats().incompatible_qos.load() + status_r_.stats().incompatible_qos.load() +
      mode_w_.stats().incompatible_qos.load() + vcmd_w_.stats().incompatible_qos.load();
  j["events"] = events_;
  return j;
}

template class Px4BridgeNode<Release::kV1_14>;
template class Px4BridgeNode<Release::kV1_15>;
template class Px4BridgeNode<Release::kV1_16>;

int run_bridge(coflow::node::NodeContext& ctx, const BridgeOptions& options) {
  // The node's writers go with it: its last samples are acknowledged first (node_main does
  // the same for every other process).
  const auto run = [&ctx](auto& n) {
    const int rc = n.run();
    coflow::node::flush_writers(ctx);
    return rc;
  };
  switch (options.release) {
    case Release::kV1_14: {
      Px4BridgeNode<Release::kV1_14> n(ctx, options);
      return run(n);
    }
    case Release::kV1_15: {
      Px4BridgeNode<Release::kV1_15> n(ctx, options);
      return run(n);
    }
    case Release::kV1_16:
      break;
  }
  Px4BridgeNode<Release::kV1_16> n(ctx, options);
  return run(n);
}

}  // namespace coflow::px4::node
