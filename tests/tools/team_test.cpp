// GIVEN a team inventory and a flight's layout WHEN they are compared THEN every process
// of the layout is on a computer and every computer's processes are the layout's, or one
// line names the team file and the process.
#include "team.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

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

TEST(TeamAgainstLayout, GivenAStandbyPlannerThenItMustBeOnAComputerAndAskedFor) {
  const RunProcess standby{Role::kPlanner, 1};
  EXPECT_EQ(standby.label(), "planner standby");
  EXPECT_EQ(standby.name(), "planner_standby");
  const RunLayout with = layout("run: {standby_planner: true}\n");
  ASSERT_EQ(with.processes.size(), 5u);
  EXPECT_EQ(with.processes[2], standby);
  EXPECT_EQ(check_team_against(team({}, {standby}), with), "");
  EXPECT_EQ(check_team_against(team(), with),
            "team.yaml: computers: no computer runs 'planner standby'");
  EXPECT_EQ(check_team_against(team({}, {standby}), layout("")),
            "team.yaml: computers: uav2: 'planner standby' but the scenario asks for no standby "
            "(run.standby_planner)");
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

namespace {

// GIVEN a team file whose ssh host, user or alias starts with '-' WHEN it is loaded THEN it is
// refused with one line naming the key: ssh would take the value for an option
// ("-oProxyCommand=..." runs a command on the operator's computer).
TEST(TeamFile, GivenAnSshValueThatStartsWithADashThenOneLineNamesTheKey) {
  const std::string dir = ::testing::TempDir() + "coflow_team_dash";
  std::filesystem::create_directories(dir);
  for (const auto& [ssh, key] :
       std::vector<std::pair<std::string, std::string>>{{"{host: -oProxyCommand=touch}", "host"},
                                                        {"{host: 127.0.0.1, user: -x}", "user"},
                                                        {"{alias: -F}", "alias"}}) {
    const std::string file = dir + "/team.yaml";
    std::ofstream(file)
        << "name: dash\ndomain: 0\ncomputers:\n  - name: leader\n    ssh: " << ssh
        << "\n    install: /usr/local\n    work: /tmp/coflow-dash\n"
           "    address: 127.0.0.1\n    processes: [sim, planner, agent 1, agent 2]\n";
    try {
      coflow::tools::load_team(file);
      ADD_FAILURE() << ssh << " was accepted";
    } catch (const coflow::config::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find("must not start with '-'"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// GIVEN a team file that places the standby planner WHEN it is loaded THEN it is that process.
TEST(TeamFile, GivenPlannerStandbyThenItIsTheSecondPlanner) {
  const std::string dir = ::testing::TempDir() + "coflow_team_standby";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/team.yaml";
  std::ofstream(dir + "/team.xml") << "<profiles/>\n";  // only its existence is checked here
  std::ofstream(file) << "name: sb\ndomain: 0\ncomputers:\n  - name: leader\n"
                         "    ssh: {host: 127.0.0.1}\n    install: /usr/local\n"
                         "    work: /tmp/coflow-sb\n    address: 127.0.0.1\n"
                         "    profile: {file: team.xml, name: coflow_team}\n"
                         "    processes: [sim, planner, agent 1, agent 2]\n"
                         "  - name: spare\n    ssh: {host: 127.0.0.2}\n    install: /usr/local\n"
                         "    work: /tmp/coflow-sb\n    address: 127.0.0.2\n"
                         "    profile: {file: team.xml, name: coflow_team}\n"
                         "    processes: [planner standby]\n";
  const Team t = coflow::tools::load_team(file);
  ASSERT_EQ(t.computers.size(), 2u);
  ASSERT_EQ(t.computers[1].processes.size(), 1u);
  EXPECT_EQ(t.computers[1].processes[0], (RunProcess{Role::kPlanner, 1}));
  std::filesystem::remove_all(dir);
}

}  // namespace
