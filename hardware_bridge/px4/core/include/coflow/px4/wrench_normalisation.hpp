#pragma once
// A body wrench in coflow's units (thrust [N] along body +z FLU, moment [N m] in FLU) <->
// PX4's normalised VehicleThrustSetpoint / VehicleTorqueSetpoint (body FRD, [-1, 1]).
//
// PX4's control allocator (ControlAllocationPseudoInverse, 1.14..1.16) turns the normalised
// setpoint c into relative motor thrusts u = M c, where M is the pseudo-inverse of the
// effectiveness matrix B with its columns scaled: roll and pitch by
//   s_rp = max over {roll, pitch} of sqrt(|col|^2 / (non-zero entries / 2)),
// yaw by the largest entry of its column, thrust by the mean |entry| of its non-zero ones.
// Those scales do not depend on PX4's CA_ROTORn_CT or arm length (both cancel), only on the
// layout, so with B built from coflow's rotor model in physical units (N and N m per unit of
// relative thrust) the physical wrench above idle is w = B u and c_j = s_j w_j exactly.
// "Above idle": u = 0 is armed idle (omega_min), whose thrust n k_f omega_min^2 is taken off
// first. Saturation (|c| > 1) is clamped and reported, PX4 would clamp it too.

#include <Eigen/Core>

#include "coflow/px4/px4_types.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace coflow::px4 {

class WrenchNormaliser {
 public:
  explicit WrenchNormaliser(const vehicle::RotorParams& rotors);

  // thrust_n along body +z (FLU), moment in body FLU -> PX4's setpoint; `saturated` (optional)
  // is set when a component had to be clamped to [-1, 1]. Non-finite input gives NaN output.
  ThrustTorqueSetpoint normalise(double thrust_n, const Eigen::Vector3d& moment_flu_nm,
                                 bool* saturated = nullptr) const;
  // PX4's setpoint -> the relative thrust of each coflow rotor that PX4's pseudo-inverse
  // allocation gives (before its desaturation), clamped to [0, 1]. The stand-in uses this.
  vehicle::VectorR relative_thrusts(const ThrustTorqueSetpoint& sp) const;
  // The physical wrench [thrust N along +z FLU, moment N m FLU] of a setpoint (inverse of
  // normalise() within [-1, 1]).
  Eigen::Vector4d physical_wrench(const ThrustTorqueSetpoint& sp) const;

  // PX4's scales [roll, pitch, yaw, thrust z]: normalised value per N m (per N for thrust).
  const Eigen::Vector4d& scales() const { return scales_; }
  double idle_thrust_n() const { return idle_thrust_n_; }

 private:
  vehicle::RotorParams rotors_;
  vehicle::AllocationMatrix b_frd_;  // rows: tau_x, tau_y, tau_z [N m], F_z [N], FRD; per unit u
  vehicle::AllocationPinv pinv_;
  Eigen::Vector4d scales_{Eigen::Vector4d::Ones()};
  Eigen::Vector4d idle_frd_{Eigen::Vector4d::Zero()};  // wrench at u = 0 (all rotors idle)
  double idle_thrust_n_{0.0};
};

}  // namespace coflow::px4
