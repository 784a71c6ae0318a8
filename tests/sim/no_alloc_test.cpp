// GIVEN a constructed simulator WHEN it steps, is commanded and polled THEN nothing is
// allocated on the heap (counted at malloc, which operator new and Eigen both reach).
#include <gtest/gtest.h>

#include "coflow/testing/malloc_counter.hpp"
#include "sim_test_util.hpp"

namespace coflow::sim {
namespace {

TEST(SimNoAllocation, StepCommandAndPollAllocateNothing) {
  scenario::Scenario s = test::default_scenario();
  s.obstacles = {{{1.0, 0.2}, 0.3}, {{0.5, -3.5}, 0.3}};
  SimConfig c;
  c.wind.gust_std_mps = 0.5;
  c.mocap.drop_probability = 0.1;
  c.mocap.occlusion_probability = 0.1;
  c.mocap.latency_jitter_std_s = 0.001;
  Simulator sim(s, c);
  MocapFrame frame;
  ObstacleDetection det;
  ArmCommand arm;
  arm.value = sim.hover(1).joint_rad;
  if (!coflow::testing::malloc_counter_available())
    GTEST_SKIP() << "no allocation counter in sanitizer builds";
  coflow::testing::arm_malloc_counter();
  for (int tick = 0; tick < 200; ++tick) {
    for (int id = 1; id <= 2; ++id)
      sim.apply_command(id, sim.hover(id).rotor_speed_rad_s * (1.0 + 0.01 * id), arm);
    ASSERT_EQ(sim.advance(0.005), AdvanceResult::kOk);
    while (sim.poll_mocap(frame)) {
    }
    while (sim.poll_obstacles(det)) {
    }
  }
  EXPECT_EQ(coflow::testing::disarm_malloc_counter(), 0);
  EXPECT_GT(sim.internal_force_norm_n(), 0.0);  // the loop did real work
}

// The largest team, and substeps (four agents with a bar's inertia take 8 per step).
TEST(SimNoAllocation, LargestTeamAndSubstepsAllocateNothing) {
  scenario::Scenario big = test::team_scenario(scenario::kMaxTeamSize);
  scenario::Scenario bar = test::team_scenario(4);
  bar.payload = scenario::Payload{};
  for (const scenario::Scenario* s : {&big, &bar}) {
    Simulator sim(*s, SimConfig{});
    MocapFrame frame;
    ArmCommand arm;
    arm.value = sim.hover(1).joint_rad;
    if (!coflow::testing::malloc_counter_available())
      GTEST_SKIP() << "no allocation counter in sanitizer builds";
    coflow::testing::arm_malloc_counter();
    for (int tick = 0; tick < 50; ++tick) {
      for (int id = 1; id <= sim.agent_count(); ++id)
        sim.apply_command(id, sim.hover(id).rotor_speed_rad_s * (1.0 + 0.001 * id), arm);
      ASSERT_EQ(sim.advance(0.005), AdvanceResult::kOk);
      while (sim.poll_mocap(frame)) {
      }
    }
    EXPECT_EQ(coflow::testing::disarm_malloc_counter(), 0) << sim.agent_count() << " agents";
    EXPECT_GT(sim.internal_force_norm_n(), 0.0);
  }
  EXPECT_GT(Simulator(bar, SimConfig{}).substeps(), 1);
}

}  // namespace
}  // namespace coflow::sim
