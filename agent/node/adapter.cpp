#include "adapter.hpp"

#include <Eigen/Geometry>

namespace coflow::agent::adapter {

namespace {
Eigen::Vector3d v3(const msg::Vec3& m) { return {m.x(), m.y(), m.z()}; }
msg::Vec3 v3(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
}  // namespace

CentroidSetpoint from_msg(const msg::CentroidSetpoint& m) {
  CentroidSetpoint s;
  s.position_m = v3(m.position_m());
  s.velocity_mps = v3(m.velocity_mps());
  s.acceleration_mps2 = v3(m.acceleration_mps2());
  s.payload_yaw_rad = m.payload_yaw_rad();
  return s;
}

ControlState from_msg(const msg::OnboardState& m, int arm_dof) {
  ControlState s;
  s.position_m = v3(m.position_m());
  s.velocity_mps = v3(m.velocity_mps());
  const Eigen::Quaterniond q(m.orientation().w(), m.orientation().x(), m.orientation().y(),
                             m.orientation().z());
  s.rotation = q.normalized().toRotationMatrix();
  s.angular_velocity_rad_s = v3(m.angular_velocity_rad_s());
  const int n = std::min<int>(arm_dof, m.joint_count());
  s.joints_rad = VectorJ::Zero(arm_dof);
  s.joint_rates_rad_s = VectorJ::Zero(arm_dof);
  for (int j = 0; j < n; ++j) {
    s.joints_rad[j] = m.joints_rad()[static_cast<std::size_t>(j)];
    s.joint_rates_rad_s[j] = m.joint_rates_rad_s()[static_cast<std::size_t>(j)];
  }
  return s;
}

Eigen::Vector3d target_of(const msg::AgentState& m) { return v3(m.target_m()); }

msg::ActuatorCommand to_msg(const ActuatorCommand& c, std::uint32_t id, std::uint64_t step,
                            std::uint64_t t_ns, std::uint8_t health) {
  msg::ActuatorCommand m;
  m.agent_id(id);
  m.step(step);
  m.sample_time_ns(t_ns);
  m.rotor_count(static_cast<std::uint8_t>(c.rotor_count));
  for (int k = 0; k < c.rotor_count && k < msg::MAX_ROTORS; ++k) {
    m.rotor_speed_rad_s()[static_cast<std::size_t>(k)] = c.rotor_speed_rad_s[static_cast<std::size_t>(k)];
  }
  m.joint_count(static_cast<std::uint8_t>(c.joint_count));
  for (int j = 0; j < c.joint_count && j < msg::MAX_JOINTS; ++j) {
    m.joint_command_rad()[static_cast<std::size_t>(j)] = c.joint_position_rad[static_cast<std::size_t>(j)];
    m.joint_torque_nm()[static_cast<std::size_t>(j)] = c.joint_torque_nm[static_cast<std::size_t>(j)];
  }
  m.saturation_flags(c.saturation_flags);
  m.health(health);
  return m;
}

msg::AgentState state_msg(const ActuatorCommand& c, const ControlState& s, std::uint32_t id,
                          std::uint64_t step, std::uint64_t t_ns, std::uint8_t health) {
  msg::AgentState m;
  m.agent_id(id);
  m.step(step);
  m.sample_time_ns(t_ns);
  m.target_m(v3(c.formation_target_m));
  m.position_m(v3(s.position_m));
  const Eigen::Quaterniond q(s.rotation);
  m.orientation().w(q.w());
  m.orientation().x(q.x());
  m.orientation().y(q.y());
  m.orientation().z(q.z());
  const int n = static_cast<int>(s.joints_rad.size());
  m.joint_count(static_cast<std::uint8_t>(n));
  for (int j = 0; j < n && j < msg::MAX_JOINTS; ++j) m.joints_rad()[static_cast<std::size_t>(j)] = s.joints_rad[j];
  m.health(health);
  return m;
}

}  // namespace coflow::agent::adapter
