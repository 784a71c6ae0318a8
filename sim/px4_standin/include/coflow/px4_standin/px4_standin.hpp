#pragma once
// A model of PX4's side of offboard control, for the simulator to speak PX4 instead of coflow
// (issue #13): pure, time passed in. It holds what PX4's commander decides -- mode, arming,
// failsafe -- not PX4's controllers; the simulator applies the motor or thrust/torque
// setpoints itself while control() says offboard, and its own hold/land behaviour otherwise.
//
// The rules modelled (PX4 docs, offboard mode; commander parameters with PX4's defaults):
//  - the offboard signal is "present" while OffboardControlMode arrives at least every
//    COM_OF_LOSS_T (1.0 s); a switch to OFFBOARD is accepted only after the signal has been
//    present for more than 1 s, otherwise it is temporarily rejected;
//  - arming only on a VehicleCommand (never by itself), when the pre-flight checks pass (and,
//    in OFFBOARD, the signal is present);
//  - offboard loss: armed in OFFBOARD and no signal for COM_OF_LOSS_T -> failsafe, to the mode
//    COM_OBL_RC_ACT names (0 Position (default), 4 Land, 5 Hold); the vehicle stays there until
//    a mode is commanded again or the signal returns (then OFFBOARD again, as real PX4 1.16
//    did when its Agent came back);
//  - disarm on command only when landed (or forced with param2 21196); auto-disarm after
//    COM_DISARM_LAND (2 s) landed after a take-off, or COM_DISARM_PRFLT (10 s) without one;
//  - commands for another system id are ignored;
// and what real PX4 SITL showed (tests/hardware_bridge/px4_sitl_test.cpp, docs/hardware.md
// "First flight"): it boots in Hold (AUTO_LOITER: no RC, no position mode); its pre-flight
// checks fail while the chosen mode is offboard without a signal; the disarm after a
// failsafe landing ends the failsafe and returns to the chosen mode.
// A stand-in's simplifications (docs/hardware.md): no RC, no estimator checks, no geofence.

#include <cstdint>

#include "coflow/px4/px4_types.hpp"
#include "coflow/px4/release.hpp"

namespace coflow::sim {

enum class OffboardLossAction : std::uint8_t {
  kPosition,  // COM_OBL_RC_ACT 0 (PX4's default)
  kLand,      // 4
  kHold,      // 5
};

struct Px4StandInParams {
  px4::Release release{px4::Release::kV1_16};
  double com_of_loss_t_s{1.0};        // [s] COM_OF_LOSS_T
  double offboard_signal_min_s{1.0};  // [s] signal needed before OFFBOARD is accepted
  OffboardLossAction loss_action{OffboardLossAction::kPosition};  // COM_OBL_RC_ACT
  double com_disarm_land_s{2.0};                                  // [s] COM_DISARM_LAND (<= 0: off)
  double com_disarm_prflt_s{10.0};  // [s] COM_DISARM_PRFLT (<= 0: off)
  bool pre_flight_checks_pass{true};
  std::uint8_t system_id{1};  // MAV_SYS_ID
  std::uint8_t component_id{1};
};

// VehicleCommandAck results (VEHICLE_CMD_RESULT_*), plus "not addressed to this vehicle".
enum class Px4CommandResult : std::uint8_t {
  kAccepted = 0,
  kTemporarilyRejected = 1,
  kDenied = 2,
  kUnsupported = 3,
  kNotForUs = 255,
};

// What drives the motors now.
enum class StandInControl : std::uint8_t {
  kStopped,               // disarmed
  kOffboardMotors,        // ActuatorMotors (direct_actuator)
  kOffboardThrustTorque,  // VehicleThrustSetpoint + VehicleTorqueSetpoint
  kHold,  // PX4 holds position (Position, Hold, or offboard without a setpoint kind)
  kLand,  // PX4 lands
};

class Px4StandIn {
 public:
  explicit Px4StandIn(const Px4StandInParams& p = {});

  void on_offboard_control_mode(std::int64_t now_ns, const px4::OffboardModeFlags& flags);
  Px4CommandResult on_vehicle_command(std::int64_t now_ns, const px4::Px4Command& c);
  // Advances failsafes and auto-disarm; `landed` from the simulator's truth.
  void step(std::int64_t now_ns, bool landed);

  px4::Px4Status status(std::int64_t now_ns) const;
  StandInControl control(std::int64_t now_ns) const;
  bool armed() const { return armed_; }
  std::uint8_t nav_state() const { return nav_state_; }
  bool failsafe() const { return failsafe_; }
  bool offboard_signal_present(std::int64_t now_ns) const;
  std::uint64_t offboard_losses() const { return offboard_losses_; }
  std::int64_t last_failsafe_ns() const { return failsafe_ns_; }

 private:
  Px4CommandResult set_mode(std::int64_t now_ns, const px4::Px4Command& c);
  Px4CommandResult arm_disarm(std::int64_t now_ns, const px4::Px4Command& c);
  void enter(std::uint8_t nav_state, bool failsafe, std::int64_t now_ns);
  void disarm();
  bool checks_pass(std::int64_t now_ns) const;
  static std::int64_t ns(double s) { return static_cast<std::int64_t>(s * 1e9); }

  Px4StandInParams p_;
  bool armed_{false};
  std::uint8_t nav_state_;
  std::uint8_t user_intention_;
  bool failsafe_{false};
  bool loss_failsafe_{false};  // the failsafe is the offboard loss's
  std::int64_t failsafe_ns_{-1};
  std::uint64_t offboard_losses_{0};
  bool signal_seen_{false};
  std::int64_t signal_last_ns_{0};
  std::int64_t signal_since_ns_{0};
  px4::OffboardModeFlags flags_{};
  bool landed_{true};
  std::int64_t landed_since_ns_{0};
  std::int64_t armed_ns_{0};
  bool taken_off_{false};
};

}  // namespace coflow::sim
