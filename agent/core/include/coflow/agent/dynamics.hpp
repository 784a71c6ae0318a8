#pragma once
// Decentralized dynamics of one aerial manipulator with its payload share (paper (1)-(8)):
//   D(q) q'' + C(q, q') q' + G(q) = tau,  D = M_i + c_i M_o,  C = Q_i + c_i Q_o + ...,
//   G = W_i + c_i W_o,
// q = [p, roll, pitch, yaw, joints], tau the generalized forces (world force on the body
// centre, Euler-angle torques T^T R M_body, joint torques).
//
// The model is a tree of rigid parts: the multirotor body (mass + inertia at the origin),
// each link (point mass at its midpoint) and the payload share (c_i m_o and c_i J_o,
// rigidly attached to the end effector: the rigid grasp). For every part the linear and
// angular Jacobians J_v, J_w and their time derivatives are built analytically, and
//   D = sum m J_v^T J_v + J_w^T I_w J_w
//   C = sum m J_v^T J_v' + J_w^T (I_w J_w' + [w]x I_w J_w)
//   G = sum m g J_v^T e_z
// This factorisation of the Coriolis vector makes D' - 2C skew-symmetric (docs/agent.md).
// The payload share can also be formed the paper's way, through the grasp matrix E_i (3)
// and the end-effector twist (5): c_i M_o = J_e^T E_i^-1 H_o E_i^-T J_e (8);
// payload_share_via_grasp_matrix() does that, and a test checks the two agree.

#include <array>

#include "coflow/agent/params.hpp"
#include "coflow/agent/types.hpp"

namespace coflow::agent {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;

// Grasp matrix E_i of (3): maps the end-effector wrench to the payload-centre wrench;
// r_m = p_ee - p_payload [m; world].
Matrix6 grasp_matrix(const Eigen::Vector3d& r_m);

struct DynamicsTerms {
  MatrixQ D;          // [SI] D_i = M_i + c_i M_o, symmetric positive definite
  MatrixQ C;          // [SI] C_i (Coriolis/centripetal), C q' is the Coriolis vector
  VectorQ G;          // [SI] G_i = W_i + c_i W_o
  MatrixQ D_payload;  // [SI] c_i M_o (part of D)
  MatrixQ C_payload;  // [SI] c_i (Q_o + J^T E^-1 H_o E^-T J') (part of C)
  VectorQ G_payload;  // [SI] c_i W_o (part of G)
};

class DynamicsModel {
 public:
  DynamicsModel(const ManipulatorParams& params, const PayloadShare& payload);

  int dof() const { return dof_; }
  // Fills D, C, G for the state (q [m, rad], qd [m/s, rad/s]); no allocation.
  void compute(const VectorQ& q, const VectorQ& qd, DynamicsTerms& out) const;
  // Paper form of the payload share inertia via the grasp matrix (for tests and docs).
  MatrixQ payload_share_via_grasp_matrix(const VectorQ& q) const;
  // Linear Jacobian of the end-effector tip and angular Jacobian of the last link.
  void end_effector_jacobian(const VectorQ& q, Jacobian6& j) const;
  // q'' = D^-1 (tau - C q' - G).
  VectorQ acceleration(const VectorQ& q, const VectorQ& qd, const VectorQ& tau) const;

  const ManipulatorParams& params() const { return params_; }
  const PayloadShare& payload() const { return payload_; }

 private:
  struct Part {
    int link{-1};                                      // -1: the body, j: arm link j
    Eigen::Vector3d point_m{Eigen::Vector3d::Zero()};  // [m; link frame, from link origin]
    double mass_kg{0.0};
    Eigen::Matrix3d inertia_kgm2{Eigen::Matrix3d::Zero()};  // [kg m^2; link frame]
    bool payload{false};
  };
  struct PartJacobians {
    Jacobian3 jv, jv_dot, jw, jw_dot;
    Eigen::Vector3d omega_rad_s;  // [rad/s; world] angular velocity of the part's frame
    Eigen::Matrix3d rotation;     // part frame -> world
  };
  struct Kinematics;  // per-state quantities shared by all parts (defined in the .cpp)
  void kinematics(const VectorQ& q, const VectorQ& qd, Kinematics& k) const;
  void part_jacobians(const Part& part, const Kinematics& k, PartJacobians& pj) const;

  ManipulatorParams params_;
  PayloadShare payload_;
  int dof_{6};
  int part_count_{0};
  std::array<Part, kMaxArmDof + 2> parts_{};
};

}  // namespace coflow::agent
