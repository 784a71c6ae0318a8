#pragma once
// Rotor speed <-> PX4's ActuatorMotors.control value.
//
// PX4 defines control[] as relative thrust: its output driver (mixer_module FunctionMotors)
// inverts rel_thrust = f x^2 + (1 - f) x, f = THR_MDL_FAC, to get the output signal x in
// [0, 1] (x = 0: armed idle, x = 1: full). coflow's rotor model is thrust = k_f omega^2 with
// omega in [omega_min, omega_max]. So the bridge sends the relative thrust
//     u = (omega^2 - omega_min^2) / (omega_max^2 - omega_min^2)   in [0, 1],
// which is exact, whatever the ESC, once THR_MDL_FAC describes it. For an ESC whose speed is
// linear in x from omega_min (idle) to omega_max,
//     u(x) = (2 omega_min x dw + dw^2 x^2) / (dw (omega_max + omega_min)),  dw = omega_max -
//     omega_min,
// which is PX4's model with f = (omega_max - omega_min) / (omega_max + omega_min): set
// THR_MDL_FAC to thrust_model_factor() (docs/hardware.md). Linear-in-omega commands would be
// right only for THR_MDL_FAC = 0 and omega_min = 0, which no real motor has.

#include "coflow/vehicle/rotors.hpp"

namespace coflow::px4 {

// omega [rad/s] -> relative thrust, clamped to [0, 1]; NaN for a non-finite omega.
double relative_thrust(double omega_rad_s, const vehicle::RotorParams& rotors);
// Relative thrust in [0, 1] (clamped) -> omega [rad/s]; NaN for a non-finite u.
double omega_from_relative_thrust(double u, const vehicle::RotorParams& rotors);
// The THR_MDL_FAC that makes PX4's thrust curve match an ESC linear in speed.
double thrust_model_factor(const vehicle::RotorParams& rotors);

}  // namespace coflow::px4
