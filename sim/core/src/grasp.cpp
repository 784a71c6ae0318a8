#include "coflow/sim/grasp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "rotation.hpp"

namespace coflow::sim {

GraspEval evaluate_grasp(const GraspConfig& c, const GraspPoint& g, const RigidBodyState& payload,
                         const Eigen::Matrix3d& payload_rotation, const AgentKinematics& k) {
  GraspEval out;
  const Eigen::Vector3d r_w = payload_rotation * g.offset_m;
  const Eigen::Vector3d p_g = payload.position_m + r_w;
  const Eigen::Vector3d w_o = payload_rotation * payload.angular_velocity_rad_s;
  const Eigen::Vector3d v_g = payload.velocity_mps + w_o.cross(r_w);
  const Eigen::Vector3d d = k.ee_position_m - p_g;
  const Eigen::Vector3d f_ee =
      -c.stiffness_n_per_m * d - c.damping_n_s_per_m * (k.ee_velocity_mps - v_g);

  const Eigen::Matrix3d r_d = payload_rotation * g.rest_rotation;
  const Eigen::Matrix3d rel = r_d.transpose() * k.ee_rotation;
  const Eigen::Vector3d e_r = detail::vee_skew(rel);
  const Eigen::Vector3d t_ee = -c.rot_stiffness_nm_per_rad * (k.ee_rotation * e_r) -
                               c.rot_damping_nm_s_per_rad * (k.ee_angular_velocity_rad_s - w_o);
  out.on_payload.force_n = -f_ee;
  out.on_payload.torque_nm = -t_ee;
  out.position_error_m = d;
  const double trace = rel.trace();
  out.rotation_trace = trace;
  // Potential of the rotational spring: k_r/2 tr(I - R_d^T R), whose gradient is e_r.
  out.potential_energy_j = 0.5 * c.stiffness_n_per_m * d.squaredNorm() +
                           0.5 * c.rot_stiffness_nm_per_rad * (3.0 - trace);
  return out;
}

double GraspEval::rotation_error_rad() const {
  return std::acos(std::clamp(0.5 * (rotation_trace - 1.0), -1.0, 1.0));
}

InternalForceProjector::InternalForceProjector(const std::array<GraspPoint, kMaxAgents>& grasps,
                                               int agent_count)
    : n_(agent_count) {
  Eigen::Matrix<double, 6, 6> ggt = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    offsets_[iu] = grasps[iu].offset_m;
    Eigen::Matrix<double, 6, 6> e = Eigen::Matrix<double, 6, 6>::Identity();
    e.block<3, 3>(3, 0) = detail::skew(offsets_[iu]);
    ggt += e * e.transpose();
  }
  const Eigen::Matrix<double, 6, 6> ggt_inv =
      ggt.llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  for (int i = 0; i < n_; ++i) {
    Eigen::Matrix<double, 6, 6> e = Eigen::Matrix<double, 6, 6>::Identity();
    e.block<3, 3>(3, 0) = detail::skew(offsets_[static_cast<std::size_t>(i)]);
    pinv_.block<6, 6>(6 * i, 0) = e.transpose() * ggt_inv;
  }
}

InternalForceProjector::Result InternalForceProjector::project(
    const Eigen::Matrix3d& payload_rotation, const std::array<Wrench, kMaxAgents>& wrenches,
    std::array<Wrench, kMaxAgents>* internal_world) const {
  Result res;
  std::array<Vector6d, kMaxAgents> local;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    local[iu].head<3>() = payload_rotation.transpose() * wrenches[iu].force_n;
    local[iu].tail<3>() = payload_rotation.transpose() * wrenches[iu].torque_nm;
    res.net_wrench.head<3>() += local[iu].head<3>();
    res.net_wrench.tail<3>() += offsets_[iu].cross(local[iu].head<3>()) + local[iu].tail<3>();
  }
  double f2 = 0.0;
  double t2 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Vector6d w_int = local[iu] - pinv_.block<6, 6>(6 * i, 0) * res.net_wrench;
    f2 += w_int.head<3>().squaredNorm();
    t2 += w_int.tail<3>().squaredNorm();
    if (internal_world != nullptr) {
      (*internal_world)[iu].force_n = payload_rotation * w_int.head<3>();
      (*internal_world)[iu].torque_nm = payload_rotation * w_int.tail<3>();
    }
  }
  res.force_norm_n = std::sqrt(f2);
  res.torque_norm_nm = std::sqrt(t2);
  return res;
}

}  // namespace coflow::sim
