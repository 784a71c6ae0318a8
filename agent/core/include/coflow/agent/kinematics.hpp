#pragma once
// Forward and inverse kinematics of a multirotor carrying an n-DOF planar arm (paper
// (28) and [11]). Generalized coordinates q = [p (3), roll, pitch, yaw, joints (n)].
//
// The multirotor is underactuated: roll and pitch follow from the thrust direction, so
// the IK takes them as given and solves for what it may choose: the body position, the
// yaw and the arm joints. The end-effector target is [x, y, z, theta_o] (the paper's
// [x, y, z, cos(theta_o)]; theta_o itself is taken so that its sign is not lost):
// theta_o is the pitch of the end-effector's approach axis (the last link's direction)
// below the horizon (0: level, pi/2: pointing down, which is the arm hanging).

#include <array>

#include "coflow/agent/params.hpp"
#include "coflow/agent/types.hpp"

namespace coflow::agent {

// Arm geometry in the body frame for one joint configuration.
struct ArmChain {
  int dof{0};
  std::array<double, kMaxArmDof> phi_rad{};                // [rad] cumulative angle of link j
  std::array<Eigen::Vector3d, kMaxArmDof + 1> origin_m{};  // [m; body] joint j origin; [dof] = tip
};

ArmChain arm_chain(const ArmParams& arm, const VectorJ& joints_rad);

struct EndEffectorPose {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};    // [m; world]
  Eigen::Matrix3d rotation{Eigen::Matrix3d::Identity()};  // end effector -> world
  double pitch_rad{0.0};  // [rad] theta_o: angle of the approach axis below the horizon
};

EndEffectorPose forward_kinematics(const ArmParams& arm, const Eigen::Vector3d& body_position_m,
                                   const Eigen::Matrix3d& body_rotation, const VectorJ& joints_rad);

struct EndEffectorTarget {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};  // [m; world] x_i^d with altitude z_i^d
  double pitch_rad{0.0};  // [rad] theta_o (cos(theta_o) = 1 while carrying)
  double yaw_rad{0.0};    // [rad] body yaw that turns the arm's plane towards the grasp
};

enum class IkStatus {
  kOk = 0,
  kJointLimit,              // the orientation needs more than the joint limits allow: clamped
  kOrientationUnreachable,  // tilt makes theta_o unreachable by > 0.02 rad: nearest taken
};

struct IkSolution {
  Eigen::Vector3d body_position_m{Eigen::Vector3d::Zero()};  // [m; world]
  double yaw_rad{0.0};                                       // [rad]
  VectorJ joints_rad;                                        // [rad]
  IkStatus status{IkStatus::kOk};
};

// Closed-form IK. The arm's total angle is fixed by theta_o and the body tilt; for a
// redundant arm (n >= 2) the joints are the ones nearest to `nominal_joints_rad` (least
// squares on the hyperplane sum(q) = total, joint limits enforced by redistribution);
// then the body is placed so that the tip lands on the target. The end-effector position
// is always met exactly; theta_o is met unless the status says otherwise.
IkSolution inverse_kinematics(const ArmParams& arm, const EndEffectorTarget& target,
                              double roll_rad, double pitch_rad, const VectorJ& nominal_joints_rad);

}  // namespace coflow::agent
