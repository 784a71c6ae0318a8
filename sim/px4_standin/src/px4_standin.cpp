#include "coflow/px4_standin/px4_standin.hpp"

#include <cmath>

#include "coflow/px4/constants.hpp"

namespace coflow::sim {

namespace nav = px4::nav;
namespace cmd = px4::cmd;

Px4StandIn::Px4StandIn(const Px4StandInParams& p)
    : p_(p), nav_state_(nav::kAutoLoiter), user_intention_(nav::kAutoLoiter) {}

bool Px4StandIn::offboard_signal_present(std::int64_t now_ns) const {
  return signal_seen_ && now_ns - signal_last_ns_ <= ns(p_.com_of_loss_t_s);
}

void Px4StandIn::on_offboard_control_mode(std::int64_t now_ns, const px4::OffboardModeFlags& f) {
  if (!offboard_signal_present(now_ns)) signal_since_ns_ = now_ns;  // a new stream starts
  signal_seen_ = true;
  signal_last_ns_ = now_ns;
  flags_ = f;
  // 1.14 has no direct_actuator flag: the io layer never sets it there; refuse it if it does.
  if (p_.release == px4::Release::kV1_14) flags_.direct_actuator = false;
}

void Px4StandIn::enter(std::uint8_t nav_state, bool failsafe, std::int64_t now_ns) {
  nav_state_ = nav_state;
  failsafe_ = failsafe;
  if (failsafe) {
    failsafe_ns_ = now_ns;
  } else {
    user_intention_ = nav_state;
  }
}

void Px4StandIn::disarm() {
  armed_ = false;
  taken_off_ = false;
  // Real PX4 (1.14-1.16, SITL): a failsafe ends with the disarm and the vehicle is back in
  // the mode the user chose (offboard, after an offboard loss), signal or not.
  if (failsafe_) {
    failsafe_ = false;
    loss_failsafe_ = false;
    nav_state_ = user_intention_;
  }
}

bool Px4StandIn::checks_pass(std::int64_t now_ns) const {
  // Real PX4 fails its arming checks while the chosen mode, offboard, has no signal.
  return p_.pre_flight_checks_pass &&
         !(user_intention_ == nav::kOffboard && !offboard_signal_present(now_ns));
}

Px4CommandResult Px4StandIn::set_mode(std::int64_t now_ns, const px4::Px4Command& c) {
  if (std::lround(c.param1) != std::lround(cmd::kBaseModeCustomEnabled))
    return Px4CommandResult::kUnsupported;
  const long main = std::lround(c.param2);
  if (main == std::lround(cmd::kMainModeOffboard)) {
    if (!offboard_signal_present(now_ns) ||
        now_ns - signal_since_ns_ <= ns(p_.offboard_signal_min_s))
      return Px4CommandResult::kTemporarilyRejected;
    enter(nav::kOffboard, false, now_ns);
    return Px4CommandResult::kAccepted;
  }
  if (main == std::lround(cmd::kMainModePosition)) {
    enter(nav::kPosition, false, now_ns);
    return Px4CommandResult::kAccepted;
  }
  if (main == std::lround(cmd::kMainModeAuto)) {
    const long sub = std::lround(c.param3);
    if (sub == std::lround(cmd::kAutoSubModeLoiter)) {
      enter(nav::kAutoLoiter, false, now_ns);
      return Px4CommandResult::kAccepted;
    }
    if (sub == std::lround(cmd::kAutoSubModeLand)) {
      enter(nav::kAutoLand, false, now_ns);
      return Px4CommandResult::kAccepted;
    }
  }
  return Px4CommandResult::kUnsupported;
}

Px4CommandResult Px4StandIn::arm_disarm(std::int64_t now_ns, const px4::Px4Command& c) {
  const long action = std::lround(c.param1);
  if (action == 1) {
    if (armed_) return Px4CommandResult::kAccepted;
    if (!checks_pass(now_ns)) return Px4CommandResult::kDenied;
    if (nav_state_ == nav::kOffboard && !offboard_signal_present(now_ns))
      return Px4CommandResult::kDenied;
    armed_ = true;
    armed_ns_ = now_ns;
    taken_off_ = false;
    return Px4CommandResult::kAccepted;
  }
  if (action == 0) {
    if (!armed_) return Px4CommandResult::kAccepted;
    const bool forced = std::lround(c.param2) == std::lround(cmd::kForceDisarmMagic);
    if (!landed_ && !forced) return Px4CommandResult::kDenied;
    disarm();
    return Px4CommandResult::kAccepted;
  }
  return Px4CommandResult::kUnsupported;
}

Px4CommandResult Px4StandIn::on_vehicle_command(std::int64_t now_ns, const px4::Px4Command& c) {
  if (c.target_system != p_.system_id && c.target_system != 0) return Px4CommandResult::kNotForUs;
  if (c.command == cmd::kDoSetMode) return set_mode(now_ns, c);
  if (c.command == cmd::kComponentArmDisarm) return arm_disarm(now_ns, c);
  return Px4CommandResult::kUnsupported;
}

void Px4StandIn::step(std::int64_t now_ns, bool landed) {
  if (landed && !landed_) landed_since_ns_ = now_ns;
  landed_ = landed;
  if (!armed_) return;
  if (!landed) taken_off_ = true;
  if (failsafe_ && loss_failsafe_ && user_intention_ == nav::kOffboard &&
      offboard_signal_present(now_ns)) {
    // Real PX4 1.16 (SITL, COM_OBL_RC_ACT Land): the signal back in the air (the Agent
    // restarted) ended the failsafe, and the vehicle was in OFFBOARD again.
    loss_failsafe_ = false;
    enter(nav::kOffboard, false, now_ns);
  }
  if (nav_state_ == nav::kOffboard && !offboard_signal_present(now_ns)) {
    ++offboard_losses_;
    loss_failsafe_ = true;
    const std::uint8_t to = p_.loss_action == OffboardLossAction::kLand   ? nav::kAutoLand
                            : p_.loss_action == OffboardLossAction::kHold ? nav::kAutoLoiter
                                                                          : nav::kPosition;
    enter(to, true, now_ns);
  }
  if (landed) {
    // PX4's two auto-disarm timers (COM_DISARM_LAND, COM_DISARM_PRFLT) end the same way.
    const bool land_timeout = taken_off_ && p_.com_disarm_land_s > 0.0 &&
                              now_ns - landed_since_ns_ >= ns(p_.com_disarm_land_s);
    const bool preflight_timeout = !taken_off_ && p_.com_disarm_prflt_s > 0.0 &&
                                   now_ns - armed_ns_ >= ns(p_.com_disarm_prflt_s);
    if (land_timeout || preflight_timeout) disarm();
  }
}

px4::Px4Status Px4StandIn::status(std::int64_t now_ns) const {
  px4::Px4Status s;
  s.timestamp_us = static_cast<std::uint64_t>(now_ns / 1000);
  s.arming = armed_ ? px4::ArmingState::kArmed : px4::ArmingState::kDisarmed;
  s.nav_state = nav_state_;
  s.nav_state_user_intention = user_intention_;
  s.failsafe = failsafe_;
  s.pre_flight_checks_pass = checks_pass(now_ns);
  s.system_id = p_.system_id;
  s.component_id = p_.component_id;
  return s;
}

StandInControl Px4StandIn::control(std::int64_t now_ns) const {
  if (!armed_) return StandInControl::kStopped;
  switch (nav_state_) {
    case nav::kOffboard:
      if (offboard_signal_present(now_ns) && flags_.direct_actuator)
        return StandInControl::kOffboardMotors;
      if (offboard_signal_present(now_ns) && flags_.thrust_and_torque)
        return StandInControl::kOffboardThrustTorque;
      return StandInControl::kHold;
    case nav::kAutoLand:
      return StandInControl::kLand;
    default:
      return StandInControl::kHold;
  }
}

}  // namespace coflow::sim
