#include "coflow/dds/validate.hpp"

#include <cmath>
#include <tuple>
#include <type_traits>

#include "coflow/scenario/scenario.hpp"

namespace coflow::dds {

// The Truth sample carries every agent of the largest team a scenario may have.
static_assert(msg::MAX_AGENTS == scenario::kMaxTeamSize,
              "idl/truth.idl MAX_AGENTS != kMaxTeamSize");
static_assert(std::tuple_size<std::remove_reference_t<decltype(msg::Truth{}.agents())>>::value ==
                  static_cast<std::size_t>(scenario::kMaxTeamSize),
              "idl/truth.idl agents[] != kMaxTeamSize");

namespace {

bool finite(double v) { return std::isfinite(v); }
bool finite(const msg::Vec2& v) { return finite(v.x()) && finite(v.y()); }
bool finite(const msg::Vec3& v) { return finite(v.x()) && finite(v.y()) && finite(v.z()); }
bool unit(const msg::Quat& q) {
  if (!finite(q.w()) || !finite(q.x()) || !finite(q.y()) || !finite(q.z())) return false;
  const double n2 = q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z();
  return std::fabs(n2 - 1.0) < 1e-3;  // a sender normalises; a tiny rounding error is fine
}
template <std::size_t N>
bool finite_prefix(const std::array<double, N>& a, unsigned count) {
  if (count > N) return false;
  for (unsigned i = 0; i < count; ++i) {
    if (!finite(a[i])) return false;
  }
  return true;
}

}  // namespace

const char* invalid_reason(const msg::Clock& m) {
  if (!finite(m.dt_s()) || m.dt_s() < 0.0) return "non-finite or negative dt_s";
  // Fast CDR bounds the sequences at 16 when it reads them; a sample can still be longer
  // if it was made in this process.
  if (m.team().size() > 16 || m.onboard().size() > 16) return "team past 16 agents";
  if (!m.onboard().empty() && m.onboard().size() != m.team().size())
    return "onboard states for another team size";
  for (const msg::TeamAnswer& a : m.team()) {
    if (!a.answered()) continue;
    if (!finite(a.formation_target_m())) return "non-finite formation target in the team";
    if (a.health() > msg::HEALTH_FAULT) return "unknown health in the team";
  }
  for (std::size_t i = 0; i < m.onboard().size(); ++i) {
    const msg::OnboardState& o = m.onboard()[i];
    if (o.agent_id() != i + 1) return "onboard state under another agent's index";
    if (const char* why = invalid_reason(o)) return why;
  }
  return nullptr;
}

const char* invalid_reason(const msg::MocapPose& m) {
  if (!finite(m.latency_s()) || m.latency_s() < 0.0) return "non-finite or negative latency";
  if (!m.valid()) return nullptr;  // an invalid pose is a message in itself
  if (!finite(m.position_m())) return "non-finite position";
  if (!unit(m.orientation())) return "orientation is not a unit quaternion";
  return nullptr;
}

const char* invalid_reason(const msg::OnboardState& m) {
  if (m.agent_id() == 0) return "agent id 0";
  if (!finite(m.position_m()) || !finite(m.velocity_mps()) || !finite(m.angular_velocity_rad_s()))
    return "non-finite position, velocity or rate";
  if (!unit(m.orientation())) return "orientation is not a unit quaternion";
  if (!finite_prefix(m.joints_rad(), m.joint_count()) ||
      !finite_prefix(m.joint_rates_rad_s(), m.joint_count()))
    return "bad joint count or joint value";
  if (m.health() > msg::HEALTH_FAULT) return "unknown health";
  return nullptr;
}

const char* invalid_reason(const msg::Obstacle& m) {
  if (!finite(m.center_m())) return "non-finite centre";
  if (!finite(m.radius_m()) || m.radius_m() < 0.0) return "non-finite or negative radius";
  return nullptr;
}

const char* invalid_reason(const msg::CentroidSetpoint& m) {
  if (!finite(m.position_m()) || !finite(m.velocity_mps()) || !finite(m.acceleration_mps2()) ||
      !finite(m.jerk_mps3()))
    return "non-finite position, velocity, acceleration or jerk";
  if (!finite(m.payload_yaw_rad()) || !finite(m.kappa_per_m())) return "non-finite yaw or kappa";
  if (!finite(m.desired_position_m())) return "non-finite desired position";
  if (m.status() > msg::PLAN_FAILED) return "unknown status";
  if (m.role() > msg::PLANNER_FOLLOWING) return "unknown planner role";
  if (m.planner_id() > 1) return "unknown planner id";
  return nullptr;
}

const char* invalid_reason(const msg::PlannerDecision& m) {
  if (m.planner_id() > 1) return "unknown planner id";
  if (m.kind() > msg::DECISION_TAKEOVER) return "unknown decision";
  if (!finite(m.point_m()) || !std::isfinite(m.radius_m()) || !finite(m.velocity_mps()))
    return "non-finite point, radius or velocity";
  if (m.kind() == msg::DECISION_OBSTACLE && !(m.radius_m() > 0.0)) return "obstacle radius <= 0";
  return nullptr;
}

const char* invalid_reason(const msg::PlannedPath& m) {
  for (const auto& p : m.points_m()) {
    if (!finite(p)) return "non-finite path point";
  }
  if (!finite(m.max_kappa_per_m())) return "non-finite max kappa";
  if (m.status() > msg::PLAN_FAILED) return "unknown status";
  return nullptr;
}

const char* invalid_reason(const msg::Mission& m) {
  if (m.command() > msg::MISSION_DISARM) return "unknown command";
  if (m.command() == msg::MISSION_GO && !finite(m.goal_m())) return "non-finite goal";
  return nullptr;
}

const char* invalid_reason(const msg::MissionReply& m) {
  if (m.command() > msg::MISSION_DISARM) return "unknown command";
  if (m.outcome() > msg::MISSION_REPLY_REFUSED) return "unknown outcome";
  if (m.agent_id() == 0) return "agent id 0";
  return nullptr;
}

const char* invalid_reason(const msg::AgentState& m) {
  if (m.agent_id() == 0) return "agent id 0";
  if (!finite(m.target_m())) return "non-finite target";
  if (m.health() > msg::HEALTH_FAULT) return "unknown health";
  return nullptr;
}

const char* invalid_reason(const msg::ActuatorCommand& m) {
  if (m.agent_id() == 0) return "agent id 0";
  if (!finite_prefix(m.rotor_speed_rad_s(), m.rotor_count())) return "bad rotor count or speed";
  for (unsigned i = 0; i < m.rotor_count(); ++i) {
    if (m.rotor_speed_rad_s()[i] < 0.0) return "negative rotor speed";
  }
  if (!finite_prefix(m.joint_command_rad(), m.joint_count()) ||
      !finite_prefix(m.joint_torque_nm(), m.joint_count()))
    return "bad joint count or command";
  if (m.health() > msg::HEALTH_FAULT) return "unknown health";
  if (!finite(m.formation_target_m())) return "non-finite formation target";
  if (m.state_health() > msg::HEALTH_FAULT) return "unknown state health";
  return nullptr;
}

const char* invalid_reason(const msg::Truth& m) {
  if (m.agent_count() > msg::MAX_AGENTS) return "agent count past the array";
  if (!finite(m.internal_force_n()) || !finite(m.max_rotor_speed_ratio()))
    return "non-finite force or ratio";
  if (!finite(m.payload().position_m())) return "non-finite payload position";
  return nullptr;
}

bool of_instance(const msg::MocapPose& m, int id) {
  return m.body_id() == static_cast<std::uint32_t>(id);
}
bool of_instance(const msg::OnboardState& m, int id) {
  return m.agent_id() == static_cast<std::uint32_t>(id);
}
bool of_instance(const msg::ActuatorCommand& m, int id) {
  return m.agent_id() == static_cast<std::uint32_t>(id);
}

}  // namespace coflow::dds
