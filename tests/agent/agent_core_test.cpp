// One full agent cycle: formation -> IK -> control -> mixing.
#include "coflow/agent/agent_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coflow/agent/rotation.hpp"
#include "coflow/testing/malloc_counter.hpp"
#include "test_plant.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

scenario::Scenario make_scenario(scenario::Airframe frame, int dof, int agents) {
  scenario::Scenario s;
  s.team.agents = agents;
  s.manipulator = test::manipulator(frame, dof);
  return s;
}

// The state in which agent i hovers exactly on its formation vertex with its nominal posture.
ControlState hover_state(const AgentCore& agent, const CentroidSetpoint& sp) {
  const AgentConfig& c = agent.config();
  const Eigen::Vector3d offset =
      agent.formation().offset_m(c.formation.agent_index, sp.payload_yaw_rad);
  EndEffectorTarget t;
  t.position_m = sp.position_m + offset;
  t.pitch_rad = c.ee_pitch_rad;
  t.yaw_rad = c.face_centroid ? std::atan2(-offset.y(), -offset.x()) : sp.payload_yaw_rad;
  VectorJ nominal(c.manipulator.arm.dof);
  for (int j = 0; j < nominal.size(); ++j)
    nominal[j] = c.nominal_joints_rad[static_cast<std::size_t>(j)];
  const IkSolution ik = inverse_kinematics(c.manipulator.arm, t, 0.0, 0.0, nominal);
  ControlState s;
  s.position_m = ik.body_position_m;
  s.rotation = rotation_from_euler(0.0, 0.0, ik.yaw_rad);
  s.joints_rad = ik.joints_rad;
  s.joint_rates_rad_s = VectorJ::Zero(nominal.size());
  return s;
}

class AgentHover : public ::testing::TestWithParam<std::tuple<scenario::Airframe, int, int>> {};

TEST_P(AgentHover, ThrustIsTheManipulatorPlusItsPayloadShare) {
  const auto [frame, dof, agents] = GetParam();
  const scenario::Scenario sc = make_scenario(frame, dof, agents);
  for (int i = 0; i < agents; ++i) {
    AgentCore agent(make_agent_config(sc, i));
    AgentInput in;
    in.setpoint.position_m = Eigen::Vector3d(0.0, 0.0, sc.altitude_m);
    in.setpoint.payload_yaw_rad = 0.2;
    in.state = hover_state(agent, in.setpoint);
    for (int k = 0; k < agents; ++k) {
      in.peer_target_m[static_cast<std::size_t>(k)] =
          in.setpoint.position_m + agent.formation().offset_m(k, 0.2);
      in.peer_valid[static_cast<std::size_t>(k)] = k != i;
    }
    const ActuatorCommand cmd = agent.step(in, 0.01);
    const double weight_n = (sc.manipulator.total_mass_kg() + sc.payload.mass_kg / agents) *
                            agent.config().manipulator.gravity_mps2;
    ASSERT_EQ(cmd.status, 0u) << "agent " << i;
    EXPECT_NEAR(cmd.thrust_n, weight_n, 1e-9 * weight_n) << "agent " << i;
    double sum_n = 0.0;
    for (int k = 0; k < cmd.rotor_count; ++k)
      sum_n += sc.manipulator.k_f * cmd.rotor_speed_rad_s[static_cast<std::size_t>(k)] *
               cmd.rotor_speed_rad_s[static_cast<std::size_t>(k)];
    EXPECT_NEAR(sum_n, weight_n, 1e-9 * weight_n) << "agent " << i;
    EXPECT_LT((cmd.body_target_m - in.state.position_m).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Teams, AgentHover,
                         ::testing::Values(std::make_tuple(scenario::Airframe::kQuadX, 2, 2),
                                           std::make_tuple(scenario::Airframe::kHex, 1, 2),
                                           std::make_tuple(scenario::Airframe::kQuadX, 2, 4)));

TEST(AgentCore, CycleDoesNotAllocate) {
  if (!coflow::testing::malloc_counter_available())
    GTEST_SKIP() << "no allocation counter in sanitizer builds";
  const scenario::Scenario sc = make_scenario(scenario::Airframe::kHex, 2, 3);
  AgentCore agent(make_agent_config(sc, 1));
  AgentInput in;
  in.setpoint.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  in.setpoint.velocity_mps = Eigen::Vector3d(0.3, 0.1, 0.0);
  in.state = hover_state(agent, in.setpoint);
  in.peer_valid[0] = in.peer_valid[2] = true;
  in.peer_target_m[0] = Eigen::Vector3d(-0.7, 0.0, 1.0);
  in.peer_target_m[2] = Eigen::Vector3d(0.3, -0.6, 1.0);
  agent.step(in, 0.01);
  coflow::testing::arm_malloc_counter();
  ActuatorCommand cmd;
  for (int k = 0; k < 10; ++k) cmd = agent.step(in, 0.01);
  const long allocations = coflow::testing::disarm_malloc_counter();
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(cmd.rotor_count, 6);
}

TEST(AgentCore, MallocCounterSeesAllocations) {
  if (!coflow::testing::malloc_counter_available())
    GTEST_SKIP() << "no allocation counter in sanitizer builds";
  // The no-allocation test above is only meaningful if the counter counts.
  coflow::testing::arm_malloc_counter();
  {
    Eigen::VectorXd v(1000);
    double* data = v.data();
    asm volatile("" : : "g"(data) : "memory");  // keep the compiler from eliding it
  }
  const long allocations = coflow::testing::disarm_malloc_counter();
  EXPECT_GE(allocations, 1);
}

TEST(AgentCore, NonFiniteInputRepeatsThePreviousCommandAndSaysSo) {
  const scenario::Scenario sc = make_scenario(scenario::Airframe::kQuadX, 2, 2);
  AgentCore agent(make_agent_config(sc, 0));
  AgentInput in;
  in.setpoint.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  in.state = hover_state(agent, in.setpoint);
  const ActuatorCommand good = agent.step(in, 0.01);
  in.state.position_m.x() = std::numeric_limits<double>::quiet_NaN();
  const ActuatorCommand held = agent.step(in, 0.01);
  EXPECT_TRUE(held.status & kStatusInvalidInput);
  EXPECT_EQ(held.rotor_speed_rad_s, good.rotor_speed_rad_s);
}

TEST(AgentCore, ClosedLoopSettlesTheEndEffectorOnItsFormationVertex) {
  // One agent of two (peer silent) on the test plant with its payload share, started
  // 0.25 m off and with the arm bent: the end effector must settle on centroid + offset.
  const scenario::Scenario sc = make_scenario(scenario::Airframe::kQuadX, 2, 2);
  AgentConfig config = make_agent_config(sc, 1);
  config.adopt_initial_posture = false;  // fly to the configured level grasp, facing the centroid
  config.face_centroid = true;
  AgentCore agent(config);
  test::Plant plant(agent.model(), sc.manipulator);
  CentroidSetpoint sp;
  sp.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  const ControlState start = hover_state(agent, sp);
  const Eigen::Vector3d euler = euler_from_rotation(start.rotation);
  plant.q.head<3>() = start.position_m + Eigen::Vector3d(0.15, -0.2, 0.1);
  plant.q.segment<3>(3) = euler;
  plant.q.tail<2>() = start.joints_rad + Eigen::Vector2d(0.2, -0.1);
  const double dt_plant = 0.001;
  ActuatorCommand cmd;
  for (int k = 0; k < 5000; ++k) {
    if (k % 10 == 0) {  // agent at 100 Hz (the paper's mocap rate)
      AgentInput in;
      in.setpoint = sp;
      in.state.position_m = plant.q.head<3>();
      in.state.velocity_mps = plant.qd.head<3>();
      in.state.rotation = plant.rotation();
      in.state.angular_velocity_rad_s = plant.angular_velocity_body();
      in.state.joints_rad = plant.q.tail<2>();
      in.state.joint_rates_rad_s = plant.qd.tail<2>();
      if (k == 0) agent.reset(in.state);
      cmd = agent.step(in, 0.01);
      for (int r = 0; r < 4; ++r)
        plant.omega_cmd[r] = cmd.rotor_speed_rad_s[static_cast<std::size_t>(r)];
      plant.joint_torque << cmd.joint_torque_nm[0], cmd.joint_torque_nm[1];
    }
    plant.step(dt_plant);
  }
  const Eigen::Vector3d vertex = sp.position_m + agent.formation().offset_m(1, 0.0);
  const EndEffectorPose ee = forward_kinematics(agent.config().manipulator.arm, plant.q.head<3>(),
                                                plant.rotation(), plant.q.tail<2>());
  EXPECT_LT((cmd.formation_target_m - vertex).norm(), 1e-4);
  // The position loop's slowest pole (e^{-2t}) leaves ~1e-5 m of the 0.33 m start after 5 s;
  // the formation converges faster (k_c = 2/s, capped at 0.3 m/s). 1 mm bound.
  EXPECT_LT((ee.position_m - vertex).norm(), 1e-3);
  EXPECT_NEAR(ee.pitch_rad, 0.0, 1e-3);
}

// GIVEN a plate (N >= 3) WHEN the agents are configured THEN each carries c_i m_o but no
// c_i J_o, rolls its grasp target and feeds the jerk forward; a bar (N = 2) keeps c_i J_o,
// level targets and no jerk feed-forward.
TEST(AgentPlate, PlateSharesCarryNoInertiaAndRollTheirTargets) {
  for (int agents : {2, 3, 4, 8}) {
    scenario::Scenario sc = make_scenario(scenario::Airframe::kQuadX, 2, agents);
    sc.payload = scenario::default_payload(sc.team);
    const AgentConfig c = make_agent_config(sc, 0);
    EXPECT_DOUBLE_EQ(c.payload.mass_kg, sc.payload.mass_kg / agents) << agents;
    EXPECT_EQ(c.grasp_follows_roll, agents >= 3) << agents;
    EXPECT_EQ(c.gains.jerk_feedforward, agents >= 3) << agents;
    if (agents == 2) {
      EXPECT_DOUBLE_EQ(c.payload.inertia_kgm2(1, 1), 0.5 * sc.payload.inertia_kgm2.y());
    } else {
      EXPECT_EQ(c.payload.inertia_kgm2, Eigen::Matrix3d::Zero()) << agents;
    }
  }
}

// GIVEN agent 1 of four (vertex on payload +y) hovering on its vertex WHEN the setpoint
// accelerates towards +y THEN its grasp target is the vertex rolled about body x by the
// thrust's feed-forward roll (down by R a / sqrt(a^2 + g^2)); with level targets it is not.
TEST(AgentPlate, GraspTargetRollsWithTheThrustsFeedForwardRoll) {
  scenario::Scenario sc = make_scenario(scenario::Airframe::kQuadX, 2, 4);
  sc.payload = scenario::default_payload(sc.team);
  const double a = 1.0;
  auto body_target = [&](bool follow) {
    AgentConfig c = make_agent_config(sc, 1);
    c.grasp_follows_roll = follow;
    AgentCore agent(c);
    AgentInput in;
    in.setpoint.position_m = Eigen::Vector3d(0.0, 0.0, sc.altitude_m);
    in.setpoint.acceleration_mps2 = Eigen::Vector3d(0.0, a, 0.0);
    in.state = hover_state(agent, in.setpoint);
    for (int k = 0; k < 4; ++k) {
      in.peer_target_m[static_cast<std::size_t>(k)] =
          in.setpoint.position_m + agent.formation().offset_m(k, 0.0);
      in.peer_valid[static_cast<std::size_t>(k)] = k != 1;
    }
    return agent.step(in, 0.005).body_target_m;
  };
  const Eigen::Vector3d level = body_target(false);
  const Eigen::Vector3d rolled = body_target(true);
  const double g = make_agent_config(sc, 1).manipulator.gravity_mps2;
  const double r = scenario::formation_radius_m(sc.team);
  const double sin_roll = a / std::hypot(a, g);
  const double cos_roll = g / std::hypot(a, g);
  EXPECT_NEAR(rolled.x() - level.x(), 0.0, 1e-12);
  EXPECT_NEAR(rolled.y() - level.y(), r * (cos_roll - 1.0), 1e-12);
  EXPECT_NEAR(rolled.z() - level.z(), -r * sin_roll, 1e-12);
}

}  // namespace
}  // namespace coflow::agent
