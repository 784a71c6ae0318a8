#pragma once
// Fixed capacities and Eigen types of the agent core. Every container used in a control
// cycle has a compile-time maximum size, so a cycle never touches the heap. The rotors' are
// coflow's rotor model's (coflow/vehicle/rotors.hpp), shared with the PX4 core.

#include <Eigen/Core>

#include "coflow/scenario/scenario.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace coflow::agent {

using vehicle::kMaxRotors;
constexpr int kMaxArmDof = 6;                       // scenario validation allows 1..6 joints
constexpr int kMaxDof = 6 + kMaxArmDof;             // q = [position(3), Euler ZYX(3), joints(n)]
constexpr int kMaxAgents = scenario::kMaxTeamSize;  // team size the formation can hold

constexpr int kPosIdx = 0;    // q[0..2]: body position [m; world]
constexpr int kEulerIdx = 3;  // q[3..5]: roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll))
constexpr int kJointIdx = 6;  // q[6..]: arm joint angles [rad], relative, about body y

using VectorQ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using MatrixQ = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Jacobian3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDof>;
using VectorJ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxArmDof, 1>;
using vehicle::AllocationMatrix;
using vehicle::AllocationPinv;
using vehicle::VectorR;

}  // namespace coflow::agent
