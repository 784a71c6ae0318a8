#include "adapter.hpp"

namespace coflow::sim::adapter {

namespace {
msg::Vec3 v3(const Eigen::Vector3d& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
msg::Quat quat(const Eigen::Quaterniond& q) {
  msg::Quat m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}
msg::BodyTruth body(const RigidBodyState& b) {
  msg::BodyTruth t;
  t.position_m(v3(b.position_m));
  t.orientation(quat(b.orientation.normalized()));
  t.velocity_mps(v3(b.velocity_mps));
  return t;
}
}  // namespace

msg::MocapPose to_msg(const MocapFrame& frame, const MocapSample& s) {
  msg::MocapPose m;
  m.body_id(s.body_id);
  m.frame_number(frame.frame_number);
  m.exposure_time_ns(static_cast<std::uint64_t>(frame.exposure_time_ns));
  m.sample_time_ns(static_cast<std::uint64_t>(frame.release_time_ns));
  m.latency_s(frame.latency_s);
  m.position_m(v3(s.position_m));
  m.orientation(quat(s.orientation.normalized()));
  m.valid(s.valid);
  return m;
}

msg::Obstacle to_msg(const ObstacleDetection& d) {
  msg::Obstacle m;
  m.id(d.id);
  m.center_m().x(d.center_m.x());
  m.center_m().y(d.center_m.y());
  m.radius_m(d.radius_m);
  m.first_seen_ns(static_cast<std::uint64_t>(d.first_seen_ns));
  m.sample_time_ns(static_cast<std::uint64_t>(d.first_seen_ns));
  return m;
}

msg::OnboardState onboard(const Simulator& sim, int agent_id, std::uint64_t step) {
  const AgentState& a = sim.agent(agent_id);
  msg::OnboardState m;
  m.agent_id(static_cast<std::uint32_t>(agent_id));
  m.sample_time_ns(static_cast<std::uint64_t>(sim.time_ns()));
  m.step(step);
  // The simulator stands in for the flight controller's estimator (PX4's EKF fusing
  // motion capture): it reports the truth, without estimation error.
  m.position_m(v3(a.body.position_m));
  m.velocity_mps(v3(a.body.velocity_mps));
  m.orientation(quat(a.body.orientation.normalized()));
  m.angular_velocity_rad_s(v3(a.body.angular_velocity_rad_s));
  const int n = sim.params().arm_dof;
  m.joint_count(static_cast<std::uint8_t>(n));
  for (int j = 0; j < n; ++j) {
    m.joints_rad()[static_cast<std::size_t>(j)] = a.joint_rad[j];
    m.joint_rates_rad_s()[static_cast<std::size_t>(j)] = a.joint_rate_rad_s[j];
  }
  return m;
}

msg::Truth truth(const Simulator& sim, std::uint64_t step) {
  msg::Truth t;
  t.sample_time_ns(static_cast<std::uint64_t>(sim.time_ns()));
  t.step(step);
  t.payload(body(sim.payload()));
  const int n = sim.agent_count();
  t.agent_count(static_cast<std::uint8_t>(n));
  for (int i = 1; i <= n && i <= msg::MAX_AGENTS; ++i) {
    t.agents()[static_cast<std::size_t>(i - 1)] = body(sim.agent(i).body);
  }
  t.internal_force_n(sim.internal_force_norm_n());
  t.max_rotor_speed_ratio(sim.max_rotor_speed_ratio());
  return t;
}

void from_msg(const msg::ActuatorCommand& c, RotorVector& rotors, ArmCommand& arm) {
  rotors.setZero();
  for (unsigned k = 0; k < c.rotor_count() && k < static_cast<unsigned>(kMaxRotors); ++k) {
    rotors[k] = c.rotor_speed_rad_s()[k];
  }
  arm.mode = ArmCommandMode::kPosition;
  arm.value.setZero();
  arm.feedforward_nm.setZero();
  for (unsigned j = 0; j < c.joint_count() && j < static_cast<unsigned>(kMaxArmDof); ++j) {
    arm.value[j] = c.joint_command_rad()[j];
    arm.feedforward_nm[j] = c.joint_torque_nm()[j];
  }
}

}  // namespace coflow::sim::adapter
