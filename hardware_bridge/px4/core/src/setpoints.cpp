#include "coflow/px4/setpoints.hpp"

#include <cmath>
#include <limits>

#include "coflow/px4/rotor_normalisation.hpp"

namespace coflow::px4 {

std::optional<ControlMode> parse_control_mode(std::string_view text) {
  if (text == "direct_actuator") return ControlMode::kDirectActuator;
  if (text == "thrust_torque") return ControlMode::kThrustTorque;
  return std::nullopt;
}

std::string_view to_string(ControlMode m) {
  return m == ControlMode::kDirectActuator ? "direct_actuator" : "thrust_torque";
}

OffboardModeFlags offboard_flags(ControlMode m) {
  OffboardModeFlags f;
  f.direct_actuator = m == ControlMode::kDirectActuator;
  f.thrust_and_torque = m == ControlMode::kThrustTorque;
  return f;
}

const char* control_mode_problem(Release r, ControlMode m) {
  if (m == ControlMode::kDirectActuator && !supports_direct_actuator(r))
    return "direct actuator control needs PX4 1.15 or later (1.14 has no direct_actuator flag)";
  return nullptr;
}

SetpointBuilder::SetpointBuilder(const vehicle::RotorParams& rotors, const MotorMap& map)
    : rotors_(rotors), map_(map), mixer_(rotors), normaliser_(rotors) {}

const char* SetpointBuilder::invalid_reason(const double* omega, int count) const {
  if (count != rotors_.count) return "command: rotor count differs from the airframe's";
  for (int k = 0; k < count; ++k) {
    if (!std::isfinite(omega[k])) return "command: rotor speed not finite";
    if (omega[k] < 0.0 || omega[k] > 1.5 * rotors_.omega_max_rad_s)
      return "command: rotor speed out of range";
  }
  return nullptr;
}

MotorSetpoint SetpointBuilder::motors(const double* omega) const {
  MotorSetpoint sp;
  sp.control.fill(std::numeric_limits<float>::quiet_NaN());
  for (int k = 0; k < map_.count; ++k) {
    const auto i = static_cast<std::size_t>(map_.px4_of_coflow[static_cast<std::size_t>(k)]);
    sp.control[i] = static_cast<float>(relative_thrust(omega[k], rotors_));
  }
  return sp;
}

ThrustTorqueSetpoint SetpointBuilder::thrust_torque(const double* omega, bool* saturated) const {
  vehicle::VectorR w(rotors_.count);
  for (int k = 0; k < rotors_.count; ++k) w[k] = omega[k];
  const Eigen::Vector4d wrench = mixer_.wrench_from_speeds(w);  // [T N, Mx, My, Mz N m; FLU]
  return normaliser_.normalise(wrench[0], wrench.tail<3>(), saturated);
}

}  // namespace coflow::px4
