#pragma once
// coflow_px4_bridge: one vehicle's flight controller on coflow's topics (issue #13).
//
//   coflow/agent/command --> ActuatorMotors or VehicleThrustSetpoint + VehicleTorqueSetpoint,
//                            OffboardControlMode with every cycle (rt/[ns/]fmu/in/...)
//   coflow/mission arm|disarm|land --> VehicleCommand (DO_SET_MODE offboard, ARM, DISARM),
//                            only then, through the core's state machine (offboard_arming.hpp);
//                            its answer (taken, done, refused and why) on coflow/mission/reply
//   rt/[ns/]fmu/out/vehicle_odometry + vehicle_status[_v1] --> coflow/agent/onboard (frames
//                            converted, bad samples dropped and counted), with the PX4 side's
//                            health, and the arm's joints and servo health from
//                            coflow/agent/arm_state
//
// Tick-driven like the agent (coflow/node/ticks.hpp). Lockstep: tick k is answered from
// PX4's odometry and status of tick k (the simulator's stand-in stamps them with the tick's
// time) and the agent's command of tick k-1: the bridge's own latency on hardware is one
// cycle too, and it keeps every tick's inputs exact. Wall clock: the newest of each. How it
// stamps and ages on either clock is picked once from the run layout (bridge_clock.hpp).
#include <memory>
#include <nlohmann/json.hpp>

#include "bridge_clock.hpp"
#include "bridge_options.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"
#include "coflow/px4/io/convert.hpp"
#include "coflow/px4/io/topics.hpp"
#include "coflow/px4/land_detector.hpp"
#include "coflow/px4/motor_map.hpp"
#include "coflow/px4/odometry.hpp"
#include "coflow/px4/offboard_arming.hpp"
#include "coflow/px4/setpoints.hpp"

namespace coflow::px4::node {

// What the bridge counts, for its summary and its log.
struct BridgeCounters {
  std::uint64_t odometry_dropped{0};  // NaN, unknown frame, out of range
  std::uint64_t status_dropped{0};    // a value the release does not define
  std::uint64_t commands_dropped{0};  // an agent command that cannot be sent
  std::uint64_t other_ids{0};         // commands or arm states of another agent
  std::uint64_t setpoints_sent{0};
  std::uint64_t offboard_modes_sent{0};
  std::uint64_t vehicle_commands_sent{0};
  std::uint64_t onboard_published{0};
  std::uint64_t arm_states_stale{0};  // cycles without a fresh arm state (arm_dof > 0)
};

template <Release R>
class Px4BridgeNode final : public coflow::node::TickSteps {
 public:
  Px4BridgeNode(coflow::node::NodeContext& ctx, const BridgeOptions& options);
  int run();

  void take_inputs(std::int64_t now_ns) override;
  bool inputs_complete(const coflow::node::Tick& t) const override;
  std::string missing_inputs(const coflow::node::Tick& t) const override;
  bool answer(const coflow::node::Tick& t) override;
  void keep_alive() override { onboard_w_.assert_liveliness(); }

 private:
  using W = io::Wire<R>;
  using P = io::Px4Topics<R>;
  void take_px4(std::int64_t now_ns);
  void take_mission(std::int64_t now_ns);
  void send_vehicle_command(Px4Request r, std::uint64_t stamp_us);
  void send_setpoints(std::uint64_t stamp_us);
  void publish_onboard(const coflow::node::Tick& t, const ArmingOutput& out);
  void log_transitions(const ArmingOutput& out, const coflow::node::Tick& t);
  void send_replies(const ArmingOutput& out);
  nlohmann::json summary(const coflow::node::FollowStats& follow) const;

  coflow::node::NodeContext& ctx_;
  const BridgeOptions opt_;
  const int id_;
  const int arm_dof_;
  const vehicle::RotorParams rotors_;
  MotorMap map_;
  std::unique_ptr<SetpointBuilder> builder_;
  std::unique_ptr<BridgeClock> clock_;
  OffboardArming arming_;
  LandDetector land_;

  dds::Reader<decltype(dds::kCommandTopic)> command_r_;
  dds::Reader<decltype(dds::kMissionTopic)> mission_r_;
  dds::Reader<decltype(dds::kArmStateTopic)> arm_r_;
  dds::Writer<decltype(dds::kOnboardTopic)> onboard_w_;
  dds::Writer<decltype(dds::kMissionReplyTopic)> reply_w_;

  dds::Reader<typename P::VehicleOdometry> odometry_r_;
  dds::Reader<typename P::VehicleStatus> status_r_;
  dds::Writer<typename P::OffboardControlMode> mode_w_;
  dds::Writer<typename P::VehicleCommand> vcmd_w_;
  std::unique_ptr<dds::Writer<typename P::ActuatorMotors>> motors_w_;
  std::unique_ptr<dds::Writer<typename P::VehicleThrustSetpoint>> thrust_w_;
  std::unique_ptr<dds::Writer<typename P::VehicleTorqueSetpoint>> torque_w_;

  ArmingInputs in_;
  Px4Odometry odom_;
  OnboardEstimate estimate_;
  msg::ActuatorCommand cmd_;
  msg::OnboardState arm_;
  bool have_arm_{false};
  std::int64_t arm_rx_ns_{0};
  bool dropped_since_state_{false};  // a PX4 sample dropped since the last onboard state
  std::array<double, vehicle::kMaxRotors> omega_{};

  BridgeCounters n_;
  ArmingPhase logged_phase_{ArmingPhase::kNoPx4};
  std::uint8_t logged_health_{255};
  bool first_answer_{true};
  nlohmann::json events_ = nlohmann::json::array();
};

// Runs the bridge for the release chosen on the command line.
int run_bridge(coflow::node::NodeContext& ctx, const BridgeOptions& options);

}  // namespace coflow::px4::node
