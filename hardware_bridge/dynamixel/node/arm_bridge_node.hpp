#pragma once
// coflow_arm_bridge: one agent's arm servos (DYNAMIXEL Protocol 2.0, the scenario's
// `arm_servos` section) on coflow's topics (issue #13).
//
//   coflow/agent/command (joint_command_rad) --> joint limits --> sync write of goal positions
//   sync read of present positions --> coflow/agent/arm_state (joints, rates, the bus's health)
//
// The flight-controller bridge folds arm_state into the agent's onboard state, so a servo that
// stops answering, and replies dropped for a wrong CRC, a malformed packet or a time-out, reach
// the agent's health (OnboardState.health, hardware_faults). A tick-driven process
// (coflow/node/ticks.hpp): on hardware the wall clock at the control rate.
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/dds/endpoints.hpp"
#include "coflow/dynamixel/io/arm_bus.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"

namespace coflow::dynamixel::node {

class ArmBridgeNode final : public coflow::node::TickSteps {
 public:
  explicit ArmBridgeNode(coflow::node::NodeContext& ctx);
  int run();

  void take_inputs(std::int64_t now_ns) override;
  bool inputs_complete(const coflow::node::Tick& t) const override;
  std::string missing_inputs(const coflow::node::Tick& t) const override;
  bool answer(const coflow::node::Tick& t) override;
  void keep_alive() override { state_w_.assert_liveliness(); }

 private:
  std::uint64_t dropped_replies() const;  // bad CRC + malformed + time-outs, all servos
  nlohmann::json summary(const coflow::node::FollowStats& follow) const;

  coflow::node::NodeContext& ctx_;
  const int id_;
  const ArmServoConfig config_;
  std::unique_ptr<io::ArmBus> arm_;
  dds::Reader<decltype(dds::kCommandTopic)> command_r_;
  dds::Writer<decltype(dds::kArmStateTopic)> state_w_;

  msg::ActuatorCommand cmd_;
  bool have_cmd_{false};
  std::array<double, kMaxJoints> joints_{}, last_joints_{}, rates_{};
  std::array<bool, kMaxJoints> valid_{};
  bool have_last_{false};
  std::int64_t last_ns_{0};
  std::uint64_t dropped_seen_{0};
  std::uint8_t logged_health_{255};
  std::uint64_t states_{0}, fault_cycles_{0}, dropped_cycles_{0};
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace coflow::dynamixel::node
