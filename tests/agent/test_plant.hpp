#pragma once
// A small rigid-body plant for closed-loop tests: one manipulator with its payload share
// (the decentralized system the controller is designed for). Written independently of
// the controller's own terms where it matters:
//  - the Coriolis vector is D' q' - 1/2 d/dq (q'^T D q') by central differences of D
//    (not the analytic C the controller uses);
//  - the rotor forces enter through virtual work at the rotor positions of the
//    documented airframe geometry (not through the mixer's allocation matrix);
//  - rotor speeds follow their commands with the first-order lag of the scenario.
// Integrated with classical RK4 at the given step.

#include <Eigen/Cholesky>
#include <cmath>

#include "coflow/agent/dynamics.hpp"
#include "coflow/agent/rotation.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::agent::test {

class Plant {
 public:
  Plant(const DynamicsModel& model, const scenario::Manipulator& m)
      : model_(model), m_(m), n_(model.dof()), rotors_(m.rotor_count()) {
    q.setZero(n_);
    qd.setZero(n_);
    omega.setConstant(rotors_, m.omega_min_rad_s);
    omega_cmd = omega;
    joint_torque.setZero(n_ - 6);
  }

  VectorQ q, qd;         // generalized state
  VectorR omega;         // [rad/s] rotor speeds
  VectorR omega_cmd;     // [rad/s] commanded
  VectorJ joint_torque;  // [N m] commanded

  Eigen::Matrix3d rotation() const { return rotation_from_euler(q[3], q[4], q[5]); }
  Eigen::Vector3d angular_velocity_body() const {
    return rotation().transpose() * (euler_rate_matrix(q[4], q[5]) * qd.segment<3>(3));
  }

  void step(double dt) {
    const VectorQ q0 = q, v0 = qd;
    const VectorR w0 = omega;
    VectorQ k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
    VectorR k1w, k2w, k3w, k4w;
    derivative(q0, v0, w0, k1q, k1v, k1w);
    derivative(q0 + 0.5 * dt * k1q, v0 + 0.5 * dt * k1v, w0 + 0.5 * dt * k1w, k2q, k2v, k2w);
    derivative(q0 + 0.5 * dt * k2q, v0 + 0.5 * dt * k2v, w0 + 0.5 * dt * k2w, k3q, k3v, k3w);
    derivative(q0 + dt * k3q, v0 + dt * k3v, w0 + dt * k3w, k4q, k4v, k4w);
    q = q0 + dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd = v0 + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    omega = w0 + dt / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
  }

  // Generalized force of rotor thrusts and drag torques at state q (virtual work).
  VectorQ rotor_force(const VectorQ& qq, const VectorR& w) const {
    VectorQ tau = VectorQ::Zero(n_);
    const Eigen::Matrix3d r = rotation_from_euler(qq[3], qq[4], qq[5]);
    const Eigen::Matrix3d t = euler_rate_matrix(qq[4], qq[5]);
    const bool hex = m_.airframe == scenario::Airframe::kHex;
    for (int k = 0; k < rotors_; ++k) {
      const double a = (hex ? M_PI / 6 : M_PI / 4) + 2 * M_PI * k / rotors_;
      const double spin = k % 2 == 0 ? 1.0 : -1.0;
      const Eigen::Vector3d at =
          r * Eigen::Vector3d(m_.rotor_arm_m * std::cos(a), m_.rotor_arm_m * std::sin(a), 0);
      const Eigen::Vector3d force = m_.k_f * w[k] * w[k] * r.col(2);
      const Eigen::Vector3d drag = -spin * m_.k_m * w[k] * w[k] * r.col(2);
      tau.head<3>() += force;
      tau.segment<3>(3) += t.transpose() * (at.cross(force) + drag);
    }
    return tau;
  }

 private:
  MatrixQ inertia(const VectorQ& qq) const {
    DynamicsTerms t;
    model_.compute(qq, VectorQ::Zero(n_), t);
    return t.D;
  }

  void derivative(const VectorQ& qq, const VectorQ& vv, const VectorR& ww, VectorQ& dq, VectorQ& dv,
                  VectorR& dw) const {
    const double h = 1e-6;
    DynamicsTerms t;
    model_.compute(qq, vv, t);
    const MatrixQ d_dot = (inertia(qq + h * vv) - inertia(qq - h * vv)) / (2 * h);
    VectorQ grad(n_);
    for (int k = 0; k < n_; ++k) {
      VectorQ e = VectorQ::Zero(n_);
      e[k] = h;
      grad[k] = 0.5 * vv.dot((inertia(qq + e) - inertia(qq - e)) * vv) / (2 * h);
    }
    VectorQ tau = rotor_force(qq, ww);
    tau.tail(n_ - 6) += joint_torque;
    dq = vv;
    dv = t.D.ldlt().solve(tau - (d_dot * vv - grad) - t.G);
    dw = (omega_cmd - ww) / m_.rotor_time_constant_s;
  }

  const DynamicsModel& model_;
  scenario::Manipulator m_;
  int n_;
  int rotors_;
};

}  // namespace coflow::agent::test
