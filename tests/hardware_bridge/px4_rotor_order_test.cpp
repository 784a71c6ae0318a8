// coflow's rotor order is defined twice, in the agent's mixer (params.cpp) and in the
// simulator's model (agent_model.cpp); the PX4 motor map relies on both being the same.
#include <gtest/gtest.h>

#include <cmath>

#include "coflow/sim/agent_model.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace {

using coflow::scenario::Airframe;
using coflow::scenario::Manipulator;
using coflow::vehicle::RotorParams;

Manipulator manipulator(Airframe a) {
  Manipulator m;
  m.airframe = a;
  return m;
}

TEST(Px4MotorMap, AgentAndSimulatorAgreeOnCoflowsRotorOrder) {
  for (Airframe a : {Airframe::kQuadX, Airframe::kHex}) {
    const RotorParams r = coflow::vehicle::rotor_params_from(manipulator(a));
    const auto sim = coflow::sim::make_agent_params(manipulator(a), coflow::sim::SimConfig{});
    ASSERT_EQ(sim.rotor_count, r.count);
    for (int k = 0; k < r.count; ++k) {
      const auto s = static_cast<std::size_t>(k);
      EXPECT_NEAR(std::atan2(sim.rotor_position_m[s].y(), sim.rotor_position_m[s].x()),
                  std::remainder(r.angle_rad[s], 2.0 * M_PI), 1e-12);
      EXPECT_EQ(sim.rotor_spin[s], r.spin[s]);
    }
  }
}

}  // namespace
