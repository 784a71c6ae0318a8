// The four adapters, the only places where core types and IDL types meet: every field
// lands where the other side reads it, and what they produce passes the validation that
// every reader applies (coflow::dds::invalid_reason).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "coflow/agent/failsafe.hpp"
#include "coflow/agent/node/adapter.hpp"
#include "coflow/mocap/node/adapter.hpp"
#include "coflow/planner/node/adapter.hpp"
#include "coflow/planner/team_watch.hpp"
#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/node/adapter.hpp"

namespace {

namespace msg = coflow::msg;
using coflow::dds::invalid_reason;

// --- agent --------------------------------------------------------------------------

TEST(AgentAdapter, SetpointReachesTheCoreFieldByField) {
  msg::CentroidSetpoint m;
  m.position_m().x(1.0);
  m.position_m().y(2.0);
  m.position_m().z(1.5);
  m.velocity_mps().x(0.3);
  m.acceleration_mps2().y(-0.2);
  m.payload_yaw_rad(0.4);
  const auto s = coflow::agent::adapter::from_msg(m);
  EXPECT_EQ(s.position_m, Eigen::Vector3d(1.0, 2.0, 1.5));
  EXPECT_EQ(s.velocity_mps, Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_EQ(s.acceleration_mps2, Eigen::Vector3d(0.0, -0.2, 0.0));
  EXPECT_EQ(s.payload_yaw_rad, 0.4);
}

TEST(AgentAdapter, OnboardStateTakesOnlyTheJointsTheArmHas) {
  msg::OnboardState m;
  m.position_m().z(1.2);
  m.velocity_mps().x(0.5);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  m.orientation().w(q.w());
  m.orientation().z(q.z());
  m.angular_velocity_rad_s().y(0.1);
  m.joint_count(3);
  m.joints_rad({0.1, 0.2, 0.3, 0.0, 0.0, 0.0});
  m.joint_rates_rad_s({1.0, 2.0, 3.0, 0.0, 0.0, 0.0});
  const auto s = coflow::agent::adapter::from_msg(m, 2);  // a 2-DOF arm: the third is ignored
  ASSERT_EQ(s.joints_rad.size(), 2);
  EXPECT_EQ(s.joints_rad[1], 0.2);
  EXPECT_EQ(s.joint_rates_rad_s[0], 1.0);
  EXPECT_EQ(s.position_m.z(), 1.2);
  EXPECT_NEAR((s.rotation - q.toRotationMatrix()).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.angular_velocity_rad_s.y(), 0.1);
  // Fewer joints on the wire than the arm has: the rest are zero, never garbage.
  m.joint_count(1);
  const auto t = coflow::agent::adapter::from_msg(m, 2);
  EXPECT_EQ(t.joints_rad[1], 0.0);
}

TEST(AgentAdapter, HealthAndModeRoundTripAndAFaultIsNotFlyingItsFormation) {
  using coflow::agent::FlightMode;
  namespace a = coflow::agent::adapter;
  for (FlightMode m : {FlightMode::kNominal, FlightMode::kHold, FlightMode::kLand})
    EXPECT_EQ(a::mode_of(a::health_of(m)), m);
  EXPECT_EQ(a::mode_of(msg::HEALTH_FAULT), FlightMode::kHold);
}

// GIVEN an agent's operator flags WHEN missions arrive THEN hold is set by HOLD and lifted by
// GO; LAND and ABORT each set the landing, which GO does not lift (landing is latched until
// the processes restart: docs/failsafe.md); ARM and DISARM (the PX4 bridges') touch neither.
TEST(AgentAdapter, MissionsSetAndLiftTheOperatorsHoldAndLand) {
  namespace a = coflow::agent::adapter;
  auto after = [](std::initializer_list<std::uint8_t> commands) {
    std::pair<bool, bool> hold_land{false, false};
    msg::Mission m;
    for (std::uint8_t c : commands) {
      m.command(c);
      a::apply_mission(m, hold_land.first, hold_land.second);
    }
    return hold_land;
  };
  using HoldLand = std::pair<bool, bool>;
  EXPECT_EQ(after({msg::MISSION_HOLD}), HoldLand(true, false));
  EXPECT_EQ(after({msg::MISSION_HOLD, msg::MISSION_GO}), HoldLand(false, false));
  EXPECT_EQ(after({msg::MISSION_LAND}), HoldLand(false, true));
  EXPECT_EQ(after({msg::MISSION_HOLD, msg::MISSION_LAND}), HoldLand(true, true));
  EXPECT_EQ(after({msg::MISSION_LAND, msg::MISSION_GO}), HoldLand(false, true));
  EXPECT_EQ(after({msg::MISSION_ABORT}), HoldLand(false, true));
  EXPECT_EQ(after({msg::MISSION_ARM, msg::MISSION_DISARM}), HoldLand(false, false));
  EXPECT_EQ(after({msg::MISSION_HOLD, msg::MISSION_ARM}), HoldLand(true, false));
}

TEST(AgentAdapter, CommandAndStateCarryTheCycleAndPassValidation) {
  coflow::agent::ActuatorCommand c;
  c.rotor_count = 6;
  for (int k = 0; k < 6; ++k) c.rotor_speed_rad_s[static_cast<std::size_t>(k)] = 500.0 + k;
  c.joint_count = 2;
  c.joint_position_rad[1] = -0.4;
  c.joint_torque_nm[0] = 0.7;
  c.saturation_flags = 0b100;
  c.formation_target_m = Eigen::Vector3d(3.0, 0.5, 1.0);
  const msg::ActuatorCommand m =
      coflow::agent::adapter::to_msg(c, 2, 17, 85000000, msg::HEALTH_HOLD);
  EXPECT_EQ(m.agent_id(), 2u);
  EXPECT_EQ(m.step(), 17u);
  EXPECT_EQ(m.sample_time_ns(), 85000000u);
  EXPECT_EQ(m.rotor_count(), 6);
  EXPECT_EQ(m.rotor_speed_rad_s()[5], 505.0);
  EXPECT_EQ(m.joint_command_rad()[1], -0.4);
  EXPECT_EQ(m.joint_torque_nm()[0], 0.7);
  EXPECT_EQ(m.saturation_flags(), 0b100u);
  EXPECT_EQ(m.health(), msg::HEALTH_HOLD);
  EXPECT_EQ(invalid_reason(m), nullptr);
  // The command carries the same formation target as the state: the lockstep clock hands
  // it to the peers from there.
  msg::TeamAnswer a;
  a.answered(true);
  a.formation_target_m(m.formation_target_m());
  EXPECT_EQ(coflow::agent::adapter::target_of(a), c.formation_target_m);
  msg::ActuatorCommand bad = m;
  bad.formation_target_m().y(std::nan(""));
  EXPECT_NE(invalid_reason(bad), nullptr);
  const msg::AgentState st = coflow::agent::adapter::state_msg(c, 2, 17, 85000000, msg::HEALTH_OK);
  EXPECT_EQ(coflow::agent::adapter::target_of(st), c.formation_target_m);
  EXPECT_EQ(st.step(), 17u);
  EXPECT_EQ(st.sample_time_ns(), 85000000u);
  EXPECT_EQ(invalid_reason(st), nullptr);
}

// The lockstep clock's team part is checked like the samples it stands in for: a bad
// answer or onboard state never reaches an agent or the planner.
TEST(ClockValidation, TheTeamAndOnboardPartsAreCheckedLikeTheirTopics) {
  msg::Clock c;
  c.dt_s(0.005);
  c.team().resize(3);
  c.onboard().resize(3);
  for (std::uint32_t i = 0; i < 3; ++i) {
    c.onboard()[i].agent_id(i + 1);
    c.onboard()[i].orientation().w(1.0);
    c.team()[i].answered(true);
  }
  EXPECT_EQ(invalid_reason(c), nullptr);
  msg::Clock past = c;
  past.team().resize(17);
  EXPECT_NE(invalid_reason(past), nullptr);
  msg::Clock other_size = c;
  other_size.onboard().resize(2);
  EXPECT_NE(invalid_reason(other_size), nullptr);
  msg::Clock nan_target = c;
  nan_target.team()[2].formation_target_m().x(std::nan(""));
  EXPECT_NE(invalid_reason(nan_target), nullptr);
  msg::Clock health = c;
  health.team()[1].health(9);
  EXPECT_NE(invalid_reason(health), nullptr);
  msg::Clock swapped = c;
  swapped.onboard()[0].agent_id(2);
  EXPECT_NE(invalid_reason(swapped), nullptr);
  msg::Clock bad_onboard = c;
  bad_onboard.onboard()[1].velocity_mps().z(std::nan(""));
  EXPECT_NE(invalid_reason(bad_onboard), nullptr);
  // Not included (PX4's path, the wall clock): nothing to look at; unanswered entries are
  // not looked at either.
  bad_onboard.onboard().clear();
  EXPECT_EQ(invalid_reason(bad_onboard), nullptr);
  nan_target.team()[2].answered(false);
  EXPECT_EQ(invalid_reason(nan_target), nullptr);
}

// The leader holds the team for an agent silent as long as its peers wait for it.
TEST(PlannerAdapter, TheLeadersSilenceDefaultIsTheAgentsPeerTimeOut) {
  EXPECT_EQ(coflow::planner::kDefaultAgentSilence_s,
            coflow::agent::FailsafeParams{}.peer_timeout_s);
}

// --- planner ------------------------------------------------------------------------

TEST(PlannerAdapter, SetpointCarriesTheFilteredAndTheDesiredCentroid) {
  coflow::planner::Setpoint sp;
  sp.position_m = {1.0, -2.0};
  sp.velocity_mps = {0.5, 0.1};
  sp.acceleration_mps2 = {0.0, 0.2};
  sp.jerk_mps3 = {-0.3, 0.4};
  sp.kappa_per_m = 1.5;
  sp.status = coflow::planner::Status::kCruising;
  const msg::CentroidSetpoint m =
      coflow::planner::adapter::to_msg(sp, {1.1, -2.1}, 1.3, 9, 45000000);
  EXPECT_EQ(m.position_m().z(), 1.3);
  EXPECT_EQ(m.velocity_mps().y(), 0.1);
  EXPECT_EQ(m.velocity_mps().z(), 0.0);
  EXPECT_EQ(m.acceleration_mps2().y(), 0.2);
  EXPECT_EQ(m.jerk_mps3().x(), -0.3);
  EXPECT_EQ(m.jerk_mps3().z(), 0.0);
  EXPECT_EQ(m.kappa_per_m(), 1.5);
  EXPECT_EQ(m.status(), msg::PLAN_CRUISING);
  EXPECT_EQ(m.desired_position_m().x(), 1.1);
  EXPECT_EQ(m.step(), 9u);
  EXPECT_EQ(invalid_reason(m), nullptr);
  // What an agent reads back of it: the jerk it feeds forward.
  EXPECT_EQ(coflow::agent::adapter::from_msg(m).jerk_mps3, Eigen::Vector3d(-0.3, 0.4, 0.0));
  msg::CentroidSetpoint nan_jerk = m;
  nan_jerk.jerk_mps3().y(std::nan(""));
  EXPECT_NE(invalid_reason(nan_jerk), nullptr);
  // What the simulator reads back of it.
  EXPECT_EQ(coflow::sim::adapter::position_xy(m), Eigen::Vector2d(1.0, -2.0));
  EXPECT_EQ(coflow::sim::adapter::desired_xy(m), Eigen::Vector2d(1.1, -2.1));
}

TEST(PlannerAdapter, EveryStatusHasItsCodeAndHealthAndMissionsMapToTheTeamWatch) {
  using coflow::planner::AgentHealth;
  using coflow::planner::OperatorCommand;
  using coflow::planner::Status;
  namespace a = coflow::planner::adapter;
  EXPECT_EQ(a::to_msg(Status::kStarting), msg::PLAN_STARTING);
  EXPECT_EQ(a::to_msg(Status::kArrived), msg::PLAN_ARRIVED);
  EXPECT_EQ(a::to_msg(Status::kHolding), msg::PLAN_HOLDING);
  EXPECT_EQ(a::to_msg(Status::kFailed), msg::PLAN_FAILED);
  EXPECT_EQ(a::health_of(msg::HEALTH_OK), AgentHealth::kNominal);
  EXPECT_EQ(a::health_of(msg::HEALTH_LANDING), AgentHealth::kLanding);
  EXPECT_EQ(a::health_of(msg::HEALTH_FAULT), AgentHealth::kFault);
  msg::Mission m;
  m.command(msg::MISSION_GO);
  EXPECT_EQ(a::command_of(m), OperatorCommand::kGo);
  m.command(msg::MISSION_HOLD);
  EXPECT_EQ(a::command_of(m), OperatorCommand::kHold);
  m.command(msg::MISSION_LAND);
  EXPECT_EQ(a::command_of(m), OperatorCommand::kLand);
  m.command(msg::MISSION_ABORT);
  EXPECT_EQ(a::command_of(m), OperatorCommand::kAbort);
  msg::Obstacle o;
  o.center_m().x(3.0);
  o.radius_m(0.3);
  EXPECT_EQ(a::from_msg(o).center_m, Eigen::Vector2d(3.0, 0.0));
  EXPECT_EQ(a::from_msg(o).radius_m, 0.3);
}

// --- simulator ----------------------------------------------------------------------

TEST(SimAdapter, CommandsReachTheSimulatorAsPositionServoTargetsWithFeedForward) {
  msg::ActuatorCommand m;
  m.rotor_count(4);
  m.rotor_speed_rad_s({600, 610, 620, 630, 999, 999});
  m.joint_count(2);
  m.joint_command_rad({0.1, -0.2, 9.0, 0, 0, 0});
  m.joint_torque_nm({0.5, 0.6, 9.0, 0, 0, 0});
  coflow::sim::RotorVector rotors;
  coflow::sim::ArmCommand arm;
  coflow::sim::adapter::from_msg(m, rotors, arm);
  EXPECT_EQ(rotors[3], 630.0);
  EXPECT_EQ(rotors[4], 0.0);  // past rotor_count
  EXPECT_EQ(arm.mode, coflow::sim::ArmCommandMode::kPosition);
  EXPECT_EQ(arm.value[1], -0.2);
  EXPECT_EQ(arm.feedforward_nm[0], 0.5);
  EXPECT_EQ(arm.value[2], 0.0);  // past joint_count
}

TEST(SimAdapter, OnboardTruthPosesAndObstaclesPassValidation) {
  coflow::scenario::Scenario sc;
  sc.name = "adapter";
  sc.goal_m = {5.0, 0.0};
  const coflow::sim::Simulator sim(sc, coflow::sim::SimConfig{});
  const msg::OnboardState o = coflow::sim::adapter::onboard(sim, 2, 4);
  EXPECT_EQ(o.agent_id(), 2u);
  EXPECT_EQ(o.step(), 4u);
  EXPECT_EQ(o.joint_count(), sc.manipulator.arm_dof);
  EXPECT_EQ(coflow::dds::to_eigen(o.position_m()), sim.agent(2).body.position_m);
  EXPECT_EQ(invalid_reason(o), nullptr);
  const msg::Truth t = coflow::sim::adapter::truth(sim, 4);
  EXPECT_EQ(t.agent_count(), 2);
  EXPECT_EQ(coflow::dds::to_eigen(t.agents()[1].position_m()), sim.agent(2).body.position_m);
  EXPECT_EQ(invalid_reason(t), nullptr);
  coflow::sim::MocapFrame f;
  f.frame_number = 12;
  f.exposure_time_ns = 100;
  f.release_time_ns = 200;
  f.latency_s = 1e-7;
  coflow::sim::MocapSample s;
  s.body_id = 1;
  s.position_m = {1.0, 2.0, 3.0};
  s.valid = true;
  const msg::MocapPose p = coflow::sim::adapter::to_msg(f, s);
  EXPECT_EQ(p.frame_number(), 12u);
  EXPECT_EQ(p.sample_time_ns(), 200u);
  EXPECT_EQ(coflow::agent::adapter::position_of(p), s.position_m);
  EXPECT_EQ(invalid_reason(p), nullptr);
  coflow::sim::ObstacleDetection d;
  d.id = 3;
  d.center_m = {3.0, 0.1};
  d.radius_m = 0.3;
  d.first_seen_ns = 7;
  const msg::Obstacle ob = coflow::sim::adapter::to_msg(d);
  EXPECT_EQ(ob.id(), 3u);
  EXPECT_EQ(coflow::planner::adapter::from_msg(ob).center_m, d.center_m);
  EXPECT_EQ(invalid_reason(ob), nullptr);
}

// --- motion-capture bridge ----------------------------------------------------------

TEST(MocapAdapter, APoseIsStampedOnPublicationAndItsLatencyIsNeverNegative) {
  coflow::mocap::BodyPose b;
  b.agent_id = 2;
  b.frame_number = 40;
  b.exposure_time_ns = 1000000;
  b.position_m = {0.5, 0.25, 1.0};
  b.valid = true;
  const msg::MocapPose m = coflow::mocap::adapter::to_msg(b, 6000000);
  EXPECT_EQ(m.body_id(), 2u);  // the agent it belongs to, not Motive's body id
  EXPECT_EQ(m.sample_time_ns(), 6000000u);
  EXPECT_DOUBLE_EQ(m.latency_s(), 0.005);
  EXPECT_EQ(invalid_reason(m), nullptr);
  // A clock step that puts the exposure after publication must not make a negative age.
  EXPECT_EQ(coflow::mocap::adapter::to_msg(b, 500000).latency_s(), 0.0);
}

}  // namespace
