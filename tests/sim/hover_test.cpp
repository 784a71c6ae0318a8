// GIVEN the team in its initial formation WHEN commanded exactly the hover inputs
// THEN it stays put.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::default_scenario;
using test::quiet_config;

double max_drift_m(const SimState& a, const SimState& b) {
  double d = (a.payload.position_m - b.payload.position_m).norm();
  for (int i = 0; i < a.agent_count; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    d = std::max(d, (a.agents[iu].body.position_m - b.agents[iu].body.position_m).norm());
    d = std::max(d, (a.agents[iu].joint_rad - b.agents[iu].joint_rad).cwiseAbs().maxCoeff());
  }
  return d;
}

TEST(SimHover, HoverThrustIsExactlyTheAgentsShareOfTheWeight) {
  const scenario::Scenario s = default_scenario();
  const SimConfig c = quiet_config();
  Simulator sim(s, c);
  const double expected_n =
      (s.manipulator.total_mass_kg() + s.payload.mass_kg / s.team.agents) * c.gravity_mps2;
  for (int id = 1; id <= sim.agent_count(); ++id) {
    const HoverInputs& h = sim.hover(id);
    EXPECT_NEAR(h.thrust_n, expected_n, 1e-12 * expected_n);
    double thrust = 0.0;
    for (int r = 0; r < sim.params().rotor_count; ++r)
      thrust += s.manipulator.k_f * h.rotor_speed_rad_s[r] * h.rotor_speed_rad_s[r];
    EXPECT_NEAR(thrust, expected_n, 1e-12 * expected_n);
    // Arm straight down with a vertical grasp force: no rotor needs to differ.
    EXPECT_NEAR(h.rotor_speed_rad_s.head(4).maxCoeff(), h.rotor_speed_rad_s.head(4).minCoeff(),
                1e-9);
    EXPECT_NEAR(h.rotor_speed_rad_s[0], std::sqrt(expected_n / (4.0 * s.manipulator.k_f)), 1e-9);
  }
}

// Rounding alone perturbs the balance (|force error| ~ 1e-15 x 20 N). Over T = 3 s that
// moves a body by ~ a T^2 / 2 ~ 1e-13 m; the free hovering team is only neutrally
// stable, so allow four orders of magnitude of growth: 1e-9 m and 1e-9 rad.
void expect_hover_holds(const scenario::Scenario& s, const SimConfig& c) {
  Simulator sim(s, c);
  EXPECT_LT(sim.stability_number(), 1.0);
  const SimState start = sim.state();
  for (int id = 1; id <= sim.agent_count(); ++id) {
    const AgentDynamicsTerms t = sim.agent_dynamics(id);
    EXPECT_LT(t.acceleration.head(t.dof).cwiseAbs().maxCoeff(), 1e-9) << "agent " << id;
  }
  EXPECT_LT(sim.payload_acceleration().cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(sim.advance(3.0), AdvanceResult::kOk);
  EXPECT_LT(max_drift_m(start, sim.state()), 1e-9);
  EXPECT_LT(sim.internal_force_norm_n(), 1e-9);
  for (int id = 1; id <= sim.agent_count(); ++id)
    EXPECT_NEAR(sim.grasp(id).on_payload.force_n.z(),
                s.payload.mass_kg * c.gravity_mps2 / s.team.agents, 1e-9);
}

TEST(SimHover, QuadWithArmDownHoldsPosition) {
  expect_hover_holds(default_scenario(), quiet_config());
}

TEST(SimHover, QuadWithBentArmHoldsPosition) {
  SimConfig c = quiet_config();
  c.initial_joint_rad = {0.5, -1.0};  // arm CoM behind the body: rotors must differ
  Simulator sim(default_scenario(), c);
  const RotorVector w = sim.hover(1).rotor_speed_rad_s;
  EXPECT_GT(w.head(4).maxCoeff() - w.head(4).minCoeff(), 1.0);
  EXPECT_GT(std::abs(sim.hover(1).joint_torque_nm[0]), 0.01);
  expect_hover_holds(default_scenario(), c);
}

TEST(SimHover, HexWithOneJointArmFourAgentsHoldsPosition) {
  scenario::Scenario s = default_scenario();
  s.team.agents = 4;
  s.manipulator.airframe = scenario::Airframe::kHex;
  s.manipulator.body_mass_kg = 2.3;
  s.manipulator.arm_dof = 1;
  s.manipulator.link_length_m = {0.3};
  s.manipulator.link_mass_kg = {0.2};
  s.manipulator.joint_min_rad = {-2.0};
  s.manipulator.joint_max_rad = {2.0};
  s.payload.inertia_kgm2 = {0.06, 0.06, 0.12};  // a square plate held at its corners
  SimConfig c = quiet_config();
  c.initial_joint_rad = {0.3};
  c.initial_payload_yaw_rad = 0.7;
  expect_hover_holds(s, c);
}

TEST(SimHover, TeamStartsInFormationAtAltitude) {
  const scenario::Scenario s = default_scenario();
  Simulator sim(s, quiet_config());
  EXPECT_NEAR((sim.payload().position_m - Eigen::Vector3d(0.0, 0.0, 1.0)).norm(), 0.0, 1e-15);
  const AgentKinematics k1 = sim.kinematics(1);
  const AgentKinematics k2 = sim.kinematics(2);
  // Grasp points 1.2 m apart along the payload x axis, agent 1 at +x.
  EXPECT_NEAR((k1.ee_position_m - k2.ee_position_m).norm(), s.team.grasp_distance_m, 1e-12);
  EXPECT_GT(k1.ee_position_m.x(), k2.ee_position_m.x());
  // Arm straight down: the body is one arm length above the end-effector.
  EXPECT_NEAR(sim.agent(1).body.position_m.z() - k1.ee_position_m.z(), 0.4, 1e-12);
}

TEST(SimHover, RotorSpeedFollowsFirstOrderLagExactly) {
  const scenario::Scenario s = default_scenario();
  Simulator sim(s, quiet_config());
  const double w0 = sim.hover(1).rotor_speed_rad_s[0];
  RotorVector cmd = sim.hover(1).rotor_speed_rad_s;
  cmd[0] = w0 + 100.0;
  ArmCommand arm;
  arm.value = sim.hover(1).joint_rad;
  sim.apply_command(1, cmd, arm);
  ASSERT_EQ(sim.advance(0.05), AdvanceResult::kOk);
  const double tau = s.manipulator.rotor_time_constant_s;
  // The lag is discretised exactly; the rotor speed was updated after each of 50 steps.
  EXPECT_NEAR(sim.agent(1).rotor_speed_rad_s[0], w0 + 100.0 * (1.0 - std::exp(-0.05 / tau)), 1e-9);
  // Commands are clamped to omega_max.
  cmd[0] = 5000.0;
  sim.apply_command(1, cmd, arm);
  ASSERT_EQ(sim.advance(0.5), AdvanceResult::kOk);
  EXPECT_LE(sim.agent(1).rotor_speed_rad_s[0], s.manipulator.omega_max_rad_s + 1e-9);
}

TEST(SimHover, RejectsBadCommandsAndStepsThatAreNotWholeSteps) {
  Simulator sim(default_scenario(), quiet_config());
  RotorVector w = sim.hover(1).rotor_speed_rad_s;
  EXPECT_EQ(sim.apply_command(0, w, ArmCommand{}), CommandResult::kUnknownAgent);
  EXPECT_EQ(sim.apply_command(3, w, ArmCommand{}), CommandResult::kUnknownAgent);
  w[1] = std::nan("");
  EXPECT_EQ(sim.apply_command(1, w, ArmCommand{}), CommandResult::kNonFinite);
  EXPECT_EQ(sim.advance(0.0015), AdvanceResult::kNotMultipleOfStep);
  EXPECT_EQ(sim.advance(-0.001), AdvanceResult::kNotMultipleOfStep);
  EXPECT_EQ(sim.advance(0.002), AdvanceResult::kOk);
  EXPECT_EQ(sim.step_count(), 2U);
  EXPECT_EQ(sim.time_ns(), 2000000);
}

}  // namespace
}  // namespace coflow::sim
