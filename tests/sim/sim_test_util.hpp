#pragma once
// Shared fixtures for the simulator tests.

#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim::test {

// The contracts.md example: 2 agents, quad X, 2-DOF arms, 1.2 m grasp distance.
inline scenario::Scenario default_scenario() {
  scenario::Scenario s;
  s.name = "sim-test";
  s.start_m = {0.0, 0.0};
  s.goal_m = {6.0, 0.0};
  s.altitude_m = 1.0;
  return s;
}

// No noise, no drops, no wind: the deterministic part only.
inline SimConfig quiet_config() {
  SimConfig c;
  c.mocap.position_noise_std_m = 0.0;
  c.mocap.orientation_noise_std_rad = 0.0;
  c.mocap.drop_probability = 0.0;
  return c;
}

// Everything conservative: no gravity, drag, damping, servo or rotor thrust.
inline SimConfig conservative_config() {
  SimConfig c = quiet_config();
  c.gravity_mps2 = 0.0;
  c.body_drag_n_s_per_m = 0.0;
  c.payload_drag_n_s_per_m = 0.0;
  c.grasp.damping_n_s_per_m = 0.0;
  c.grasp.rot_damping_nm_s_per_rad = 0.0;
  c.arm.joint_viscous_damping_nm_s_per_rad = 0.0;
  c.downwash.enabled = false;
  return c;
}

// Rotors stopped and arm torques zero, so nothing but gravity and the grasp acts.
inline void switch_off_actuators(Simulator& sim) {
  SimState s = sim.state();
  for (int i = 0; i < s.agent_count; ++i) {
    s.agents[static_cast<std::size_t>(i)].rotor_speed_rad_s.setZero();
    s.agents[static_cast<std::size_t>(i)].servo_integral_nm.setZero();
  }
  sim.set_state(s);
  ArmCommand off;
  off.mode = ArmCommandMode::kTorque;
  for (int id = 1; id <= sim.agent_count(); ++id) sim.apply_command(id, RotorVector::Zero(), off);
}

// Gives every body the velocity field of one rigid motion about the payload's CoM.
inline void set_rigid_motion(Simulator& sim, const Eigen::Vector3d& v0_mps,
                             const Eigen::Vector3d& w0_world_rad_s) {
  SimState s = sim.state();
  const Eigen::Vector3d c = s.payload.position_m;
  auto set_body = [&](RigidBodyState& b) {
    b.velocity_mps = v0_mps + w0_world_rad_s.cross(b.position_m - c);
    b.angular_velocity_rad_s = b.orientation.conjugate() * w0_world_rad_s;
  };
  set_body(s.payload);
  for (int i = 0; i < s.agent_count; ++i) {
    set_body(s.agents[static_cast<std::size_t>(i)].body);
    s.agents[static_cast<std::size_t>(i)].joint_rate_rad_s.setZero();
  }
  sim.set_state(s);
}

}  // namespace coflow::sim::test
