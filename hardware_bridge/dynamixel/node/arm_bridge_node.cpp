#include "arm_bridge_node.hpp"

#include "coflow/dynamixel/io/arm_servos_loader.hpp"
#include "coflow/dynamixel/io/serial_port.hpp"

namespace coflow::dynamixel::node {

namespace {

ArmServoConfig config_of(const coflow::node::NodeContext& ctx) {
  const auto c = io::load_arm_servos(ctx.config_root(), ctx.scenario().manipulator);
  if (!c) throw coflow::node::BadInput("coflow_arm_bridge: the scenario has no arm_servos section");
  return *c;
}

}  // namespace

ArmBridgeNode::ArmBridgeNode(coflow::node::NodeContext& ctx)
    : ctx_(ctx),
      id_(ctx.options().id),
      config_(config_of(ctx)),
      command_r_(ctx.participant(), dds::kCommandTopic.of(ctx.options().id), &ctx.waiter()),
      state_w_(ctx.participant(), dds::kArmStateTopic.of(ctx.options().id)) {
  try {
    arm_ = std::make_unique<io::ArmBus>(config_);
  } catch (const io::SerialError& e) {
    throw coflow::node::BadInput(std::string("coflow_arm_bridge: arm_servos.port: ") + e.what());
  }
  int bad = -1;
  if (!arm_->check_models(bad)) {
    // A servo that does not answer now may later: reported as a fault, not a refusal to start.
    spdlog::warn("arm servo of joint {} (id {}) did not answer the ping or is not a {}", bad,
                 bad >= 0 ? static_cast<int>(config_.ids[static_cast<std::size_t>(bad)]) : -1,
                 config_.model->name);
  }
  if (!arm_->enable_torque(true)) spdlog::warn("torque enable not acknowledged by every servo");
  spdlog::info("arm bridge {}: {} servos on {} at {} bit/s", id_, config_.joint_count, config_.port,
               config_.baud);
}

int ArmBridgeNode::run() {
  const coflow::node::FollowStats follow = coflow::node::follow_ticks(ctx_, *this);
  arm_->enable_torque(false);
  coflow::node::write_text_file(ctx_.out_path(ctx_.name() + "_summary.json"),
                                summary(follow).dump(2));
  spdlog::info("arm bridge {} done after {} ticks", id_, follow.answered);
  return 0;
}

void ArmBridgeNode::take_inputs(std::int64_t) {
  msg::ActuatorCommand c;
  while (command_r_.take(c)) {
    if (c.agent_id() != static_cast<std::uint32_t>(id_)) continue;
    cmd_ = c;
    have_cmd_ = true;
  }
}

bool ArmBridgeNode::inputs_complete(const coflow::node::Tick& t) const {
  return t.step == 0 || (have_cmd_ && cmd_.step() + 1 >= t.step);
}

std::string ArmBridgeNode::missing_inputs(const coflow::node::Tick&) const {
  return "agent command " + (have_cmd_ ? std::to_string(cmd_.step()) : std::string("none"));
}

std::uint64_t ArmBridgeNode::dropped_replies() const {
  std::uint64_t n = 0;
  for (int k = 0; k < config_.joint_count; ++k) {
    const io::ServoCounters& s = arm_->bus().servo(k);
    n += s.bad_crc + s.malformed + s.timeouts;
  }
  return n;
}

bool ArmBridgeNode::answer(const coflow::node::Tick& t) {
  // Goals first (clamped to the joint limits inside ArmBus before anything is sent), then
  // this cycle's positions.
  if (have_cmd_ && cmd_.joint_count() == config_.joint_count)
    arm_->send_goals(cmd_.joint_command_rad().data());
  arm_->read_positions(joints_.data(), valid_.data());
  msg::OnboardState s;
  s.agent_id(static_cast<std::uint32_t>(id_));
  s.step(t.step);
  s.sample_time_ns(static_cast<std::uint64_t>(t.now_ns));
  s.orientation().w(1.0);
  const int n = config_.joint_count;
  s.joint_count(static_cast<std::uint8_t>(n));
  const double dt_s = have_last_ ? 1e-9 * static_cast<double>(t.now_ns - last_ns_) : 0.0;
  bool all_valid = true;
  for (int j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (!valid_[k]) {
      // No reading: the last one stands (finite), and the health says so.
      all_valid = false;
      joints_[k] = last_joints_[k];
    }
    rates_[k] = have_last_ && dt_s > 0.0 && valid_[k] ? (joints_[k] - last_joints_[k]) / dt_s : 0.0;
    s.joints_rad()[k] = joints_[k];
    s.joint_rates_rad_s()[k] = rates_[k];
    last_joints_[k] = joints_[k];
  }
  have_last_ = true;
  last_ns_ = t.now_ns;
  std::uint32_t faults = 0;
  std::uint8_t health = arm_->health();
  if (health != msg::HEALTH_OK) faults |= msg::HW_FAULT_SERVO_NOT_ANSWERING;
  const std::uint64_t dropped = dropped_replies();
  if (dropped != dropped_seen_) {
    faults |= msg::HW_FAULT_SERVO_REPLY_DROPPED;
    ++dropped_cycles_;
    dropped_seen_ = dropped;
  }
  // A joint without a reading this cycle is not a state to control from.
  if (!all_valid) health = msg::HEALTH_FAULT;
  if (health != msg::HEALTH_OK) ++fault_cycles_;
  s.health(health);
  s.hardware_faults(faults);
  state_w_.write(s);
  ++states_;
  if (health != logged_health_) {
    spdlog::warn("ARM arm_bridge={} health={} faults={} dropped_replies={} t_ns={}", id_,
                 static_cast<int>(health), faults, dropped, t.now_ns);
    events_.push_back(
        {{"t_ns", t.now_ns}, {"health", health}, {"faults", faults}, {"dropped_replies", dropped}});
    logged_health_ = health;
  }
  return true;
}

nlohmann::json ArmBridgeNode::summary(const coflow::node::FollowStats& follow) const {
  nlohmann::json j;
  j["id"] = id_;
  follow.to_json(j);
  j["states_published"] = states_;
  j["fault_cycles"] = fault_cycles_;
  j["cycles_with_dropped_replies"] = dropped_cycles_;
  j["final_health"] = arm_->health();
  j["goals_sent"] = arm_->counters().goals_sent;
  j["goals_rejected"] = arm_->counters().goals_rejected;
  j["joints_clamped"] = arm_->counters().joints_clamped;
  j["readings_out_of_range"] = arm_->counters().readings_out_of_range;
  nlohmann::json servos = nlohmann::json::array();
  for (int k = 0; k < config_.joint_count; ++k) {
    const io::ServoCounters& c = arm_->bus().servo(k);
    servos.push_back({{"id", config_.ids[static_cast<std::size_t>(k)]},
                      {"replies", c.replies},
                      {"timeouts", c.timeouts},
                      {"bad_crc", c.bad_crc},
                      {"malformed", c.malformed},
                      {"error_status", c.error_status},
                      {"answering", c.answering}});
  }
  j["servos"] = servos;
  j["stray_packets"] = arm_->bus().bus().stray_packets;
  j["events"] = events_;
  return j;
}

}  // namespace coflow::dynamixel::node
