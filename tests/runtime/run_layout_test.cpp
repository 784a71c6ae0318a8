// GIVEN a scenario's sections and the run's clock WHEN the run layout is resolved THEN it
// names the onboard side, the pose side and every process the flight needs, once.
#include "coflow/config/run_layout.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

using coflow::config::ConfigError;
using coflow::config::Node;
using coflow::config::OnboardSide;
using coflow::config::PoseSide;
using coflow::config::resolve_run_layout;
using coflow::config::RunClock;
using coflow::config::RunLayout;

RunLayout layout(const std::string& text, int agents, RunClock clock) {
  return resolve_run_layout(Node::load_string("name: x\n" + text, "s.yaml"), agents, clock);
}

std::vector<std::string> names(const RunLayout& l) {
  std::vector<std::string> v;
  for (const auto& p : l.processes) v.push_back(p.name());
  return v;
}

TEST(RunLayout, APlainScenarioIsTheSimulatorPlannerAndOneAgentEach) {
  const RunLayout l = layout("", 3, RunClock::kLockstep);
  EXPECT_EQ(l.onboard, OnboardSide::kSimulator);
  EXPECT_EQ(l.poses, PoseSide::kSimulator);
  EXPECT_EQ(names(l),
            (std::vector<std::string>{"sim", "planner", "agent_1", "agent_2", "agent_3"}));
  EXPECT_TRUE(l.onboard_in_tick());
  EXPECT_FALSE(l.agents_watch_poses());
  EXPECT_TRUE(l.processes.front().ends_run());
  EXPECT_EQ(std::count_if(l.processes.begin(), l.processes.end(),
                          [](const auto& p) { return p.ends_run(); }),
            1);
  EXPECT_EQ(l.processes[3].label(), "agent 2");
  EXPECT_EQ(l.processes[3].binary(), "coflow_agent");
}

TEST(RunLayout, TheWallClockWatchesPosesAndCarriesNoOnboardStateInTheTick) {
  const RunLayout l = layout("", 2, RunClock::kWall);
  EXPECT_TRUE(l.agents_watch_poses());
  EXPECT_FALSE(l.onboard_in_tick());
  EXPECT_FALSE(l.lockstep());
}

TEST(RunLayout, APx4SectionPutsABridgePerAircraftOnTheOnboardSide) {
  const RunLayout l = layout("px4: {release: \"1.16\"}\n", 2, RunClock::kLockstep);
  EXPECT_TRUE(l.through_px4());
  // Through PX4 the onboard state is the bridges', on its topic, even in lockstep.
  EXPECT_FALSE(l.onboard_in_tick());
  EXPECT_EQ(names(l), (std::vector<std::string>{"sim", "planner", "agent_1", "agent_2",
                                                "px4_bridge_1", "px4_bridge_2"}));
  EXPECT_EQ(l.processes[4].binary(), "coflow_px4_bridge");
}

TEST(RunLayout, AMocapSourceStartsTheBridgeAndTheSimulatorMayFeedItNatNet) {
  const RunLayout l = layout(
      "sim:\n  natnet: {enabled: true}\nmocap: {source: natnet}\narm_servos: {port: /dev/x}\n", 2,
      RunClock::kWall);
  EXPECT_TRUE(l.uses_mocap_bridge());
  EXPECT_TRUE(l.simulator_emits_natnet);
  EXPECT_EQ(names(l), (std::vector<std::string>{"sim", "planner", "agent_1", "agent_2",
                                                "mocap_bridge", "arm_bridge_1", "arm_bridge_2"}));
  const auto ids = l.identities();
  EXPECT_EQ(ids.back(), "operator");
  EXPECT_EQ(ids.size(), l.processes.size() + 1);
}

TEST(RunLayout, NatNetFromTheSimulatorWithoutABridgeIsOneLineNamingTheKey) {
  try {
    layout("sim:\n  natnet: {enabled: true}\n", 2, RunClock::kWall);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: sim.natnet.enabled:"), std::string::npos)
        << e.what();
  }
}

TEST(RunLayout, ClockNamesRoundTrip) {
  EXPECT_EQ(coflow::config::parse_run_clock("wall"), RunClock::kWall);
  EXPECT_EQ(coflow::config::parse_run_clock("lockstep"), RunClock::kLockstep);
  EXPECT_FALSE(coflow::config::parse_run_clock("Wall"));
  EXPECT_STREQ(coflow::config::to_string(RunClock::kWall), "wall");
}

}  // namespace
