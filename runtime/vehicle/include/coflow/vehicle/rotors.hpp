#pragma once
// A multirotor's rotors as coflow models them, below every core that needs them: the agent
// core mixes with them, the PX4 core normalises to PX4's units and orders motors with them.
// Copied once from coflow::scenario (fixed arrays: the hot path never allocates). Pure.
// Conventions (shared with the simulator, docs/agent.md): body frame FLU; rotor k sits at
// angle a_k in the body xy plane (quad X: 45, 135, 225, 315 deg; hex: 30, 90, ..., 330 deg),
// counted counter-clockwise from body x; its spin direction alternates: spin_k = +1
// (counter-clockwise seen from above, reaction torque -k_m w^2 about body z) for even k, -1
// for odd k.

#include <Eigen/Core>
#include <array>

#include "coflow/scenario/scenario.hpp"

namespace coflow::vehicle {

constexpr int kMaxRotors = 6;  // hexacopter

using VectorR = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;
using AllocationMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>;
using AllocationPinv = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>;

struct RotorParams {
  int count{4};
  std::array<double, kMaxRotors> angle_rad{};  // [rad; body] azimuth of rotor k from body x
  std::array<double, kMaxRotors> spin{};       // +1 CCW from above, -1 CW
  double arm_m{0.25};                          // [m] distance from the body centre
  double k_f{8.5e-6};                          // [N/(rad/s)^2]
  double k_m{1.4e-7};                          // [N m/(rad/s)^2]
  double omega_min_rad_s{100.0};               // [rad/s]
  double omega_max_rad_s{1100.0};              // [rad/s]
  double thrust_min_n() const { return k_f * omega_min_rad_s * omega_min_rad_s; }
  double thrust_max_n() const { return k_f * omega_max_rad_s * omega_max_rad_s; }
};

RotorParams rotor_params_from(const scenario::Manipulator& m);

}  // namespace coflow::vehicle
