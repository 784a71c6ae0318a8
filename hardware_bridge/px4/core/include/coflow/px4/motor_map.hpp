#pragma once
// coflow's rotor order -> PX4's motor order (ActuatorMotors.control[i] drives PX4's "Motor i+1").
//
// coflow (runtime/vehicle rotors.hpp, sim/core agent_model.cpp): rotor k at azimuth a_k counted
// counter-clockwise from body x in FLU (quad X: 45, 135, 225, 315 deg; hex: 30, 90, ..., 330),
// spin +1 (counter-clockwise seen from above) for even k, -1 for odd k.
// PX4 (airframe reference; CA_ROTORn_PX/PY in body FRD, CA_ROTORn_KM > 0 counter-clockwise):
//   4001 Generic Quadcopter (quad X): 1 front right CCW, 2 rear left CCW, 3 front left CW,
//                                     4 rear right CW;
//   6001 Hexarotor X: 1 right CW, 2 left CCW, 3 front left CW, 4 rear right CCW,
//                     5 front right CCW, 6 rear left CW.
// Rotors are matched by position. Spins are compared too: on both frames PX4's standard
// spin pattern is the mirror of coflow's (coflow's front left turns CCW, PX4's CW), so direct
// motor control is only right on a vehicle built (propellers, ESC direction and CA_ROTORn_KM)
// with coflow's spins; make_motor_map() reports the mismatch instead of flying it.

#include <array>
#include <cstdint>

#include "coflow/scenario/scenario.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace coflow::px4 {

constexpr int kMaxPx4Rotors = 8;

struct Px4Rotor {
  double px_m{0.0};  // [m; body FRD] CA_ROTORn_PX
  double py_m{0.0};  // [m; body FRD] CA_ROTORn_PY
  int spin{1};       // +1: CCW seen from above (CA_ROTORn_KM > 0), -1: CW
};

// PX4's rotor table, index n = PX4 motor n+1.
struct Px4Geometry {
  int count{0};
  std::array<Px4Rotor, kMaxPx4Rotors> rotors{};
};

// PX4's default geometry for coflow's airframes (4001 quad X, 6001 hex X), at unit arm length.
Px4Geometry px4_default_geometry(scenario::Airframe airframe);
// The same layout with every spin reversed (a vehicle built with coflow's spins).
Px4Geometry with_reversed_spins(const Px4Geometry& g);

enum class MotorMapError : std::uint8_t {
  kNone,
  kCountMismatch,      // different number of rotors
  kNoRotorAtPosition,  // no PX4 rotor within the angle tolerance (or two match)
  kSpinMismatch,       // matched by position, but turning the other way
};
const char* to_string(MotorMapError e);

struct MotorMap {
  int count{0};
  std::array<int, vehicle::kMaxRotors> px4_of_coflow{};  // coflow rotor k -> control[] index
};

struct MotorMapResult {
  MotorMap map;
  MotorMapError error{MotorMapError::kNone};
  int rotor{-1};  // the coflow rotor the error is about
};

// angle_tolerance_rad: how far apart (in azimuth) two rotors may be and still be one.
MotorMapResult make_motor_map(const vehicle::RotorParams& coflow, const Px4Geometry& px4,
                              double angle_tolerance_rad = 0.09);

}  // namespace coflow::px4
