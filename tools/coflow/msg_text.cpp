#include "msg_text.hpp"

#include <cstdio>
#include <sstream>

namespace coflow::tools {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string v2(const msg::Vec2& v) { return "[" + num(v.x()) + ", " + num(v.y()) + "]"; }
std::string v3(const msg::Vec3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}
std::string q(const msg::Quat& v) {
  return "[" + num(v.w()) + ", " + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}
template <std::size_t N>
std::string arr(const std::array<double, N>& a, unsigned count) {
  std::string s = "[";
  for (unsigned i = 0; i < count && i < N; ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "]";
}

}  // namespace

std::string to_text(const msg::Clock& m) {
  std::ostringstream s;
  s << "{step: " << m.step() << ", t_ns: " << m.sample_time_ns() << ", dt_s: " << num(m.dt_s())
    << ", lockstep: " << m.lockstep() << ", finished: " << m.finished()
    << ", mocap_frame: " << m.mocap_frame() << ", obstacles_known: " << m.obstacles_known()
    << ", team: " << m.team().size() << ", onboard: " << m.onboard().size();
  // Which answers to the previous tick it carries (their states are on coflow/agent/state).
  s << ", answered: [";
  for (std::size_t i = 0; i < m.team().size(); ++i) {
    s << (i ? ", " : "")
      << (m.team()[i].answered() ? static_cast<long long>(m.team()[i].step()) : -1LL);
  }
  s << "]}";
  return s.str();
}
std::string to_text(const msg::MocapPose& m) {
  std::ostringstream s;
  s << "{body_id: " << m.body_id() << ", frame: " << m.frame_number()
    << ", exposure_ns: " << m.exposure_time_ns() << ", latency_s: " << num(m.latency_s())
    << ", position_m: " << v3(m.position_m()) << ", q_wxyz: " << q(m.orientation())
    << ", valid: " << m.valid() << "}";
  return s.str();
}
std::string to_text(const msg::OnboardState& m) {
  std::ostringstream s;
  s << "{agent_id: " << m.agent_id() << ", step: " << m.step()
    << ", velocity_mps: " << v3(m.velocity_mps()) << ", q_wxyz: " << q(m.orientation())
    << ", rates_rad_s: " << v3(m.angular_velocity_rad_s())
    << ", joints_rad: " << arr(m.joints_rad(), m.joint_count())
    << ", health: " << static_cast<int>(m.health()) << ", hardware_faults: " << m.hardware_faults()
    << "}";
  return s.str();
}
std::string to_text(const msg::Obstacle& m) {
  std::ostringstream s;
  s << "{id: " << m.id() << ", center_m: " << v2(m.center_m())
    << ", radius_m: " << num(m.radius_m()) << ", first_seen_ns: " << m.first_seen_ns();
  // Static ones print as before this field existed.
  if (m.velocity_known() && (m.velocity_mps().x() != 0.0 || m.velocity_mps().y() != 0.0))
    s << ", velocity_mps: " << v2(m.velocity_mps());
  s << "}";
  return s.str();
}
std::string to_text(const msg::CentroidSetpoint& m) {
  std::ostringstream s;
  s << "{step: " << m.step() << ", position_m: " << v3(m.position_m())
    << ", velocity_mps: " << v3(m.velocity_mps()) << ", kappa_per_m: " << num(m.kappa_per_m())
    << ", status: " << static_cast<int>(m.status())
    << ", planner: " << static_cast<int>(m.planner_id())
    << (m.role() == msg::PLANNER_LEADING ? " leading" : " following") << ", epoch: " << m.epoch()
    << "}";
  return s.str();
}
std::string to_text(const msg::PlannedPath& m) {
  std::ostringstream s;
  s << "{revision: " << m.revision() << ", points: " << m.points_m().size()
    << ", max_kappa_per_m: " << num(m.max_kappa_per_m())
    << ", known_obstacles: " << m.known_obstacles() << ", status: " << static_cast<int>(m.status())
    << "}";
  return s.str();
}
std::string to_text(const msg::PlannerDecision& m) {
  std::ostringstream s;
  s << "{planner: " << static_cast<int>(m.planner_id()) << ", epoch: " << m.epoch()
    << ", seq: " << m.sequence_number() << ", plan_tick: " << m.plan_tick()
    << ", kind: " << static_cast<int>(m.kind()) << ", obstacle_id: " << m.obstacle_id()
    << ", point_m: " << v2(m.point_m()) << ", radius_m: " << num(m.radius_m()) << "}";
  return s.str();
}
std::string to_text(const msg::Mission& m) {
  std::ostringstream s;
  s << "{seq: " << m.sequence_number() << ", command: " << static_cast<int>(m.command())
    << ", goal_m: " << v2(m.goal_m()) << "}";
  return s.str();
}
std::string to_text(const msg::MissionReply& m) {
  std::ostringstream s;
  s << "{seq: " << m.sequence_number() << ", agent_id: " << m.agent_id()
    << ", command: " << static_cast<int>(m.command())
    << ", outcome: " << static_cast<int>(m.outcome()) << ", reason: \"" << m.reason() << "\"}";
  return s.str();
}
std::string to_text(const msg::AgentState& m) {
  std::ostringstream s;
  s << "{agent_id: " << m.agent_id() << ", step: " << m.step() << ", target_m: " << v3(m.target_m())
    << ", health: " << static_cast<int>(m.health()) << "}";
  return s.str();
}
std::string to_text(const msg::ActuatorCommand& m) {
  std::ostringstream s;
  s << "{agent_id: " << m.agent_id() << ", step: " << m.step()
    << ", rotor_speed_rad_s: " << arr(m.rotor_speed_rad_s(), m.rotor_count())
    << ", joint_command_rad: " << arr(m.joint_command_rad(), m.joint_count()) << ", saturation: 0x"
    << std::hex << m.saturation_flags() << std::dec << ", health: " << static_cast<int>(m.health())
    << ", formation_target_m: " << v3(m.formation_target_m()) << "}";
  return s.str();
}
std::string to_text(const msg::Truth& m) {
  std::ostringstream s;
  s << "{step: " << m.step() << ", payload_m: " << v3(m.payload().position_m())
    << ", agents: " << static_cast<int>(m.agent_count())
    << ", internal_force_n: " << num(m.internal_force_n())
    << ", max_rotor_speed_ratio: " << num(m.max_rotor_speed_ratio()) << "}";
  return s.str();
}

}  // namespace coflow::tools
