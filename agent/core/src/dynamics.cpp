#include "coflow/agent/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "coflow/agent/kinematics.hpp"
#include "coflow/agent/rotation.hpp"

namespace coflow::agent {

namespace {
const Eigen::Vector3d kEy(0.0, 1.0, 0.0);
const Eigen::Vector3d kEz(0.0, 0.0, 1.0);
}  // namespace

Matrix6 grasp_matrix(const Eigen::Vector3d& r_m) {
  Matrix6 e = Matrix6::Identity();
  e.block<3, 3>(3, 0) = skew(r_m);
  return e;
}

struct DynamicsModel::Kinematics {
  Eigen::Matrix3d r;  // body -> world
  Eigen::Matrix3d t;  // Euler rate matrix
  Eigen::Matrix3d t_dot;
  Eigen::Vector3d omega;  // [rad/s; world] body angular velocity
  ArmChain chain;
  std::array<Eigen::Vector3d, kMaxArmDof + 1> origin_dot{};  // [m/s; body] joint origins
  std::array<double, kMaxArmDof> phi_dot{};                  // [rad/s] cumulative rates
  VectorQ qd;
};

DynamicsModel::DynamicsModel(const ManipulatorParams& params, const PayloadShare& payload)
    : params_(params), payload_(payload), dof_(params.dof()) {
  Part body;
  body.link = -1;
  body.mass_kg = params_.body_mass_kg;
  body.inertia_kgm2 = params_.body_inertia_kgm2.asDiagonal();
  parts_[static_cast<std::size_t>(part_count_++)] = body;
  for (int j = 0; j < params_.arm.dof; ++j) {
    Part link;
    link.link = j;
    link.point_m =
        Eigen::Vector3d(0.0, 0.0, -0.5 * params_.arm.link_length_m[static_cast<std::size_t>(j)]);
    link.mass_kg = params_.arm.link_mass_kg[static_cast<std::size_t>(j)];
    parts_[static_cast<std::size_t>(part_count_++)] = link;
  }
  if (payload_.mass_kg > 0.0 && params_.arm.dof > 0) {
    const int last = params_.arm.dof - 1;
    Part load;
    load.link = last;
    load.point_m =
        Eigen::Vector3d(0.0, 0.0, -params_.arm.link_length_m[static_cast<std::size_t>(last)]) +
        payload_.com_in_ee_m;
    load.mass_kg = payload_.mass_kg;
    load.inertia_kgm2 = payload_.inertia_kgm2;
    load.payload = true;
    parts_[static_cast<std::size_t>(part_count_++)] = load;
  }
}

void DynamicsModel::kinematics(const VectorQ& q, const VectorQ& qd, Kinematics& k) const {
  const double roll = q[kEulerIdx], pitch = q[kEulerIdx + 1], yaw = q[kEulerIdx + 2];
  k.r = rotation_from_euler(roll, pitch, yaw);
  k.t = euler_rate_matrix(pitch, yaw);
  k.t_dot = euler_rate_matrix_dot(pitch, yaw, qd[kEulerIdx + 1], qd[kEulerIdx + 2]);
  k.omega = k.t * qd.segment<3>(kEulerIdx);
  const int n = params_.arm.dof;
  k.chain = arm_chain(params_.arm, q.segment(kJointIdx, n));
  k.qd = qd;
  double rate = 0.0;
  for (int j = 0; j < n; ++j) {
    rate += qd[kJointIdx + j];
    k.phi_dot[static_cast<std::size_t>(j)] = rate;
  }
  for (int l = 0; l <= n; ++l) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    const Eigen::Vector3d& o = k.chain.origin_m[static_cast<std::size_t>(l)];
    for (int m = 0; m < l; ++m)
      v += qd[kJointIdx + m] * kEy.cross(o - k.chain.origin_m[static_cast<std::size_t>(m)]);
    k.origin_dot[static_cast<std::size_t>(l)] = v;
  }
}

void DynamicsModel::part_jacobians(const Part& part, const Kinematics& k, PartJacobians& pj) const {
  const int n = dof_;
  pj.jv.setZero(3, n);
  pj.jv_dot.setZero(3, n);
  pj.jw.setZero(3, n);
  pj.jw_dot.setZero(3, n);

  // Part point in the body frame and its body-frame velocity from the joints.
  Eigen::Vector3d r = part.point_m;
  Eigen::Matrix3d r_link = Eigen::Matrix3d::Identity();
  double phi_dot = 0.0;
  if (part.link >= 0) {
    const auto j = static_cast<std::size_t>(part.link);
    r_link = rot_y(k.chain.phi_rad[j]);
    r = k.chain.origin_m[j] + r_link * part.point_m;
    phi_dot = k.phi_dot[j];
  }
  Eigen::Vector3d r_dot = Eigen::Vector3d::Zero();
  for (int l = 0; l <= part.link; ++l)
    r_dot += k.qd[kJointIdx + l] * kEy.cross(r - k.chain.origin_m[static_cast<std::size_t>(l)]);

  const Eigen::Vector3d w = k.r * r;
  const Eigen::Vector3d w_dot = k.omega.cross(w) + k.r * r_dot;
  pj.jv.block<3, 3>(0, kPosIdx).setIdentity();
  pj.jv.block<3, 3>(0, kEulerIdx) = -skew(w) * k.t;
  pj.jv_dot.block<3, 3>(0, kEulerIdx) = -skew(w_dot) * k.t - skew(w) * k.t_dot;
  pj.jw.block<3, 3>(0, kEulerIdx) = k.t;
  pj.jw_dot.block<3, 3>(0, kEulerIdx) = k.t_dot;
  const Eigen::Vector3d axis = k.r * kEy;  // [world] every joint axis
  const Eigen::Vector3d axis_dot = k.omega.cross(axis);
  for (int l = 0; l <= part.link; ++l) {
    const Eigen::Vector3d& o = k.chain.origin_m[static_cast<std::size_t>(l)];
    const Eigen::Vector3d col = kEy.cross(r - o);
    const Eigen::Vector3d col_dot = kEy.cross(r_dot - k.origin_dot[static_cast<std::size_t>(l)]);
    pj.jv.col(kJointIdx + l) = k.r * col;
    pj.jv_dot.col(kJointIdx + l) = k.omega.cross(k.r * col) + k.r * col_dot;
    pj.jw.col(kJointIdx + l) = axis;
    pj.jw_dot.col(kJointIdx + l) = axis_dot;
  }
  pj.omega_rad_s = k.omega + phi_dot * axis;
  pj.rotation = k.r * r_link;
}

void DynamicsModel::compute(const VectorQ& q, const VectorQ& qd, DynamicsTerms& out) const {
  const int n = dof_;
  Kinematics k;
  kinematics(q, qd, k);
  out.D.setZero(n, n);
  out.C.setZero(n, n);
  out.G.setZero(n);
  out.D_payload.setZero(n, n);
  out.C_payload.setZero(n, n);
  out.G_payload.setZero(n);
  PartJacobians pj;
  for (int p = 0; p < part_count_; ++p) {
    const Part& part = parts_[static_cast<std::size_t>(p)];
    part_jacobians(part, k, pj);
    const Eigen::Matrix3d i_world = pj.rotation * part.inertia_kgm2 * pj.rotation.transpose();
    MatrixQ& d = part.payload ? out.D_payload : out.D;
    MatrixQ& c = part.payload ? out.C_payload : out.C;
    VectorQ& g = part.payload ? out.G_payload : out.G;
    d.noalias() += part.mass_kg * pj.jv.transpose() * pj.jv;
    d.noalias() += pj.jw.transpose() * (i_world * pj.jw);
    c.noalias() += part.mass_kg * pj.jv.transpose() * pj.jv_dot;
    c.noalias() +=
        pj.jw.transpose() * (i_world * pj.jw_dot + skew(pj.omega_rad_s) * i_world * pj.jw);
    g.noalias() += (part.mass_kg * params_.gravity_mps2) * pj.jv.row(2).transpose();
  }
  for (int j = 0; j < params_.arm.dof; ++j)
    out.D(kJointIdx + j, kJointIdx + j) += params_.arm.joint_armature_kgm2;
  out.D += out.D_payload;
  out.C += out.C_payload;
  out.G += out.G_payload;
}

void DynamicsModel::end_effector_jacobian(const VectorQ& q, Jacobian6& j) const {
  const int n = dof_;
  Kinematics k;
  kinematics(q, VectorQ::Zero(n), k);
  Part tip;
  tip.link = params_.arm.dof - 1;
  if (tip.link >= 0)
    tip.point_m =
        Eigen::Vector3d(0.0, 0.0, -params_.arm.link_length_m[static_cast<std::size_t>(tip.link)]);
  PartJacobians pj;
  part_jacobians(tip, k, pj);
  j.resize(6, n);
  j.topRows<3>() = pj.jv;
  j.bottomRows<3>() = pj.jw;
}

MatrixQ DynamicsModel::payload_share_via_grasp_matrix(const VectorQ& q) const {
  const int n = dof_;
  Jacobian6 j_e;
  end_effector_jacobian(q, j_e);
  Kinematics k;
  kinematics(q, VectorQ::Zero(n), k);
  const int last = params_.arm.dof - 1;
  const Eigen::Matrix3d r_ee =
      last >= 0 ? Eigen::Matrix3d(k.r * rot_y(k.chain.phi_rad[static_cast<std::size_t>(last)]))
                : k.r;
  // r_i = p_ee - p_payload (world), E_i^-T maps the end-effector twist to the payload's (5).
  const Eigen::Vector3d r_i = -(r_ee * payload_.com_in_ee_m);
  const Matrix6 e = grasp_matrix(r_i);
  const Matrix6 e_inv = e.inverse();
  Matrix6 h_o = Matrix6::Zero();
  h_o.block<3, 3>(0, 0) = payload_.mass_kg * Eigen::Matrix3d::Identity();
  h_o.block<3, 3>(3, 3) = r_ee * payload_.inertia_kgm2 * r_ee.transpose();
  return j_e.transpose() * (e_inv * h_o * e_inv.transpose()) * j_e;
}

VectorQ DynamicsModel::acceleration(const VectorQ& q, const VectorQ& qd, const VectorQ& tau) const {
  DynamicsTerms t;
  compute(q, qd, t);
  const VectorQ rhs = tau - t.C * qd - t.G;
  return t.D.ldlt().solve(rhs);
}

}  // namespace coflow::agent
