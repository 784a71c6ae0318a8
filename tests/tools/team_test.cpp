// GIVEN a team inventory and a flight's layout WHEN they are compared THEN every process
// of the layout is on a computer and every computer's processes are the layout's, or one
// line names the team file and the process.
#include "team.hpp"

#include <gtest/gtest.h>

#include <string>

#include "coflow/config/run_layout.hpp"

namespace {

using coflow::config::Node;
using coflow::config::resolve_run_layout;
using coflow::config::RunClock;
using coflow::config::RunLayout;
using coflow::config::RunProcess;
using coflow::tools::check_team_against;
using coflow::tools::Computer;
using coflow::tools::Team;
using Role = RunProcess::Role;

RunLayout layout(const std::string& sections, RunClock clock = RunClock::kLockstep) {
  return resolve_run_layout(Node::load_string("name: x\n" + sections, "s.yaml"), 2, clock);
}

Computer computer(const std::string& name, std::vector<RunProcess> processes) {
  Computer c;
  c.name = name;
  c.processes = std::move(processes);
  return c;
}

// The demo team: sim and planner on the ground, an agent on each aircraft.
Team team(std::vector<RunProcess> extra_a = {}, std::vector<RunProcess> extra_b = {}) {
  Team t;
  t.file = "team.yaml";
  std::vector<RunProcess> a = {{Role::kSim, 0}, {Role::kPlanner, 0}, {Role::kAgent, 1}};
  std::vector<RunProcess> b = {{Role::kAgent, 2}};
  a.insert(a.end(), extra_a.begin(), extra_a.end());
  b.insert(b.end(), extra_b.begin(), extra_b.end());
  t.computers = {computer("uav1", a), computer("uav2", b)};
  return t;
}

TEST(TeamAgainstLayout, GivenEveryProcessOnOneComputerThenTheTeamFits) {
  EXPECT_EQ(check_team_against(team(), layout("")), "");
  EXPECT_EQ(check_team_against(team({{Role::kPx4Bridge, 1}}, {{Role::kPx4Bridge, 2}}),
                               layout("px4: {}\n")),
            "");
}

TEST(TeamAgainstLayout, GivenAPx4ScenarioWhoseBridgesAreOnNoComputerThenOneLineNamesTheFirst) {
  EXPECT_EQ(check_team_against(team(), layout("px4: {}\n")),
            "team.yaml: computers: no computer runs 'px4_bridge 1'");
  EXPECT_EQ(check_team_against(team({{Role::kPx4Bridge, 1}}), layout("px4: {}\n")),
            "team.yaml: computers: no computer runs 'px4_bridge 2'");
}

TEST(TeamAgainstLayout, GivenAProcessTheScenarioDoesNotHaveThenOneLineNamesItsComputer) {
  EXPECT_EQ(check_team_against(team({}, {{Role::kPx4Bridge, 2}}), layout("")),
            "team.yaml: computers: uav2: 'px4_bridge 2' but the scenario has no px4 section");
  EXPECT_EQ(check_team_against(team({}, {{Role::kAgent, 3}}), layout("")),
            "team.yaml: computers: uav2: 'agent 3' but the scenario has 2 agents");
  EXPECT_EQ(check_team_against(team({{Role::kMocapBridge, 0}}), layout("")),
            "team.yaml: computers: uav1: 'mocap_bridge' but the scenario has no mocap source");
  EXPECT_EQ(check_team_against(team({}, {{Role::kArmBridge, 1}}), layout("")),
            "team.yaml: computers: uav2: 'arm_bridge 1' but the scenario has no arm_servos "
            "section");
}

TEST(TeamAgainstLayout, GivenNoSimulatorThenOnlyTheWallClockFlies) {
  Team t = team();
  t.computers[0].processes.erase(t.computers[0].processes.begin());  // the simulator
  EXPECT_EQ(check_team_against(t, layout("")),
            "team.yaml: computers: no computer runs 'sim' (lockstep needs the simulator)");
  EXPECT_EQ(check_team_against(t, layout("", RunClock::kWall)), "");
}

TEST(TeamAgainstLayout, GivenAMocapSourceThenTheBridgeMustBeOnAComputer) {
  EXPECT_EQ(check_team_against(team(), layout("mocap: {source: natnet}\n")),
            "team.yaml: computers: no computer runs 'mocap_bridge'");
}

}  // namespace
