#include <gtest/gtest.h>
#include "coflow/sim/simulator.hpp"
TEST(SimSmoke, Builds) {
  coflow::scenario::Scenario s;
  s.goal_m = {6.0, 0.0};
  coflow::sim::Simulator sim(s, coflow::sim::SimConfig{});
  EXPECT_EQ(sim.agent_count(), 2);
}
