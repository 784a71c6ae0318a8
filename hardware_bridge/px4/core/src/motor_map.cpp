#include "coflow/px4/motor_map.hpp"

#include <cmath>

namespace coflow::px4 {

namespace {

double wrap_pi(double a) { return std::remainder(a, 2.0 * M_PI); }

Px4Rotor rotor_at_frd_azimuth(double azimuth_frd_rad, int spin) {
  return {std::cos(azimuth_frd_rad), std::sin(azimuth_frd_rad), spin};
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

Px4Geometry px4_default_geometry(scenario::Airframe airframe) {
  Px4Geometry g;
  // Azimuths in FRD: clockwise from forward seen from above (y right).
  if (airframe == scenario::Airframe::kQuadX) {
    g.count = 4;
    g.rotors[0] = rotor_at_frd_azimuth(45.0 * kDeg, +1);    // front right, CCW
    g.rotors[1] = rotor_at_frd_azimuth(-135.0 * kDeg, +1);  // rear left, CCW
    g.rotors[2] = rotor_at_frd_azimuth(-45.0 * kDeg, -1);   // front left, CW
    g.rotors[3] = rotor_at_frd_azimuth(135.0 * kDeg, -1);   // rear right, CW
  } else {
    g.count = 6;
    g.rotors[0] = rotor_at_frd_azimuth(90.0 * kDeg, -1);    // right, CW
    g.rotors[1] = rotor_at_frd_azimuth(-90.0 * kDeg, +1);   // left, CCW
    g.rotors[2] = rotor_at_frd_azimuth(-30.0 * kDeg, -1);   // front left, CW
    g.rotors[3] = rotor_at_frd_azimuth(150.0 * kDeg, +1);   // rear right, CCW
    g.rotors[4] = rotor_at_frd_azimuth(30.0 * kDeg, +1);    // front right, CCW
    g.rotors[5] = rotor_at_frd_azimuth(-150.0 * kDeg, -1);  // rear left, CW
  }
  return g;
}

Px4Geometry with_reversed_spins(const Px4Geometry& g) {
  Px4Geometry r = g;
  for (int i = 0; i < r.count; ++i) r.rotors[static_cast<std::size_t>(i)].spin *= -1;
  return r;
}

const char* to_string(MotorMapError e) {
  switch (e) {
    case MotorMapError::kNone:
      return "none";
    case MotorMapError::kCountMismatch:
      return "rotor count differs from PX4's geometry";
    case MotorMapError::kNoRotorAtPosition:
      return "no single PX4 rotor at this rotor's position";
    case MotorMapError::kSpinMismatch:
      return "PX4's rotor at this position turns the other way";
  }
  return "?";
}

MotorMapResult make_motor_map(const vehicle::RotorParams& coflow, const Px4Geometry& px4,
                              double angle_tolerance_rad) {
  MotorMapResult out;
  if (coflow.count != px4.count || coflow.count > vehicle::kMaxRotors) {
    out.error = MotorMapError::kCountMismatch;
    return out;
  }
  out.map.count = coflow.count;
  for (int k = 0; k < coflow.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    // FLU azimuth a (counter-clockwise) is FRD azimuth -a (y flips sign).
    const double a_frd = -coflow.angle_rad[ku];
    int found = -1;
    int matches = 0;
    for (int n = 0; n < px4.count; ++n) {
      const Px4Rotor& r = px4.rotors[static_cast<std::size_t>(n)];
      if (std::abs(wrap_pi(std::atan2(r.py_m, r.px_m) - a_frd)) <= angle_tolerance_rad) {
        found = n;
        ++matches;
      }
    }
    if (matches != 1) {
      out.error = MotorMapError::kNoRotorAtPosition;
      out.rotor = k;
      return out;
    }
    const int coflow_spin = coflow.spin[ku] > 0.0 ? 1 : -1;
    if (coflow_spin != px4.rotors[static_cast<std::size_t>(found)].spin) {
      out.error = MotorMapError::kSpinMismatch;
      out.rotor = k;
      return out;
    }
    out.map.px4_of_coflow[ku] = found;
  }
  return out;
}

}  // namespace coflow::px4
