#include "coflow/sim/node/adapter.hpp"

namespace coflow::sim::adapter {

namespace {
using dds::to_msg;

msg::BodyTruth body(const RigidBodyState& b) {
  msg::BodyTruth t;
  t.position_m(to_msg(b.position_m));
  t.orientation(to_msg(b.orientation.normalized()));
  t.velocity_mps(to_msg(b.velocity_mps));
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
  m.position_m(to_msg(s.position_m));
  m.orientation(to_msg(s.orientation.normalized()));
  m.valid(s.valid);
  return m;
}

msg::Obstacle to_msg(const ObstacleDetection& d) {
  msg::Obstacle m;
  m.id(d.id);
  m.center_m(to_msg(d.center_m));
  m.radius_m(d.radius_m);
  m.first_seen_ns(static_cast<std::uint64_t>(d.first_seen_ns));
  m.sample_time_ns(static_cast<std::uint64_t>(d.first_seen_ns));
  m.velocity_mps(to_msg(d.velocity_mps));
  m.velocity_known(true);  // the simulator knows every obstacle's motion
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
  m.position_m(to_msg(a.body.position_m));
  m.velocity_mps(to_msg(a.body.velocity_mps));
  m.orientation(to_msg(a.body.orientation.normalized()));
  m.angular_velocity_rad_s(to_msg(a.body.angular_velocity_rad_s));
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

Eigen::Vector2d position_xy(const msg::CentroidSetpoint& m) {
  return dds::to_eigen(m.position_m()).head<2>();
}

Eigen::Vector2d desired_xy(const msg::CentroidSetpoint& m) {
  return dds::to_eigen(m.desired_position_m());
}

}  // namespace coflow::sim::adapter
