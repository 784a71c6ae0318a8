// Structure of the per-agent truth model, actuators and environment.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "coflow/sim/environment.hpp"
#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::default_scenario;

scenario::Manipulator manipulator_with_dof(int dof) {
  scenario::Manipulator m;
  m.arm_dof = dof;
  m.link_length_m.assign(static_cast<std::size_t>(dof), 0.15);
  m.link_mass_kg.assign(static_cast<std::size_t>(dof), 0.08);
  m.joint_min_rad.assign(static_cast<std::size_t>(dof), -2.6);
  m.joint_max_rad.assign(static_cast<std::size_t>(dof), 2.6);
  return m;
}

AgentState random_state(std::mt19937_64& rng, int dof) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  AgentState s;
  s.body.position_m = {u(rng), u(rng), 1.0 + u(rng)};
  s.body.orientation = Eigen::Quaterniond(
      Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
  s.body.velocity_mps = {u(rng), u(rng), u(rng)};
  s.body.angular_velocity_rad_s = {u(rng), u(rng), u(rng)};
  for (int j = 0; j < dof; ++j) {
    s.joint_rad[j] = 1.5 * u(rng);
    s.joint_rate_rad_s[j] = 2.0 * u(rng);
  }
  return s;
}

Eigen::VectorXd speeds(const AgentState& s, int dof) {
  Eigen::VectorXd u(6 + dof);
  u << s.body.velocity_mps, s.body.angular_velocity_rad_s, s.joint_rate_rad_s.head(dof);
  return u;
}

// GIVEN seeded random states for 1..6 joints THEN M is symmetric positive definite, its
// first rows times u give the linear momentum computed from the point velocities, and
// the bias is energy-consistent: u^T b = 1/2 u^T (dM/dt) u (the counterpart of
// "dD/dt - 2C skew-symmetric"), with dM/dt by central differences along the motion.
TEST(SimAgentModel, MassMatrixMomentumAndBiasConsistency) {
  std::mt19937_64 rng(2024);
  const SimConfig c;
  for (int dof = 1; dof <= kMaxArmDof; ++dof) {
    const AgentParams p = make_agent_params(manipulator_with_dof(dof), c);
    for (int trial = 0; trial < 20; ++trial) {
      const AgentState s = random_state(rng, dof);
      AgentKinematics k;
      compute_kinematics(p, s, k);
      const AgentDynamicsTerms t = compute_dynamics_terms(p, s, k, AgentLoads{}, 0.0);
      const int d = t.dof;
      ASSERT_EQ(d, 6 + dof);
      const Eigen::MatrixXd m = t.mass_matrix.topLeftCorner(d, d);
      EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
      const Eigen::VectorXd u = speeds(s, dof);
      const Eigen::Vector3d l = linear_momentum(p, s, k);
      EXPECT_LT((m.topRows(3) * u - l).norm(), 1e-12);
      EXPECT_NEAR(0.5 * u.dot(m * u), kinetic_energy_j(p, s, k), 1e-12);

      const double eps = 1e-6;
      auto mass_at = [&](double dt) {
        AgentState moved = s;
        moved.body.position_m += dt * s.body.velocity_mps;
        moved.body.orientation =
            s.body.orientation *
            Eigen::Quaterniond(Eigen::AngleAxisd(dt * s.body.angular_velocity_rad_s.norm(),
                                                 s.body.angular_velocity_rad_s.normalized()));
        moved.joint_rad.head(dof) += dt * s.joint_rate_rad_s.head(dof);
        AgentKinematics km;
        compute_kinematics(p, moved, km);
        return Eigen::MatrixXd(compute_dynamics_terms(p, moved, km, AgentLoads{}, 0.0)
                                   .mass_matrix.topLeftCorner(d, d));
      };
      const Eigen::MatrixXd m_dot = (mass_at(eps) - mass_at(-eps)) / (2.0 * eps);
      const double lhs = u.dot(t.bias.head(d));
      const double rhs = 0.5 * u.dot(m_dot * u);
      // Central difference error ~ eps^2 |M'''| ~ 1e-12, plus rounding / eps ~ 1e-10.
      EXPECT_NEAR(lhs, rhs, 1e-7 * (1.0 + std::abs(rhs))) << "dof " << dof;
    }
  }
}

// GIVEN a body at rest, level THEN gravity needs (body + links) g of vertical force and
// a free point force at the end-effector enters the joints through its Jacobian.
TEST(SimAgentModel, GravityAndEndEffectorLoads) {
  const SimConfig c;
  const AgentParams p = make_agent_params(manipulator_with_dof(2), c);
  AgentState s;
  s.joint_rad[0] = 0.4;
  s.joint_rad[1] = -0.9;
  AgentKinematics k;
  compute_kinematics(p, s, k);
  AgentLoads loads;
  loads.end_effector.force_n = {0.0, 0.0, -3.0};
  const AgentDynamicsTerms t = compute_dynamics_terms(p, s, k, loads, 9.81);
  EXPECT_NEAR(t.gravity[2], -p.total_mass_kg * 9.81, 1e-12);
  EXPECT_NEAR(t.applied[2], -3.0, 1e-12);
  // Virtual work: the joint-2 generalized force of the EE force is F . d ee / d q2.
  EXPECT_NEAR(t.applied[7], loads.end_effector.force_n.dot(k.rotation * k.ee_jacobian_b.col(1)),
              1e-12);
  // Finite-difference check of the EE Jacobian.
  const double eps = 1e-7;
  AgentState s2 = s;
  s2.joint_rad[1] += eps;
  AgentKinematics k2;
  compute_kinematics(p, s2, k2);
  EXPECT_LT(((k2.ee_b - k.ee_b) / eps - k.ee_jacobian_b.col(1)).norm(), 1e-6);
  // Convention: q = 0 hangs the arm straight down; positive q swings the tip to -x_B.
  AgentState down;
  compute_kinematics(p, down, k2);
  EXPECT_NEAR((k2.ee_b - Eigen::Vector3d(0.0, 0.0, -0.3)).norm(), 0.0, 1e-15);
  down.joint_rad[0] = 0.3;
  compute_kinematics(p, down, k2);
  EXPECT_NEAR(k2.ee_b.x(), -0.3 * std::sin(0.3), 1e-15);
}

TEST(SimAgentModel, RotorLayoutAndYawSign) {
  scenario::Manipulator hex = manipulator_with_dof(1);
  hex.airframe = scenario::Airframe::kHex;
  const AgentParams p = make_agent_params(hex, SimConfig{});
  ASSERT_EQ(p.rotor_count, 6);
  EXPECT_NEAR(std::atan2(p.rotor_position_m[0].y(), p.rotor_position_m[0].x()), M_PI / 6.0, 1e-12);
  const auto a = rotor_allocation(p);
  const Eigen::Matrix<double, 4, 1> equal = a * Eigen::Matrix<double, kMaxRotors, 1>::Ones();
  EXPECT_NEAR(equal[0], 6.0 * p.k_f, 1e-18);
  EXPECT_NEAR(equal.tail<3>().norm(), 0.0, 1e-15);
  // Rotor 0 spins counter-clockwise seen from above: its drag turns the body clockwise.
  EXPECT_LT(a(3, 0), 0.0);
  EXPECT_GT(a(3, 1), 0.0);
  // Rotor 0 at front-left: more thrust rolls right-side down (+x torque) and pitches nose down.
  EXPECT_GT(a(1, 0), 0.0);
  EXPECT_LT(a(2, 0), 0.0);
}

// GIVEN gravity off and each agent floating free (grasp springs made negligible, so that
// the servo is tested alone, not the closed loop agent-payload-agent) WHEN one joint is
// commanded 0.2 rad away THEN the PID servo takes it there: within 1e-3 rad after 3 s
// (integral time constant kp / ki = 0.5 s, six of them) and the other joint holds.
TEST(SimArm, PositionServoReachesCommand) {
  scenario::Scenario s = default_scenario();
  s.manipulator.omega_min_rad_s = 0.0;
  SimConfig c = test::quiet_config();
  c.gravity_mps2 = 0.0;
  c.grasp.stiffness_n_per_m = 1e-6;
  c.grasp.damping_n_s_per_m = 0.0;
  c.grasp.rot_stiffness_nm_per_rad = 0.0;
  c.grasp.rot_damping_nm_s_per_rad = 0.0;
  c.initial_joint_rad = {0.5, -1.0};
  Simulator sim(s, c);
  test::switch_off_actuators(sim);
  ArmCommand cmd;
  cmd.value = sim.hover(1).joint_rad;
  cmd.value[1] += 0.2;
  ASSERT_EQ(sim.apply_command(1, RotorVector::Zero(), cmd), CommandResult::kOk);
  ASSERT_EQ(sim.advance(3.0), AdvanceResult::kOk);
  EXPECT_NEAR(sim.agent(1).joint_rad[1], cmd.value[1], 1e-3);
  EXPECT_NEAR(sim.agent(1).joint_rad[0], cmd.value[0], 1e-3);
  EXPECT_GT(std::abs(sim.agent(1).body.orientation.angularDistance(sim.agent(2).body.orientation)),
            0.01)
      << "the body reacts to the arm's motion";
}

TEST(SimEnvironment, DownwashOnlyBelowAndInsideTheWake) {
  DownwashConfig d;
  const Eigen::Vector3d above(0.0, 0.0, 2.0);
  // Straight below at 1 m: the full loss, decayed with height.
  EXPECT_NEAR(downwash_thrust_factor(d, 0.3, above, {0.0, 0.0, 1.0}),
              1.0 - d.max_thrust_loss * std::exp(-1.0 / d.decay_length_m), 1e-12);
  // Beside (same height), above, or outside the widened wake: nothing.
  EXPECT_EQ(downwash_thrust_factor(d, 0.3, above, {0.1, 0.0, 2.0}), 1.0);
  EXPECT_EQ(downwash_thrust_factor(d, 0.3, above, {0.0, 0.0, 2.5}), 1.0);
  EXPECT_EQ(downwash_thrust_factor(d, 0.3, above, {0.3 + std::tan(d.spread_rad) + 1e-6, 0.0, 1.0}),
            1.0);
  // Half way out: (1 - 1/2)^2 of it.
  const double r_w = 0.3 + std::tan(d.spread_rad);
  EXPECT_NEAR(downwash_thrust_factor(d, 0.3, above, {0.5 * r_w, 0.0, 1.0}),
              1.0 - 0.25 * d.max_thrust_loss * std::exp(-1.0 / d.decay_length_m), 1e-12);
  d.enabled = false;
  EXPECT_EQ(downwash_thrust_factor(d, 0.3, above, {0.0, 0.0, 1.0}), 1.0);
}

// GIVEN gusts with std 0.8 m/s and 50 ms correlation WHEN sampled for 200 s THEN the
// sample std matches within 5 sigmas of its estimate (about T / (2 tau) = 2000 effective
// samples: relative sigma 1 / sqrt(2 x 2000) = 1.6 %).
TEST(SimEnvironment, WindGustStatistics) {
  WindConfig w;
  w.mean_mps = {1.0, -0.5, 0.0};
  w.gust_std_mps = 0.8;
  w.gust_time_constant_s = 0.05;
  Wind wind(w, 0.001, 5);
  double sum = 0.0;
  double sum_sq = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    wind.step();
    const double g = wind.velocity_mps().x() - 1.0;
    sum += g;
    sum_sq += g * g;
  }
  const double mean = sum / n;
  const double std_mps = std::sqrt(sum_sq / n - mean * mean);
  const double rel_sigma = 1.0 / std::sqrt(2.0 * 200.0 / (2.0 * 0.05));
  EXPECT_NEAR(std_mps, 0.8, 5.0 * rel_sigma * 0.8);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.8 / std::sqrt(200.0 / (2.0 * 0.05)));
}

}  // namespace
}  // namespace coflow::sim
