#include "coflow/agent/node/agent_node.hpp"

#include <algorithm>
#include <cmath>

#include "coflow/agent/carry_forward.hpp"
#include "coflow/agent/node/adapter.hpp"
#include "coflow/agent/node/agent_settings.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/stats.hpp"

namespace coflow::agent {

namespace {
// Fault-set changes within a mode are logged at most this often (run clock), so that a
// flickering input cannot flood the log.
constexpr std::int64_t kFaultLogInterval_ns = 100'000'000;

FailsafeParams failsafe_params(const node::NodeContext& ctx, const InputPolicy& policy) {
  FailsafeParams p = load_failsafe(ctx.config_root());
  p.monitor_mocap = policy.watch_mocap;
  // Wall clock: brake from the last setpoint as of its receipt (failsafe.hpp); lockstep flies
  // setpoints as they came.
  p.brake_from_receipt = !ctx.layout().lockstep();
  return p;
}
}  // namespace

InputPolicy InputPolicy::of(const config::RunLayout& layout) {
  InputPolicy p;
  p.watch_mocap = layout.agents_watch_poses();
  p.peers_from_clock = layout.lockstep();
  p.onboard_from_clock = layout.onboard_in_tick();
  return p;
}

AgentNode::AgentNode(node::NodeContext& ctx)
    : ctx_(ctx),
      id_(ctx.options().id),
      n_(ctx.scenario().team.agents),
      policy_(InputPolicy::of(ctx.layout())),
      fp_(failsafe_params(ctx, policy_)),
      timing_(make_input_timing(ctx.layout(), fp_, n_, id_ - 1, ctx.run().control_rate_hz)),
      failsafe_(fp_, n_, id_ - 1),
      core_(load_agent_config(ctx.config_root(), ctx.scenario(), id_ - 1)),
      arm_dof_(ctx.scenario().manipulator.arm_dof),
      setpoint_r_(ctx.participant(), dds::kSetpointTopic, &ctx.waiter(),
                  node::setpoint_timing(ctx)),
      mission_r_(ctx.participant(), dds::kMissionTopic, &ctx.waiter()),
      state_w_(ctx.participant(), dds::kAgentStateTopic.of(ctx.options().id)),
      command_w_(ctx.participant(), dds::kCommandTopic.of(ctx.options().id)),
      peers_(n_),
      faults_logged_ns_(-kFaultLogInterval_ns) {
  // No reader where the tick's sample carries it: no deliveries wake this process. (A
  // reader of the onboard or peer topic receives every agent's samples, N per tick.)
  if (!policy_.onboard_from_clock) {
    onboard_r_ = std::make_unique<dds::Reader<decltype(dds::kOnboardTopic)>>(
        ctx.participant(), dds::kOnboardTopic.of(id_), &ctx.waiter());
  }
  if (!policy_.peers_from_clock) {
    // One topic per peer (each aircraft writes only its own: docs/security.md). Depth 4: a
    // fast peer's answer to tick k must not push out its k-1.
    for (int j = 1; j <= n_; ++j) {
      if (j == id_) continue;
      peers_r_.push_back(std::make_unique<dds::Reader<const decltype(dds::kAgentStateTopic)>>(
          ctx.participant(), dds::kAgentStateTopic.of(j), &ctx.waiter(),
          dds::QosTiming{2.0, 3.0, 10.0, 4}));
    }
  }
  // No pose reader when there is no stream to watch: no deliveries wake this process.
  if (policy_.watch_mocap) {
    mocap_r_ = std::make_unique<dds::Reader<decltype(dds::kMocapPoseTopic)>>(
        ctx.participant(), dds::kMocapPoseTopic.of(id_), &ctx.waiter());
  }
  pose_to_command_s_.reserve(1u << 16);
}

int AgentNode::run() {
  const node::FollowStats follow = node::follow_ticks(ctx_, *this);
  timing_->close_gaps();  // each input's silence until the run ended counts too
  node::write_text_file(ctx_.out_path(ctx_.name() + "_summary.json"), summary(follow).dump(2));
  spdlog::info("agent {} done after {} ticks ({})", id_, follow.answered,
               to_string(failsafe_.output().mode));
  return 0;
}

void AgentNode::take_tick(const msg::Clock& tick) {
  const auto now_ns = static_cast<std::int64_t>(tick.sample_time_ns());
  const auto own = static_cast<std::size_t>(id_ - 1);
  // The tick carries what the run layout puts in it, and nothing else: the onboard states
  // when the simulator is the lockstep onboard source (onboard_in_tick), the peers' answers
  // in lockstep (InputPolicy says the same, for which readers exist).
  if (own < tick.onboard().size()) {
    onboard_msg_ = tick.onboard()[own];
    have_onboard_ = true;
    // Exact, carried from nothing, so not settled.
    onboard_heard_ns_ = now_ns;
  }
  for (std::size_t i = 0; i < tick.team().size(); ++i) {
    const msg::TeamAnswer& a = tick.team()[i];
    if (i == own || !a.answered()) continue;
    const PeerSample s{adapter::target_of(a), adapter::mode_of(a.health())};
    if (peers_.put(static_cast<int>(i), a.step(), s, now_ns) == PeerSamples::Put::kOutOfRange) {
      ++dropped_other_ids_;
    }
  }
}

void AgentNode::take_inputs(std::int64_t now_ns) {
  if (setpoint_r_.take_latest(sp_msg_)) {
    // Each planner's stamps are its own computer's clock: settled apart (a standby's).
    const std::int64_t settled_ns =
        timing_->settle_setpoint(sp_msg_.planner_id(), sp_msg_.sample_time_ns(), now_ns);
    if (have_sp_) watch_setpoint(settled_ns);
    have_sp_ = true;
    fin_.setpoint_heard_ns = now_ns;
    fin_.setpoint_settled_ns = settled_ns;
    prev_sp_ = {adapter::from_msg(sp_msg_), settled_ns, sp_msg_.planner_id()};
  }
  msg::Mission mission;
  while (mission_r_.take(mission)) {
    adapter::apply_mission(mission, fin_.operator_hold, fin_.operator_land);
    spdlog::warn("MISSION agent={} seq={} command={}", id_, mission.sequence_number(),
                 static_cast<int>(mission.command()));
  }
  msg::OnboardState o;
  while (onboard_r_ && onboard_r_->take(o)) {  // our own topic: of our id only
    onboard_msg_ = o;
    have_onboard_ = new_onboard_ = true;
    onboard_heard_ns_ = now_ns;
    timing_->settle(InputStream::kOnboard, o.sample_time_ns(), now_ns);
  }
  msg::MocapPose pose;
  while (mocap_r_ && mocap_r_->take(pose)) {  // our own body's topic
    if (!pose.valid()) continue;
    own_pose_ = pose;
    have_pose_ = new_pose_ = true;
    fin_.mocap_heard_ns = now_ns;
    timing_->settle(InputStream::kPose, pose.sample_time_ns(), now_ns);
  }
  take_peers(now_ns);
}

void AgentNode::take_peers(std::int64_t now_ns) {
  msg::AgentState m;
  for (const auto& r : peers_r_) {
    while (r->take(m)) take_peer(m, now_ns);
  }
}

void AgentNode::take_peer(const msg::AgentState& m, std::int64_t now_ns) {
  // Each peer's topic carries its own samples only (the reader drops others, counted).
  const auto pid = m.agent_id();
  const PeerSample s{adapter::target_of(m), adapter::mode_of(m.health()),
                     static_cast<std::int64_t>(m.setpoint_step())};
  // An id outside the team never reaches the core.
  if (pid < 1 ||
      peers_.put(static_cast<int>(pid) - 1, m.step(), s, now_ns) == PeerSamples::Put::kOutOfRange) {
    ++dropped_other_ids_;
    return;
  }
  // Carried from when it would have come on the stream's fastest delivery; whether the
  // peer is fresh stays its raw receipt's (the buffer's), whatever its stamps say.
  timing_->settle_peer(static_cast<int>(pid) - 1, m.sample_time_ns(), now_ns);
}

bool AgentNode::inputs_complete(const node::Tick& t) const {
  if (!have_onboard_ || onboard_msg_.step() < t.step) return false;
  if (!have_sp_ || sp_msg_.step() < t.step) return false;
  // Exactly each peer's state of k-1 (a faster peer's k does not stand in for it).
  for (int i = 0; i < n_ && t.step > 0; ++i) {
    if (i != id_ - 1 && peers_.at_step(i, static_cast<std::int64_t>(t.step) - 1) == nullptr)
      return false;
  }
  return true;
}

std::string AgentNode::missing_inputs(const node::Tick& t) const {
  std::string s = "onboard " +
                  (have_onboard_ ? std::to_string(onboard_msg_.step()) : std::string("none")) +
                  ", setpoint " + (have_sp_ ? std::to_string(sp_msg_.step()) : std::string("none"));
  for (int i = 0; i < n_ && t.step > 0; ++i) {
    if (i != id_ - 1 && peers_.at_step(i, static_cast<std::int64_t>(t.step) - 1) == nullptr) {
      s += ", peer " + std::to_string(i + 1) + " at " + std::to_string(peers_.newest_step(i));
    }
  }
  return s;
}

void AgentNode::keep_alive() {
  state_w_.assert_liveliness();
  command_w_.assert_liveliness();
}

// The failsafe's view of its inputs this cycle.
void AgentNode::read_failsafe_inputs(const node::Tick& t) {
  fin_.now_ns = t.now_ns;
  fin_.at_ns = timing_->at_ns();
  fin_.setpoint = adapter::from_msg(sp_msg_);
  fin_.setpoint_step = have_sp_ ? static_cast<std::int64_t>(sp_msg_.step()) : -1;
  // The onboard hardware's own verdict (a flight-controller bridge's; the simulator's is
  // always OK). On the wall clock a bridge that went silent is a fault too: nothing carries
  // this agent's commands to the motors any more.
  fin_.onboard_health = have_onboard_ ? onboard_msg_.health() : msg::HEALTH_OK;
  if (have_onboard_ && timing_->onboard_silent(onboard_heard_ns_, t.now_ns)) {
    fin_.onboard_health = msg::HEALTH_FAULT;
  }
  // Whether an input is there is its age alone (lockstep: exactly the tick's; wall clock:
  // the newest sample's receipt), never DDS liveliness, whose leases flap on a lossy link.
  timing_->failsafe_peers(peers_, t, fin_);
}

void AgentNode::log_faults(const FailsafeOutput& fs, const node::Tick& t) {
  char names[96];
  if (fs.changed) {
    fault_names(fs.faults, names, sizeof names);
    // While braking on its own: the leader's setpoint step it brakes from (the team's last
    // common one), so that a log says whether the agents chose the same.
    spdlog::warn("FAILSAFE agent={} mode={} faults={} t_ns={} step={} setpoint_step={}{}", id_,
                 to_string(fs.mode), names, t.now_ns, t.step, fs.setpoint_step,
                 fs.self_braking ? " braking" : "");
    events_.push_back({{"t_ns", t.now_ns},
                       {"step", t.step},
                       {"mode", to_string(fs.mode)},
                       {"faults", names},
                       {"setpoint_step", fs.setpoint_step},
                       {"self_braking", fs.self_braking}});
  } else if (fs.faults != logged_faults_ && t.now_ns - faults_logged_ns_ >= kFaultLogInterval_ns) {
    // Same mode, other causes (holding at start-up for a peer, then for the leader): an
    // operator asking why the team will not go reads it here.
    fault_names(fs.faults, names, sizeof names);
    spdlog::info("agent {} still {}, faults now {} t_ns={} step={}", id_, to_string(fs.mode), names,
                 t.now_ns, t.step);
  } else {
    return;
  }
  logged_faults_ = fs.faults;
  faults_logged_ns_ = t.now_ns;
}

// The peers' formation targets the core uses this cycle.
void AgentNode::read_peer_targets(const node::Tick& t,
                                  const Eigen::Vector3d& centroid_velocity_mps) {
  for (int i = 0; i < n_; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    // As of the cycle's instant (the formation compares targets of one instant).
    in_.peer_valid[idx] =
        timing_->peer_target(peers_, i, t, fin_, centroid_velocity_mps, in_.peer_target_m[idx]);
  }
}

bool AgentNode::answer(const node::Tick& t) {
  const bool pose_cycle = new_pose_;
  const bool state_cycle = new_onboard_;
  new_pose_ = false;
  new_onboard_ = false;
  // The instant every input is carried to (wall: a cycle on a new onboard state, that
  // state's; input_timing.hpp).
  const std::int64_t at_ns = timing_->begin_cycle(t, state_cycle);
  if (ctx_.options().life > 1 && !rejoin(t)) return false;  // waits for its peers
  read_failsafe_inputs(t);
  const FailsafeOutput& fs = failsafe_.step(fin_, t.dt_s);
  log_faults(fs, t);
  if (!have_onboard_ || !fs.have_setpoint) return false;  // nothing to control from yet
  read_peer_targets(t, fs.setpoint.velocity_mps);
  in_.state = adapter::from_msg(onboard_msg_, arm_dof_);
  timing_->carry_state(in_.state);  // as of the cycle's instant (wall: from when it came)
  const Eigen::Vector3d pose_m = adapter::position_of(own_pose_);
  const std::int64_t pose_settled_ns = timing_->pose_settled_ns();
  const double pose_age = have_pose_
                              ? pose_age_s(own_pose_.exposure_time_ns(), own_pose_.sample_time_ns(),
                                           pose_settled_ns, at_ns)
                              : 0.0;
  const double max_carry_s =
      have_pose_
          ? pose_carry_s(pose_age_s(own_pose_.exposure_time_ns(), own_pose_.sample_time_ns(), 0, 0),
                         fp_.mocap_timeout_s, fin_.mocap_heard_ns, pose_settled_ns)
          : fp_.mocap_timeout_s;
  const bool pose_used = choose_position(have_pose_ ? &pose_m : nullptr, pose_age,
                                         in_.state.velocity_mps, fin_.mocap_heard_ns, t.now_ns,
                                         fp_.mocap_timeout_s, max_carry_s, in_.state.position_m);
  in_.setpoint = fs.setpoint;
  // The leader's setpoint as of the cycle's instant; a braking one is of it already.
  if (!fs.self_braking) timing_->carry_setpoint(in_.setpoint, fin_.setpoint_heard_ns);
  if (cycles_ == 0) core_.reset(in_.state);
  const ActuatorCommand c = core_.step(in_, core_dt_s(t));
  if (c.saturation_flags != 0) ++saturated_ticks_;
  publish(c, fs, t, pose_used);
  ++cycles_;
  if (pose_cycle && pose_used) {
    pose_to_command_s_.push_back(
        1e-9 * static_cast<double>(runtime::WallClock().now_ns() -
                                   static_cast<std::int64_t>(own_pose_.sample_time_ns())));
  }
  return true;
}

// Started again in flight: hold where the team is, not at the leader's setpoint (which may be
// braking far ahead), until the team's setpoint comes back to it. Where the team is: the
// centroid its peers' formation targets say (each target less its offset), followed while
// they brake to rest, so that every agent holds at one point; with no peer heard within
// kRejoinWait_ns, the centroid its own aircraft's state implies (its flight controller held
// it while we were gone). False while it waits for its peers.
bool AgentNode::rejoin(const node::Tick& t) {
  if (rejoined_ && !rejoining_) return true;
  // Its state first: the onboard state, its own pose where it watches one, and the leader's
  // setpoint (the team's mode); then its peers' (the formation), below.
  if (!have_onboard_ || !have_sp_ || (policy_.watch_mocap && !have_pose_)) return false;
  if (rejoined_ && failsafe_.output().mode == FlightMode::kNominal) {
    rejoining_ = false;
    return true;
  }
  if (rejoin_since_ns_ < 0) rejoin_since_ns_ = t.now_ns;
  const double yaw_rad = have_sp_ ? adapter::from_msg(sp_msg_).payload_yaw_rad : 0.0;
  const auto fresh_ns = static_cast<std::int64_t>(std::llround(fp_.peer_timeout_s * 1e9));
  std::array<Eigen::Vector3d, kMaxAgents> target_m{};
  std::array<bool, kMaxAgents> valid{};
  int heard = 0;
  for (int i = 0; i < n_; ++i) {
    if (i == id_ - 1) continue;
    if (const PeerSample* p = peers_.newest_fresh(i, t.now_ns, fresh_ns)) {
      target_m[static_cast<std::size_t>(i)] = p->target_m;
      valid[static_cast<std::size_t>(i)] = true;
      ++heard;
    }
  }
  if (!rejoined_ && heard < n_ - 1 && t.now_ns - rejoin_since_ns_ < kRejoinWait_ns) return false;
  CentroidSetpoint here;
  here.payload_yaw_rad = yaw_rad;
  if (core_.formation().centroid_of_targets(target_m, valid, yaw_rad, here.position_m)) {
    // the peers' targets say where the team is
  } else if (!rejoined_) {
    here.position_m = core_.centroid_of(adapter::from_msg(onboard_msg_, arm_dof_), yaw_rad);
  } else {
    return true;  // the peers went quiet: hold where we are holding
  }
  failsafe_.rejoin(here, t.now_ns);
  if (rejoined_) return true;
  rejoined_ = rejoining_ = true;
  spdlog::warn(
      "agent {}: started again (life {}): holding at the team's centroid ({:.3f}, "
      "{:.3f}, {:.3f}) from {}, until the team's setpoint comes to it t_ns={}",
      id_, ctx_.options().life, here.position_m.x(), here.position_m.y(), here.position_m.z(),
      heard > 0 ? std::to_string(heard) + " peers' targets" : std::string("its own state"),
      t.now_ns);
  events_.push_back({{"t_ns", t.now_ns},
                     {"step", t.step},
                     {"mode", "hold"},
                     {"faults", "rejoin"},
                     {"setpoint_step", -1},
                     {"self_braking", true}});
  return true;
}

// Lockstep: the tick's dt. Wall: the interval the onboard estimator's clock moved
// (carry_forward.hpp, EstimatorClock).
double AgentNode::core_dt_s(const node::Tick& t) {
  if (!have_onboard_) return t.dt_s;
  return timing_->core_dt_s(onboard_msg_.sample_time_ns(), onboard_heard_ns_, t);
}

void AgentNode::publish(const ActuatorCommand& c, const FailsafeOutput& fs, const node::Tick& t,
                        bool pose_used) {
  const std::uint8_t health = adapter::health_of(fs.mode);
  const auto t_ns = static_cast<std::uint64_t>(t.now_ns);
  // A vehicle not flying yet (disarmed on its stand, PX4 arming): the agent is fine (its
  // commands say OK, which arming needs), but its state says HOLD, so that the planner keeps
  // the team at the start until every vehicle flies.
  const bool not_flying =
      have_onboard_ && (onboard_msg_.hardware_faults() & msg::HW_NOT_FLYING) != 0;
  const std::uint8_t state_health =
      not_flying && health == msg::HEALTH_OK ? msg::HEALTH_HOLD : health;
  // The state's stamp is the instant its target is of, from which peers carry it. Wall
  // clock: at the topic's period, and at once when its health or the setpoint step it flies
  // changes (what its peers brake from if it is cut off: failsafe.hpp).
  const bool changed = states_sent_ == 0 || state_health != last_state_health_ ||
                       fs.setpoint_step != fin_.own_reported_step;
  if (timing_->state_due(t.now_ns, changed)) {
    msg::AgentState st =
        adapter::state_msg(c, static_cast<std::uint32_t>(id_), t.step,
                           static_cast<std::uint64_t>(timing_->at_ns()), state_health);
    st.setpoint_step(static_cast<std::uint64_t>(std::max<std::int64_t>(0, fs.setpoint_step)));
    state_w_.write(st);
    fin_.own_reported_step = fs.setpoint_step;
    timing_->state_sent(t.now_ns);
    last_state_health_ = state_health;
    ++states_sent_;
  }
  msg::ActuatorCommand cmd =
      adapter::to_msg(c, static_cast<std::uint32_t>(id_), t.step, t_ns, health);
  cmd.source_pose_time_ns(pose_used ? own_pose_.sample_time_ns() : 0);
  cmd.onboard_step(onboard_msg_.step());  // the wall-clock simulator waits for this one
  cmd.state_health(state_health);         // what the team sees of it (the lockstep clock's copy)
  command_w_.write(cmd);
}

std::uint64_t AgentNode::peers_dropped_invalid() const {
  std::uint64_t n = 0;
  for (const auto& r : peers_r_) n += r->stats().dropped_invalid.load();
  return n;
}

void AgentNode::watch_setpoint(std::int64_t settled_ns) {
  // How far the new setpoint lies from the previous one carried to its instant: the jump the
  // agent's reference takes (a change of planner included).
  const CentroidSetpoint now = adapter::from_msg(sp_msg_);
  const double dt_s = 1e-9 * static_cast<double>(settled_ns - prev_sp_.settled_ns);
  const Eigen::Vector3d expected =
      carry_forward(prev_sp_.setpoint.position_m, prev_sp_.setpoint.velocity_mps, dt_s, 1.0);
  setpoint_jump_max_m_ = std::max(setpoint_jump_max_m_, (now.position_m - expected).norm());
  if (sp_msg_.planner_id() != prev_sp_.planner_id) ++setpoint_source_changes_;
}

nlohmann::json AgentNode::summary(const node::FollowStats& follow) const {
  nlohmann::json j;
  j["id"] = id_;
  j["clock"] = ctx_.lockstep() ? "lockstep" : "wall";
  follow.to_json(j);
  j["saturated_ticks"] = saturated_ticks_;
  j["dropped_unknown_peer_ids"] = dropped_other_ids_;
  j["deadline_misses"] = setpoint_r_.stats().deadline_missed.load() +
                         (onboard_r_ ? onboard_r_->stats().deadline_missed.load() : 0);
  j["dropped_invalid"] = setpoint_r_.stats().dropped_invalid.load() +
                         (onboard_r_ ? onboard_r_->stats().dropped_invalid.load() : 0) +
                         peers_dropped_invalid() + mission_r_.stats().dropped_invalid.load() +
                         (mocap_r_ ? mocap_r_->stats().dropped_invalid.load() : 0);
  j["states_sent"] = states_sent_;
  j["setpoint_jump_max_m"] = setpoint_jump_max_m_;
  j["life"] = ctx_.options().life;
  std::uint64_t peer_restarts = 0;
  for (int i = 0; i < n_; ++i) peer_restarts += static_cast<std::uint64_t>(peers_.restarts(i));
  j["peer_restarts_seen"] = peer_restarts;
  j["setpoint_source_changes"] = setpoint_source_changes_;
  timing_->gaps_json(j);  // wall: each input's longest silence ("input_gaps")
  j["final_mode"] = to_string(failsafe_.output().mode);
  char names[96];
  j["final_faults"] = fault_names(failsafe_.output().faults, names, sizeof names);
  if (failsafe_.output().mode == FlightMode::kLand) {
    // Why it landed, as of the cycle it began to (the final faults are its peers' landing).
    j["land_cause"] =
        failsafe_.output().land_by_operator
            ? std::string("operator")
            : std::string(fault_names(failsafe_.output().land_faults, names, sizeof names));
  }
  j["failsafe_events"] = events_;
  if (!pose_to_command_s_.empty()) {
    j["pose_to_command_s"] = {{"count", pose_to_command_s_.size()},
                              {"p50", runtime::percentile(pose_to_command_s_, 0.50)},
                              {"p99", runtime::percentile(pose_to_command_s_, 0.99)},
                              {"max", runtime::percentile(pose_to_command_s_, 1.0)}};
  }
  return j;
}

}  // namespace coflow::agent
