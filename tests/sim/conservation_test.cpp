// Free fall and the conservation laws of the unforced system.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

using test::conservative_config;
using test::default_scenario;

scenario::Scenario idle_rotors_scenario() {
  scenario::Scenario s = default_scenario();
  s.manipulator.omega_min_rad_s = 0.0;  // rotors may stop
  return s;
}

// GIVEN no thrust, no drag WHEN the team falls THEN its centre of mass falls with g.
// Semi-implicit Euler under a constant acceleration g gives exactly
// v_k = -g h k and z_k = z_0 - g h^2 k (k + 1) / 2 = z_0 - g t^2 / 2 - g h t / 2,
// whatever the grasp springs do inside (their forces cancel in the sum); only rounding
// separates the simulation from that (1e-9).
TEST(SimFreeFall, CentreOfMassFallsWithG) {
  SimConfig c = conservative_config();
  c.gravity_mps2 = 9.81;
  c.grasp = GraspConfig{};  // damped grasp: internal, so the CoM is unaffected
  Simulator sim(idle_rotors_scenario(), c);
  test::switch_off_actuators(sim);
  const Eigen::Vector3d com0 = sim.centre_of_mass_m();
  const double h = sim.step_s();
  const int steps = 1000;
  for (int k = 1; k <= steps; ++k) {
    ASSERT_EQ(sim.step(), AdvanceResult::kOk);
    if (k % 100 != 0) continue;
    const double t = k * h;
    const double z_discrete = com0.z() - 9.81 * h * h * k * (k + 1) / 2.0;
    const Eigen::Vector3d com = sim.centre_of_mass_m();
    EXPECT_NEAR(com.z(), z_discrete, 1e-9) << "t = " << t;
    EXPECT_NEAR(com.x(), com0.x(), 1e-9);
    EXPECT_NEAR(com.y(), com0.y(), 1e-9);
    // And against the continuous solution, within the integrator's known offset g h t / 2.
    EXPECT_LE(std::abs(com.z() - (com0.z() - 0.5 * 9.81 * t * t)), 0.5 * 9.81 * h * t + 1e-9);
    const double total_mass = 2.0 * sim.params().total_mass_kg + 0.5;
    EXPECT_NEAR(sim.linear_momentum().z() / total_mass, -9.81 * t, 1e-9);
  }
  // The released preload rings down in the damped grasp; after 1 s the payload falls
  // with the others (its relative velocity is a decayed oscillation of ~1 mm amplitude).
  EXPECT_NEAR(sim.payload().velocity_mps.z(), -9.81 * steps * h, 1e-3);
}

// GIVEN gravity off, no thrust, no damping WHEN the grasped team spins and drifts
// THEN momentum and energy are conserved to the first-order accuracy of semi-implicit
// Euler. The grasp forces are equal and opposite, but each agent's generalized speeds are
// its body-origin velocity, so its momentum M_v(q) u depends on the configuration and even
// linear momentum is only conserved to O(h). All three errors must therefore halve with
// the step (ratio 2, accept 1.5..2.6), and at h = 1 ms stay below 1e-3 relative
// (error ~ h x fastest rate the rigid motion excites, ~1e-3 s x 1 rad/s).
TEST(SimConservation, MomentumAndEnergyWithoutExternalForces) {
  const test::Drift coarse = test::unforced_drift(idle_rotors_scenario(), 0.001, 2.0);
  const test::Drift fine = test::unforced_drift(idle_rotors_scenario(), 0.0005, 2.0);
  EXPECT_LT(coarse.linear_rel, 1e-3);
  EXPECT_LT(coarse.angular_rel, 1e-3);
  EXPECT_LT(coarse.energy_rel, 1e-3);
  RecordProperty("angular_rel_1ms", std::to_string(coarse.angular_rel));
  RecordProperty("energy_rel_1ms", std::to_string(coarse.energy_rel));
  std::printf("drift at 1 ms: L %.3e  H %.3e  E %.3e; at 0.5 ms: L %.3e  H %.3e  E %.3e\n",
              coarse.linear_rel, coarse.angular_rel, coarse.energy_rel, fine.linear_rel,
              fine.angular_rel, fine.energy_rel);
  EXPECT_GT(coarse.linear_rel / fine.linear_rel, 1.5);
  EXPECT_LT(coarse.linear_rel / fine.linear_rel, 2.6);
  EXPECT_GT(coarse.angular_rel / fine.angular_rel, 1.5);
  EXPECT_LT(coarse.angular_rel / fine.angular_rel, 2.6);
  EXPECT_GT(coarse.energy_rel / fine.energy_rel, 1.5);
  EXPECT_LT(coarse.energy_rel / fine.energy_rel, 2.6);
}

}  // namespace
}  // namespace coflow::sim
