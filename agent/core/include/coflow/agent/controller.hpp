#pragma once
// Tracking controller on the decentralized dynamics (6), payload share as feed-forward.
// Computed torque in q = [p, eta, joints]:
//   tau = D(q) q''_ref + C(q, q') q' + G(q)
// with
//   p''_ref     = a_d + Kp (p_d - p) + Kv (v_d - v)        (PD part capped; gains in the
//                                                          reference heading's frame)
//   joints''_ref = th''_d + Kpj (th_d - th) + Kdj (th'_d - th')
//   eta''_ref   from the geometric SO(3) attitude law (Lee, Leok, McClamroch 2010):
//     alpha_body = -K_R e_R - K_W e_W,  e_R = vee(R_d^T R - R^T R_d)/2,
//     e_W = W - R^T R_d W_d,  eta'' = T^-1 (R alpha_body - T' eta').
// The multirotor cannot push sideways: the translational rows give the force vector F
// whose direction sets R_d's z axis (with the reference yaw), tilt capped; thrust is
// F . (R e_3). The Euler rows become the body moment M = R^T T^-T tau_eta, and the joint
// rows are the arm torques (PD plus gravity, payload and Coriolis compensation).
// Gains are normalised (accelerations per unit error) so that D gives them their scale.

#include "coflow/agent/dynamics.hpp"
#include "coflow/agent/types.hpp"

namespace coflow::agent {

struct ControlGains {
  // [x along the reference heading (the arm's plane), y across it, z up]; equal x and y
  // make them world axes. make_agent_config softens y for a plate (docs/agent.md).
  Eigen::Vector3d position_kp_per_s2{6.0, 6.0, 8.0};  // [1/s^2; heading frame]
  Eigen::Vector3d velocity_kd_per_s{4.0, 4.0, 5.0};   // [1/s; heading frame]
  double max_feedback_accel_mps2{6.0};                // [m/s^2] cap on the PD part of p''_ref
  double max_tilt_rad{0.6};  // [rad] cap on the angle of F from the vertical
  Eigen::Vector3d attitude_kr_per_s2{120.0, 120.0, 30.0};  // [1/s^2; body] K_R
  Eigen::Vector3d rate_kw_per_s{20.0, 20.0, 10.0};         // [1/s; body] K_W
  double joint_kp_per_s2{150.0};                           // [1/s^2]
  double joint_kd_per_s{25.0};                             // [1/s]
  // W_d from the reference jerk (the rate at which R_d must turn): without it the rate
  // damping K_W resists every tilt change and the attitude lags a ramp by about K_W / K_R.
  // make_agent_config turns it on for a plate (N >= 3); docs/agent.md says why not for a bar.
  bool jerk_feedforward{false};
};

struct ControlState {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};              // [m; world] body centre
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};            // [m/s; world]
  Eigen::Matrix3d rotation{Eigen::Matrix3d::Identity()};            // body -> world
  Eigen::Vector3d angular_velocity_rad_s{Eigen::Vector3d::Zero()};  // [rad/s; body]
  VectorJ joints_rad;                                               // [rad]
  VectorJ joint_rates_rad_s;                                        // [rad/s]
};

struct ControlReference {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};         // [m; world] body centre q_d
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};       // [m/s; world]
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};  // [m/s^2; world] feed-forward
  Eigen::Vector3d jerk_mps3{Eigen::Vector3d::Zero()};          // [m/s^3; world] feed-forward
  double yaw_rad{0.0};                                         // [rad]
  double yaw_rate_rad_s{0.0};                                  // [rad/s]
  VectorJ joints_rad;                                          // [rad]
  VectorJ joint_rates_rad_s;                                   // [rad/s]
  VectorJ joint_accels_rad_s2;                                 // [rad/s^2]
};

struct ControlOutput {
  double thrust_n{0.0};                                           // [N] along body z
  Eigen::Vector3d moment_body_nm{Eigen::Vector3d::Zero()};        // [N m; body]
  VectorJ joint_torque_nm;                                        // [N m]
  Eigen::Matrix3d rotation_desired{Eigen::Matrix3d::Identity()};  // R_d, body -> world
  Eigen::Vector3d attitude_error{Eigen::Vector3d::Zero()};        // e_R [-; body]
  Eigen::Vector3d omega_desired{Eigen::Vector3d::Zero()};         // W_d [rad/s; R_d's body]
  VectorQ tau;                                                    // [SI] generalized forces
  bool tilt_limited{false};   // F was tilted more than max_tilt_rad and was capped
  bool near_singular{false};  // |pitch| close to pi/2: Euler rates clamped
};

class TrackingController {
 public:
  TrackingController(const DynamicsModel& model, const ControlGains& gains);
  // No allocation; the model is used, not owned.
  void update(const ControlState& state, const ControlReference& ref, ControlOutput& out);
  const ControlGains& gains() const { return gains_; }
  const DynamicsTerms& terms() const { return terms_; }

 private:
  const DynamicsModel* model_;
  ControlGains gains_;
  DynamicsTerms terms_;
};

}  // namespace coflow::agent
