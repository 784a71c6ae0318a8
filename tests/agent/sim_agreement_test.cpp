// The agent's decentralized model (6) against the simulator's coupled truth (sim/core):
// same scenario, same state, same inputs.
//  1. Statics: at the simulator's initial hover (every grasp carrying m_o g / N, zero
//     internal force), the agent's controller with zero tracking error asks for the
//     thrust, body moment and joint torques that the simulator says hold it there.
//     (The simulator's joint armature is given to the model: it is a parameter of both.)
//  2. Symmetric acceleration: every agent's thrust raised by 10 %; the team's vertical
//     acceleration in the simulator equals the model's delta / (m_i + m_o / N).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/controller.hpp"
#include "coflow/sim/simulator.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

ControlState state_from_sim(const sim::AgentState& a, int dof) {
  ControlState s;
  s.position_m = a.body.position_m;
  s.velocity_mps = a.body.velocity_mps;
  s.rotation = a.body.orientation.toRotationMatrix();
  s.angular_velocity_rad_s = a.body.angular_velocity_rad_s;
  s.joints_rad = a.joint_rad.head(dof);
  s.joint_rates_rad_s = a.joint_rate_rad_s.head(dof);
  return s;
}

sim::SimConfig quiet_config() {
  sim::SimConfig c;
  c.downwash.enabled = false;  // the decentralized model has no aerodynamic coupling
  c.body_drag_n_s_per_m = 0.0;
  c.payload_drag_n_s_per_m = 0.0;
  return c;
}

struct Case {
  scenario::Airframe frame;
  int dof;
  int agents;
  std::vector<double> joints;  // initial arm pose (simulator convention, shared)
};

class AgentSimStatics : public ::testing::TestWithParam<Case> {};

TEST_P(AgentSimStatics, HoverInputsAgree) {
  const Case& k = GetParam();
  scenario::Scenario sc;
  sc.team.agents = k.agents;
  sc.manipulator = test::manipulator(k.frame, k.dof);
  sim::SimConfig cfg = quiet_config();
  cfg.initial_joint_rad = k.joints;
  const sim::Simulator simulator(sc, cfg);
  for (int id = 1; id <= k.agents; ++id) {
    AgentConfig config = make_agent_config(sc, id - 1);
    config.manipulator.arm.joint_armature_kgm2 = cfg.arm.joint_armature_kgm2;
    const DynamicsModel model(config.manipulator, config.payload);
    TrackingController controller(model, config.gains);
    const ControlState s = state_from_sim(simulator.agent(id), k.dof);
    ControlReference ref;
    ref.position_m = s.position_m;
    ref.yaw_rad = std::atan2(s.rotation(1, 0), s.rotation(0, 0));
    ref.joints_rad = s.joints_rad;
    ref.joint_rates_rad_s = VectorJ::Zero(k.dof);
    ref.joint_accels_rad_s2 = VectorJ::Zero(k.dof);
    ControlOutput out;
    controller.update(s, ref, out);

    const sim::HoverInputs& hover = simulator.hover(id);
    const Mixer mixer(config.manipulator.rotors);
    VectorR omega(config.manipulator.rotors.count);
    for (int r = 0; r < omega.size(); ++r) omega[r] = hover.rotor_speed_rad_s[r];
    const Eigen::Vector4d sim_wrench = mixer.wrench_from_speeds(omega);
    // Pure statics of the same masses and lengths: only round-off should separate them
    // (1e-9 relative on the thrust; 1e-9 N m on moments and joint torques).
    EXPECT_NEAR(out.thrust_n, hover.thrust_n, 1e-9 * hover.thrust_n) << "agent " << id;
    EXPECT_NEAR(sim_wrench[0], hover.thrust_n, 1e-9 * hover.thrust_n) << "agent " << id;
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(out.moment_body_nm[a], sim_wrench[1 + a], 1e-9)
          << "agent " << id << " axis " << a;
    for (int j = 0; j < k.dof; ++j)
      EXPECT_NEAR(out.joint_torque_nm[j], hover.joint_torque_nm[j], 1e-9)
          << "agent " << id << " joint " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Teams, AgentSimStatics,
                         ::testing::Values(Case{scenario::Airframe::kQuadX, 2, 2, {}},
                                           Case{scenario::Airframe::kQuadX, 2, 2, {-0.6, 0.3}},
                                           Case{scenario::Airframe::kHex, 1, 2, {0.4}},
                                           Case{scenario::Airframe::kQuadX, 2, 3, {-0.3, -0.2}}));

TEST(AgentSimDynamics, SymmetricThrustStepGivesTheModelsVerticalAcceleration) {
  scenario::Scenario sc;  // two quadrotors with 2-DOF arms hanging, the paper's simulation
  sim::Simulator simulator(sc, quiet_config());
  const int n = sc.team.agents;
  const double gain = 1.1;  // thrust +10 %: omega * sqrt(1.1)
  double predicted_mps2 = 0.0;
  for (int id = 1; id <= n; ++id) {
    const AgentConfig config = make_agent_config(sc, id - 1);
    const DynamicsModel model(config.manipulator, config.payload);
    VectorQ q = VectorQ::Zero(model.dof());
    DynamicsTerms t;
    model.compute(q, VectorQ::Zero(model.dof()), t);
    // Translational inertia of one agent with its share: m_i + m_o / N.
    ASSERT_NEAR(t.D(2, 2), sc.manipulator.total_mass_kg() + sc.payload.mass_kg / n, 1e-12);
    predicted_mps2 = (gain - 1.0) * simulator.hover(id).thrust_n / t.D(2, 2);
  }
  for (int id = 1; id <= n; ++id) {
    const sim::HoverInputs& hover = simulator.hover(id);
    sim::RotorVector omega = hover.rotor_speed_rad_s * std::sqrt(gain);
    sim::ArmCommand arm;
    arm.mode = sim::ArmCommandMode::kPosition;
    arm.value = hover.joint_rad;
    arm.feedforward_nm = hover.joint_torque_nm * gain;  // the arm's load grows with g + a
    simulator.apply_command(id, omega, arm);
  }
  ASSERT_EQ(simulator.advance(0.2), sim::AdvanceResult::kOk);  // rotor lag e^{-10} gone
  const double v0 = simulator.payload().velocity_mps.z();
  ASSERT_EQ(simulator.advance(0.2), sim::AdvanceResult::kOk);
  const double measured_mps2 = (simulator.payload().velocity_mps.z() - v0) / 0.2;
  // The grasp springs (about 100 rad/s, damping ratio about 0.1) still ring after 0.2 s
  // with a velocity amplitude of order 1e-3 m/s: < 1 % of the 0.2 s velocity change.
  RecordProperty("predicted_mps2", std::to_string(predicted_mps2));
  RecordProperty("measured_mps2", std::to_string(measured_mps2));
  EXPECT_NEAR(measured_mps2, predicted_mps2, 0.01 * predicted_mps2);
}

}  // namespace
}  // namespace coflow::agent
