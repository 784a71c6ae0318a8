#pragma once
// coflow's actuator command (rotor speeds, coflow's rotor order) -> what the bridge sends PX4,
// in one of two modes:
//  - direct actuator: ActuatorMotors, each rotor's relative thrust (rotor_normalisation.hpp)
//    at PX4's motor index (motor_map.hpp); PX4 1.15+ only, and only on a vehicle whose spins
//    are coflow's; unused motor slots are NaN (stopped);
//  - thrust and torque: the wrench the rotor speeds make in steady state (coflow's allocation,
//    vehicle::Mixer::wrench_from_speeds), normalised for PX4's allocator
//    (wrench_normalisation.hpp); PX4 allocates it to its motors, whatever their spins.

#include <optional>
#include <string_view>

#include "coflow/px4/motor_map.hpp"
#include "coflow/px4/px4_types.hpp"
#include "coflow/px4/release.hpp"
#include "coflow/px4/wrench_normalisation.hpp"
#include "coflow/vehicle/mixer.hpp"

namespace coflow::px4 {

enum class ControlMode : std::uint8_t { kDirectActuator, kThrustTorque };

// "direct_actuator" or "thrust_torque".
std::optional<ControlMode> parse_control_mode(std::string_view text);
std::string_view to_string(ControlMode m);

// The OffboardControlMode flags for a mode (the io layer maps them to each release's fields).
OffboardModeFlags offboard_flags(ControlMode m);

// Why mode `m` cannot be flown on release `r`, or nullptr: direct actuator control needs 1.15+.
// (Thrust and torque on 1.14 work only with the topics added to PX4's dds_topics.yaml: a
// note for the operator, not a refusal.)
const char* control_mode_problem(Release r, ControlMode m);

class SetpointBuilder {
 public:
  // For kDirectActuator `map` must be the result of a successful make_motor_map().
  SetpointBuilder(const vehicle::RotorParams& rotors, const MotorMap& map);

  // Why `omega_rad_s` (count values) cannot be sent, or nullptr: wrong count, non-finite,
  // negative or far above omega_max (1.5x: a command, not noise).
  const char* invalid_reason(const double* omega_rad_s, int count) const;
  // Preconditions: invalid_reason(...) == nullptr.
  MotorSetpoint motors(const double* omega_rad_s) const;
  ThrustTorqueSetpoint thrust_torque(const double* omega_rad_s, bool* saturated = nullptr) const;

  const WrenchNormaliser& normaliser() const { return normaliser_; }

 private:
  vehicle::RotorParams rotors_;
  MotorMap map_;
  vehicle::Mixer mixer_;
  WrenchNormaliser normaliser_;
};

}  // namespace coflow::px4
