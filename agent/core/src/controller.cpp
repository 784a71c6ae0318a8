#include "coflow/agent/controller.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "coflow/agent/rotation.hpp"

namespace coflow::agent {

TrackingController::TrackingController(const DynamicsModel& model, const ControlGains& gains)
    : model_(&model), gains_(gains) {}

void TrackingController::update(const ControlState& s, const ControlReference& ref,
                                ControlOutput& out) {
  const int n = model_->dof();
  const int arm = n - 6;
  out.near_singular = false;
  out.tilt_limited = false;

  // Generalized state from the measured pose.
  const Eigen::Vector3d eta = euler_from_rotation(s.rotation);
  double cos_pitch = std::cos(eta.y());
  constexpr double kMinCosPitch = 0.05;  // |pitch| < ~87 deg keeps T invertible
  if (std::fabs(cos_pitch) < kMinCosPitch) out.near_singular = true;
  const double pitch_used =
      out.near_singular ? std::copysign(std::acos(kMinCosPitch), eta.y()) : eta.y();
  const Eigen::Matrix3d t = euler_rate_matrix(pitch_used, eta.z());
  const Eigen::Matrix3d t_inv = t.inverse();
  const Eigen::Vector3d eta_dot = t_inv * (s.rotation * s.angular_velocity_rad_s);
  VectorQ q(n), qd(n);
  q.segment<3>(kPosIdx) = s.position_m;
  q.segment<3>(kEulerIdx) = Eigen::Vector3d(eta.x(), pitch_used, eta.z());
  qd.segment<3>(kPosIdx) = s.velocity_mps;
  qd.segment<3>(kEulerIdx) = eta_dot;
  if (arm > 0) {
    q.segment(kJointIdx, arm) = s.joints_rad.head(arm);
    qd.segment(kJointIdx, arm) = s.joint_rates_rad_s.head(arm);
  }
  model_->compute(q, qd, terms_);

  // Reference accelerations of position and joints.
  // The PD gains act in the reference heading frame (x along the heading: the arm's plane;
  // y the roll direction, which the arm cannot take out of the end-effector). Equal x and y
  // gains are the same in every heading and are applied in world axes, to the bit.
  const Eigen::Vector3d& kp = gains_.position_kp_per_s2;
  const Eigen::Vector3d& kd = gains_.velocity_kd_per_s;
  Eigen::Vector3d feedback;
  if (kp.x() == kp.y() && kd.x() == kd.y()) {
    feedback = kp.cwiseProduct(ref.position_m - s.position_m) +
               kd.cwiseProduct(ref.velocity_mps - s.velocity_mps);
  } else {
    const Eigen::Matrix3d heading = rotation_from_euler(0.0, 0.0, ref.yaw_rad);
    feedback =
        heading * (kp.cwiseProduct(heading.transpose() * (ref.position_m - s.position_m)) +
                   kd.cwiseProduct(heading.transpose() * (ref.velocity_mps - s.velocity_mps)));
  }
  const double fb_norm = feedback.norm();
  if (fb_norm > gains_.max_feedback_accel_mps2)
    feedback *= gains_.max_feedback_accel_mps2 / fb_norm;
  VectorQ qdd = VectorQ::Zero(n);
  qdd.segment<3>(kPosIdx) = ref.acceleration_mps2 + feedback;
  if (arm > 0) {
    qdd.segment(kJointIdx, arm) =
        ref.joint_accels_rad_s2.head(arm) +
        gains_.joint_kp_per_s2 * (ref.joints_rad.head(arm) - s.joints_rad.head(arm)) +
        gains_.joint_kd_per_s * (ref.joint_rates_rad_s.head(arm) - s.joint_rates_rad_s.head(arm));
  }
  const VectorQ bias = terms_.C * qd + terms_.G;

  // Force vector whose direction the thrust must take. Only the translational block and
  // the bias enter: the body cannot push sideways, and feeding the arm's reaction
  // (D_p,joints q''_joints) into the tilt closes a loop through the relative joint angles
  // (tilt -> joint error -> joint acceleration -> lateral force -> tilt) that the rotor
  // lag makes unstable on a light quadrotor. The full row still sets the thrust magnitude.
  Eigen::Vector3d force = terms_.D.topLeftCorner<3, 3>() * qdd.segment<3>(kPosIdx) + bias.head<3>();
  const double min_up_n = 0.1 * terms_.G[2];  // keep the thrust pointing up
  if (force.z() < min_up_n) force.z() = min_up_n;
  const double horiz = force.head<2>().norm();
  const double max_horiz = force.z() * std::tan(gains_.max_tilt_rad);
  if (horiz > max_horiz) {
    force.head<2>() *= max_horiz / horiz;
    out.tilt_limited = true;
  }

  // Desired attitude: z along F, heading from the reference yaw.
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d b1c(std::cos(ref.yaw_rad), std::sin(ref.yaw_rad), 0.0);
  Eigen::Vector3d b2 = b3.cross(b1c);
  if (b2.norm() < 1e-6) b2 = s.rotation.col(1);  // heading undefined: keep the current one
  b2.normalize();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d r_d;
  r_d.col(0) = b1;
  r_d.col(1) = b2;
  r_d.col(2) = b3;
  out.rotation_desired = r_d;

  // Geometric attitude law -> body angular acceleration -> Euler accelerations.
  const Eigen::Matrix3d& r = s.rotation;
  const Eigen::Vector3d e_r = 0.5 * vee(r_d.transpose() * r - r.transpose() * r_d);
  Eigen::Vector3d omega_d = r_d.transpose() * Eigen::Vector3d(0.0, 0.0, ref.yaw_rate_rad_s);
  if (gains_.jerk_feedforward && !out.tilt_limited && b3.cross(b1c).norm() >= 1e-6) {
    // W_d = vee(R_d^T R_d') of R_d as built above, with F' = D_pp j_ref (the feedback's own
    // rate left out: it would differentiate the measurement). All three components, the
    // small heading rate that building R_d from a fixed b1c implies included (measured: the
    // same flights as b3 x b3' alone, to 1e-3 N).
    const auto d_unit = [](const Eigen::Vector3d& u, const Eigen::Vector3d& u_dot) {
      const Eigen::Vector3d u1 = u.normalized();
      return Eigen::Vector3d((u_dot - u1.dot(u_dot) * u1) / u.norm());
    };
    const Eigen::Vector3d b3_dot = d_unit(force, terms_.D.topLeftCorner<3, 3>() * ref.jerk_mps3);
    const Eigen::Vector3d b1c_dot =
        ref.yaw_rate_rad_s * Eigen::Vector3d(-std::sin(ref.yaw_rad), std::cos(ref.yaw_rad), 0.0);
    const Eigen::Vector3d b2_dot = d_unit(b3.cross(b1c), b3_dot.cross(b1c) + b3.cross(b1c_dot));
    const Eigen::Vector3d b1_dot = b2_dot.cross(b3) + b2.cross(b3_dot);
    omega_d = Eigen::Vector3d(b3.dot(b2_dot), b1.dot(b3_dot), b2.dot(b1_dot));
  }
  out.omega_desired = omega_d;
  const Eigen::Vector3d e_w = s.angular_velocity_rad_s - r.transpose() * r_d * omega_d;
  out.attitude_error = e_r;
  const Eigen::Vector3d alpha_body =
      -gains_.attitude_kr_per_s2.cwiseProduct(e_r) - gains_.rate_kw_per_s.cwiseProduct(e_w);
  const Eigen::Matrix3d t_dot =
      euler_rate_matrix_dot(pitch_used, eta.z(), eta_dot.y(), eta_dot.z());
  qdd.segment<3>(kEulerIdx) = t_inv * (r * alpha_body - t_dot * eta_dot);

  out.tau = terms_.D * qdd + bias;
  out.thrust_n = std::max(0.0, out.tau.head<3>().dot(r.col(2)));
  out.moment_body_nm = r.transpose() * (t_inv.transpose() * out.tau.segment<3>(kEulerIdx));
  out.joint_torque_nm.resize(arm);
  if (arm > 0) out.joint_torque_nm = out.tau.segment(kJointIdx, arm);
}

}  // namespace coflow::agent
