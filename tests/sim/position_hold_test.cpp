// PositionHold: the flight controller's own hold when its agent's commands stop (PX4's
// offboard-loss Hold), flown on the simulator's team.
#include "coflow/sim/position_hold.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

// The team flying at 0.4 m/s when every aircraft's commands stop.
SimState moving(const Simulator& sim, const Eigen::Vector3d& v_mps) {
  SimState s = sim.state();
  s.payload.velocity_mps = v_mps;
  for (int i = 0; i < s.agent_count; ++i)
    s.agents[static_cast<std::size_t>(i)].body.velocity_mps = v_mps;
  return s;
}

// GIVEN the team flying at 0.4 m/s WHEN every flight controller holds from there THEN the
// team stops within a braking distance and stays, its payload unsqueezed; WHEN the last
// (hover) commands stay instead THEN it drifts on.
TEST(PositionHold, GivenTheTeamFlyingWhenItsFlightControllersHoldThenItStopsThereUnsqueezed) {
  const scenario::Scenario sc = test::default_scenario();
  const SimConfig c = test::quiet_config();
  const Eigen::Vector3d v_mps(0.4, 0.0, 0.0);
  Simulator held(sc, c);
  held.set_state(moving(held, v_mps));
  const Eigen::Vector3d start_m = held.payload().position_m;
  std::vector<PositionHold> holds;
  for (int i = 1; i <= held.agent_count(); ++i) {
    holds.emplace_back(held.params(), held.hover(i), c.gravity_mps2);
    holds.back().engage(held.agent(i).body);
  }
  double max_force_n = 0.0;
  for (int k = 0; k < 800; ++k) {  // 4 s at 200 Hz
    for (int i = 1; i <= held.agent_count(); ++i) {
      const RotorVector w = holds[static_cast<std::size_t>(i - 1)].rotor_speeds(held.agent(i).body);
      ASSERT_EQ(held.apply_command(i, w,
                                   ArmCommand{ArmCommandMode::kPosition, held.hover(i).joint_rad,
                                              held.hover(i).joint_torque_nm}),
                CommandResult::kOk);
    }
    ASSERT_EQ(held.advance(0.005), AdvanceResult::kOk);
    if (k > 400) max_force_n = std::max(max_force_n, held.internal_force_norm_n());
  }
  const double weight_n = sc.payload.mass_kg * c.gravity_mps2;
  EXPECT_LT(held.payload().velocity_mps.norm(), 0.02);
  const double held_m = (held.payload().position_m - start_m).norm();
  EXPECT_LT(held_m, 0.3);
  EXPECT_LT(max_force_n, 0.1 * weight_n);

  Simulator drifting(sc, c);
  drifting.set_state(moving(drifting, v_mps));
  ASSERT_EQ(drifting.advance(4.0), AdvanceResult::kOk);
  EXPECT_GT((drifting.payload().position_m - start_m).norm(), 2.0 * held_m);
}

}  // namespace
}  // namespace coflow::sim
