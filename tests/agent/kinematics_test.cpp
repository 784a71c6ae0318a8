// Forward / inverse kinematics of multirotor + planar arm (paper (28)).
#include "coflow/agent/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coflow/agent/rotation.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

ArmParams arm_of(int dof) {
  return manipulator_params_from(test::manipulator(scenario::Airframe::kQuadX, dof)).arm;
}

VectorJ joints(std::initializer_list<double> v) {
  VectorJ q(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

TEST(AgentKinematics, ForwardKinematicsByHand) {
  const ArmParams arm = arm_of(2);  // two 0.2 m links
  const Eigen::Vector3d p(1.0, 2.0, 3.0);
  // All joints 0: hanging straight down, theta_o = pi/2 (the simulator's convention).
  EndEffectorPose e = forward_kinematics(arm, p, Eigen::Matrix3d::Identity(), joints({0.0, 0.0}));
  EXPECT_LT((e.position_m - Eigen::Vector3d(1.0, 2.0, 2.6)).norm(), 1e-15);
  EXPECT_NEAR(e.pitch_rad, M_PI / 2, 1e-7);
  // Shoulder at -90 deg: straight forward along body x, level.
  e = forward_kinematics(arm, p, Eigen::Matrix3d::Identity(), joints({-M_PI / 2, 0.0}));
  EXPECT_LT((e.position_m - Eigen::Vector3d(1.4, 2.0, 3.0)).norm(), 1e-15);
  EXPECT_NEAR(e.pitch_rad, 0.0, 1e-15);
  // Positive shoulder swings the tip towards -x.
  e = forward_kinematics(arm, p, Eigen::Matrix3d::Identity(), joints({M_PI / 2, 0.0}));
  EXPECT_LT((e.position_m - Eigen::Vector3d(0.6, 2.0, 3.0)).norm(), 1e-15);
  // Elbow: first link forward, second back down.
  e = forward_kinematics(arm, p, Eigen::Matrix3d::Identity(), joints({-M_PI / 2, M_PI / 2}));
  EXPECT_LT((e.position_m - Eigen::Vector3d(1.2, 2.0, 2.8)).norm(), 1e-15);
  // Body yawed 90 deg: the forward arm points along world y.
  e = forward_kinematics(arm, p, rotation_from_euler(0.0, 0.0, M_PI / 2), joints({-M_PI / 2, 0.0}));
  EXPECT_LT((e.position_m - Eigen::Vector3d(1.0, 2.4, 3.0)).norm(), 1e-15);
}

// GIVEN random states across the workspace (tilt up to 0.4 rad, any yaw, joints inside
// their limits) WHEN the IK solves for the FK's end-effector pose with the same tilt
// THEN the FK of the IK solution lands on the same position and theta_o.
class AgentKinematicsRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(AgentKinematicsRoundTrip, FkOfIkReproducesTheTarget) {
  const int dof = GetParam();
  const ArmParams arm = arm_of(dof);
  std::mt19937_64 rng(1000 + static_cast<unsigned>(dof));
  const int cases = test::property_cases(2000);
  for (int c = 0; c < cases; ++c) {
    const double roll = test::uniform(rng, -0.4, 0.4);
    const double pitch = test::uniform(rng, -0.4, 0.4);
    const double yaw = test::uniform(rng, -M_PI, M_PI);
    VectorJ q(dof), nominal(dof);
    for (int j = 0; j < dof; ++j) {
      q[j] = test::uniform(rng, -1.2, 1.2);
      nominal[j] = q[j] + test::uniform(rng, -0.05, 0.05);
    }
    const Eigen::Vector3d p(test::uniform(rng, -5, 5), test::uniform(rng, -5, 5),
                            test::uniform(rng, 0.5, 3.0));
    const Eigen::Matrix3d r = rotation_from_euler(roll, pitch, yaw);
    const EndEffectorPose e = forward_kinematics(arm, p, r, q);

    EndEffectorTarget target;
    target.position_m = e.position_m;
    target.pitch_rad = e.pitch_rad;
    target.yaw_rad = yaw;
    const IkSolution s = inverse_kinematics(arm, target, roll, pitch, nominal);
    ASSERT_EQ(s.status, IkStatus::kOk) << "case " << c;
    const EndEffectorPose back = forward_kinematics(
        arm, s.body_position_m, rotation_from_euler(roll, pitch, s.yaw_rad), s.joints_rad);
    // Closed form: only round-off (a few ulps of metres and radians) separates them.
    ASSERT_LT((back.position_m - e.position_m).norm(), 1e-12) << "case " << c;
    // theta_o compared through sin(theta_o) = z_ee . z (asin is ill-conditioned at +-pi/2).
    ASSERT_NEAR(back.rotation(2, 2), e.rotation(2, 2), 1e-12) << "case " << c;
    for (int j = 0; j < dof; ++j) {
      ASSERT_GE(s.joints_rad[j], arm.joint_min_rad[static_cast<std::size_t>(j)]);
      ASSERT_LE(s.joints_rad[j], arm.joint_max_rad[static_cast<std::size_t>(j)]);
    }
    // The tip's pitch has two IK branches (forward / folded back), 2 acos(|ratio|) apart;
    // the IK takes the one nearer the nominal, which is within 0.05 rad per joint of q.
    // Where the branches are further apart than that, the joints' sum is q's, and without
    // redundancy (n = 1) the joint and the body position are unique.
    const double ratio =
        std::sin(e.pitch_rad) / std::hypot(std::sin(pitch), std::cos(pitch) * std::cos(roll));
    const bool branches_apart =
        2.0 * std::acos(std::fmin(1.0, std::fabs(ratio))) > 2.0 * 0.05 * dof + 0.1;
    if (branches_apart) {
      ASSERT_NEAR(s.joints_rad.sum(), q.sum(), 1e-9) << "case " << c;
      if (dof == 1) {
        ASSERT_NEAR(s.joints_rad[0], q[0], 1e-9);
        ASSERT_LT((s.body_position_m - p).norm(), 1e-12);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ArmDof, AgentKinematicsRoundTrip, ::testing::Values(1, 2, 3));

TEST(AgentKinematics, RedundantArmStaysNearestToTheNominalPosture) {
  const ArmParams arm = arm_of(2);
  EndEffectorTarget t;
  t.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  const IkSolution s = inverse_kinematics(arm, t, 0.0, 0.0, joints({-1.0, -0.3}));
  // Level tip forward: q1 + q2 = -pi/2; the nearest point of that line to (-1.0, -0.3)
  // moves both joints by the same (-pi/2 + 1.3) / 2.
  const double shift = (-M_PI / 2 + 1.3) / 2;
  EXPECT_NEAR(s.joints_rad[0], -1.0 + shift, 1e-12);
  EXPECT_NEAR(s.joints_rad[1], -0.3 + shift, 1e-12);
}

TEST(AgentKinematics, ArmCompensatesBodyPitch) {
  // Underactuated body pitched nose-down by 0.2 rad: a 1-DOF forward arm must turn
  // 0.2 rad further (to -pi/2 - 0.2) to keep the end effector level (theta_o = 0).
  const ArmParams arm = arm_of(1);
  EndEffectorTarget t;
  t.position_m = Eigen::Vector3d(1.0, 0.0, 1.0);
  const IkSolution s = inverse_kinematics(arm, t, 0.0, 0.2, joints({-M_PI / 2}));
  EXPECT_EQ(s.status, IkStatus::kOk);
  EXPECT_NEAR(s.joints_rad[0], -M_PI / 2 - 0.2, 1e-12);
}

TEST(AgentKinematics, JointLimitIsClampedAndReported) {
  ArmParams arm = arm_of(2);
  arm.joint_min_rad = {-0.3, -0.3};
  arm.joint_max_rad = {0.3, 0.3};
  EndEffectorTarget t;
  t.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  t.pitch_rad = 0.0;  // level: needs q1 + q2 = +-pi/2, beyond +-0.6
  const IkSolution s = inverse_kinematics(arm, t, 0.0, 0.0, joints({0.1, 0.1}));
  EXPECT_EQ(s.status, IkStatus::kJointLimit);
  EXPECT_NEAR(s.joints_rad[0], 0.3, 1e-15);
  EXPECT_NEAR(s.joints_rad[1], 0.3, 1e-15);
  // The position is still met: the body moves instead.
  const EndEffectorPose back =
      forward_kinematics(arm, s.body_position_m, Eigen::Matrix3d::Identity(), s.joints_rad);
  EXPECT_LT((back.position_m - t.position_m).norm(), 1e-12);
}

TEST(AgentKinematics, UnreachableOrientationUnderLargeRollIsReported) {
  // Rolled by 1.2 rad the arm plane is tilted: the tip can dip at most asin(cos 1.2).
  const ArmParams arm = arm_of(2);
  EndEffectorTarget t;
  t.position_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  t.pitch_rad = 0.6;
  const IkSolution s = inverse_kinematics(arm, t, 1.2, 0.0, joints({0.0, 0.0}));
  EXPECT_EQ(s.status, IkStatus::kOrientationUnreachable);
  const EndEffectorPose back =
      forward_kinematics(arm, s.body_position_m, rotation_from_euler(1.2, 0.0, 0.0), s.joints_rad);
  EXPECT_LT((back.position_m - t.position_m).norm(), 1e-12);
  EXPECT_NEAR(back.pitch_rad, std::asin(std::cos(1.2)), 1e-9);  // nearest reachable
}

}  // namespace
}  // namespace coflow::agent
