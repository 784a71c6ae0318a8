#pragma once
// Shared helpers of the agent tests.

#include <cstdlib>
#include <random>
#include <string>

#include "coflow/agent/params.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::agent::test {

// Number of random cases; raise with COFLOW_PROPERTY_CASES.
inline int property_cases(int fallback) {
  const char* env = std::getenv("COFLOW_PROPERTY_CASES");
  if (env == nullptr) return fallback;
  const int n = std::atoi(env);
  return n > 0 ? n : fallback;
}

inline scenario::Manipulator manipulator(scenario::Airframe frame, int dof) {
  scenario::Manipulator m;
  m.airframe = frame;
  m.arm_dof = dof;
  m.link_length_m.assign(static_cast<std::size_t>(dof), 0.2);
  m.link_mass_kg.assign(static_cast<std::size_t>(dof), 0.1);
  m.joint_min_rad.assign(static_cast<std::size_t>(dof), -2.6);
  m.joint_max_rad.assign(static_cast<std::size_t>(dof), 2.6);
  if (frame == scenario::Airframe::kHex) m.body_mass_kg = 2.5;  // the paper's hexacopter
  return m;
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace coflow::agent::test
