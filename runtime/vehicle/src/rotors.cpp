#include "coflow/vehicle/rotors.hpp"

#include <cmath>

namespace coflow::vehicle {

RotorParams rotor_params_from(const scenario::Manipulator& m) {
  RotorParams r;
  r.count = m.rotor_count();
  const double first_rad = m.airframe == scenario::Airframe::kHex ? M_PI / 6.0 : M_PI / 4.0;
  const double step_rad = 2.0 * M_PI / static_cast<double>(r.count);
  for (int k = 0; k < r.count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    r.angle_rad[i] = first_rad + step_rad * static_cast<double>(k);
    r.spin[i] = (k % 2 == 0) ? 1.0 : -1.0;
  }
  r.arm_m = m.rotor_arm_m;
  r.k_f = m.k_f;
  r.k_m = m.k_m;
  r.omega_min_rad_s = m.omega_min_rad_s;
  r.omega_max_rad_s = m.omega_max_rad_s;
  return r;
}

}  // namespace coflow::vehicle
