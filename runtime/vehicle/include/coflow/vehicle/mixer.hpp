#pragma once
// Motor mixing and rotor limits (paper (9)-(11), erratum 8). The body wrench
// w = [thrust (N, along body z), M_x, M_y, M_z (N m, body)] maps to the rotor thrusts h by
// the allocation matrix A (the multirotor block of Xi_i in (9)): w = A h, with
//   row 0: 1,  row 1: y_k,  row 2: -x_k,  row 3: -spin_k k_m / k_f,
// so h = A^+ w (10), omega_k = sqrt(h_k / k_f) and omega_min <= omega_k <= omega_max (11).
//
// Saturation priority (as PX4's multirotor mixer): roll/pitch authority is kept first,
// then total thrust, and yaw is given up first:
//   1. the full wrench fits: done;
//   2. else scale the yaw moment down (0..1) until it fits;
//   3. if even zero yaw does not fit: shift the collective thrust (up or down) as little
//      as possible so that the roll/pitch differential fits, then give back as much yaw
//      as the remaining headroom allows;
//   4. if the roll/pitch differential alone spans more than [h_min, h_max]: scale it down
//      to exactly fit.
// A motor is flagged saturated when its unconstrained thrust lay outside the limits.

#include <cstdint>

#include "coflow/vehicle/rotors.hpp"

namespace coflow::vehicle {

struct MixerOutput {
  VectorR rotor_speed_rad_s;          // [rad/s] per rotor, within [omega_min, omega_max]
  VectorR thrust_n;                   // [N] per rotor after desaturation
  std::uint32_t saturation_flags{0};  // bit k: rotor k's unconstrained command was out of range
  double yaw_scale{1.0};              // fraction of the yaw moment kept
  double roll_pitch_scale{1.0};       // fraction of the roll/pitch moments kept
  double thrust_change_n{0.0};        // [N] collective thrust added (+) or removed (-)
  Eigen::Vector4d achieved{Eigen::Vector4d::Zero()};  // [N, N m; body] A h
};

class Mixer {
 public:
  explicit Mixer(const RotorParams& rotors);

  MixerOutput mix(double thrust_n, const Eigen::Vector3d& moment_body_nm) const;
  const AllocationMatrix& allocation() const { return a_; }
  const AllocationPinv& allocation_pinv() const { return a_pinv_; }
  // Wrench of given rotor speeds (what the rotors would produce in steady state).
  Eigen::Vector4d wrench_from_speeds(const VectorR& omega_rad_s) const;
  const RotorParams& rotors() const { return rotors_; }

 private:
  RotorParams rotors_;
  AllocationMatrix a_;
  AllocationPinv a_pinv_;
};

}  // namespace coflow::vehicle
