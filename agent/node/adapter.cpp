#include "coflow/agent/node/adapter.hpp"

#include <Eigen/Geometry>

namespace coflow::agent::adapter {

namespace {
using dds::to_eigen;
using dds::to_msg;
}  // namespace

CentroidSetpoint from_msg(const msg::CentroidSetpoint& m) {
  CentroidSetpoint s;
  s.position_m = to_eigen(m.position_m());
  s.velocity_mps = to_eigen(m.velocity_mps());
  s.acceleration_mps2 = to_eigen(m.acceleration_mps2());
  s.jerk_mps3 = to_eigen(m.jerk_mps3());
  s.payload_yaw_rad = m.payload_yaw_rad();
  return s;
}

ControlState from_msg(const msg::OnboardState& m, int arm_dof) {
  ControlState s;
  s.position_m = to_eigen(m.position_m());
  s.velocity_mps = to_eigen(m.velocity_mps());
  s.rotation = to_eigen(m.orientation()).normalized().toRotationMatrix();
  s.angular_velocity_rad_s = to_eigen(m.angular_velocity_rad_s());
  const int n = std::min<int>(arm_dof, m.joint_count());
  s.joints_rad = VectorJ::Zero(arm_dof);
  s.joint_rates_rad_s = VectorJ::Zero(arm_dof);
  for (int j = 0; j < n; ++j) {
    s.joints_rad[j] = m.joints_rad()[static_cast<std::size_t>(j)];
    s.joint_rates_rad_s[j] = m.joint_rates_rad_s()[static_cast<std::size_t>(j)];
  }
  return s;
}

Eigen::Vector3d target_of(const msg::AgentState& m) { return to_eigen(m.target_m()); }

Eigen::Vector3d target_of(const msg::TeamAnswer& a) { return to_eigen(a.formation_target_m()); }

Eigen::Vector3d position_of(const msg::MocapPose& m) { return to_eigen(m.position_m()); }

FlightMode mode_of(std::uint8_t health) {
  if (health == msg::HEALTH_LANDING) return FlightMode::kLand;
  if (health == msg::HEALTH_OK) return FlightMode::kNominal;
  return FlightMode::kHold;  // HEALTH_HOLD, and HEALTH_FAULT: not flying its formation
}

std::uint8_t health_of(FlightMode m) {
  switch (m) {
    case FlightMode::kNominal:
      return msg::HEALTH_OK;
    case FlightMode::kHold:
      return msg::HEALTH_HOLD;
    case FlightMode::kLand:
      return msg::HEALTH_LANDING;
  }
  return msg::HEALTH_FAULT;
}

void apply_mission(const msg::Mission& m, bool& operator_hold, bool& operator_land) {
  if (m.command() == msg::MISSION_HOLD) operator_hold = true;
  if (m.command() == msg::MISSION_GO) operator_hold = false;
  if (m.command() == msg::MISSION_LAND || m.command() == msg::MISSION_ABORT) operator_land = true;
}

msg::ActuatorCommand to_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                            std::uint64_t t_ns, std::uint8_t health) {
  msg::ActuatorCommand m;
  m.agent_id(id);
  m.step(step);
  m.sample_time_ns(t_ns);
  m.formation_target_m(to_msg(c.formation_target_m));
  m.state_health(health);
  m.rotor_count(static_cast<std::uint8_t>(c.rotor_count));
  for (int k = 0; k < c.rotor_count && k < msg::MAX_ROTORS; ++k) {
    m.rotor_speed_rad_s()[static_cast<std::size_t>(k)] =
        c.rotor_speed_rad_s[static_cast<std::size_t>(k)];
  }
  m.joint_count(static_cast<std::uint8_t>(c.joint_count));
  for (int j = 0; j < c.joint_count && j < msg::MAX_JOINTS; ++j) {
    m.joint_command_rad()[static_cast<std::size_t>(j)] =
        c.joint_position_rad[static_cast<std::size_t>(j)];
    m.joint_torque_nm()[static_cast<std::size_t>(j)] =
        c.joint_torque_nm[static_cast<std::size_t>(j)];
  }
  m.saturation_flags(c.saturation_flags);
  m.health(health);
  return m;
}

msg::AgentState state_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                          std::uint64_t t_ns, std::uint8_t health) {
  msg::AgentState m;
  m.agent_id(id);
  m.step(step);
  m.sample_time_ns(t_ns);
  m.target_m(to_msg(c.formation_target_m));
  m.health(health);
  return m;
}

}  // namespace coflow::agent::adapter
