// GIVEN a scenario file WHEN it is loaded THEN every bad input of contracts.md is
// rejected with one line naming the file, the key and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "coflow/config/run_settings.hpp"
#include "coflow/config/scenario_loader.hpp"

namespace {

using coflow::config::ConfigError;
using coflow::config::load_scenario;
using coflow::config::load_scenario_file;
using coflow::config::Node;

const char* kGood = R"(name: single-obstacle
start: [0.0, 0.0]
goal: [6.0, 0.0]
altitude: 1.0
constraints:
  v_max: 0.8
  kappa_max: 2.5
obstacles:
  - {center: [3.0, 0.1], radius: 0.3}
sensing_range: 2.0
team:
  agents: 2
  grasp_distance: 1.2
  robot_radius: 0.3
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// Loads `text` and returns the error message ("" when it loads).
std::string error_of(const std::string& text) {
  try {
    load_scenario(Node::load_string(text, "scenario.yaml"));
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    return e.what();
  }
  return "";
}

TEST(ScenarioConfig, ContractExampleLoadsWithEveryKey) {
  const auto s = load_scenario(Node::load_string(kGood, "scenario.yaml"));
  EXPECT_EQ(s.name, "single-obstacle");
  EXPECT_DOUBLE_EQ(s.goal_m.x(), 6.0);
  EXPECT_DOUBLE_EQ(s.constraints.v_max_mps, 0.8);
  EXPECT_DOUBLE_EQ(s.constraints.kappa_max_per_m, 2.5);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.obstacles[0].center_m.y(), 0.1);
  EXPECT_DOUBLE_EQ(s.obstacles[0].radius_m, 0.3);
  EXPECT_DOUBLE_EQ(s.sensing_range_m, 2.0);
  EXPECT_EQ(s.team.agents, 2);
  EXPECT_DOUBLE_EQ(s.team.grasp_distance_m, 1.2);
  EXPECT_DOUBLE_EQ(s.team.robot_radius_m, 0.3);
  // Inflation (erratum 9): 0.3 + 0.6 (half the bar) + 0.3 + 0.1 margin.
  EXPECT_NEAR(coflow::scenario::inflated_radius_m(s, s.obstacles[0]), 1.3, 1e-12);
}

TEST(ScenarioConfig, ObstacleVelocityIsReadAndDefaultsToStatic) {
  const auto still = load_scenario(Node::load_string(kGood, "scenario.yaml"));
  EXPECT_FALSE(still.obstacles[0].moving());
  EXPECT_EQ(still.obstacles[0].center_at(12.5), still.obstacles[0].center_m);
  const auto s = load_scenario(Node::load_string(
      replace(kGood, "radius: 0.3}", "radius: 0.3, velocity: [0.0, -0.25]}"), "scenario.yaml"));
  ASSERT_TRUE(s.obstacles[0].moving());
  EXPECT_DOUBLE_EQ(s.obstacles[0].velocity_mps.y(), -0.25);
  // Centre at t = 0, then constant velocity.
  EXPECT_NEAR(s.obstacles[0].center_at(2.0).y(), 0.1 - 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.obstacles[0].center_at(2.0).x(), 3.0);
}

TEST(ScenarioConfig, UnreadableFileNamesTheFile) {
  try {
    load_scenario_file("/nonexistent/dir/scenario.yaml");
    FAIL() << "loaded a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scenario.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot be read"), std::string::npos);
  }
}

TEST(ScenarioConfig, NotYaml) {
  EXPECT_NE(error_of("start: [0, 0\ngoal: ]"), "");
  EXPECT_NE(error_of("- just\n- a list\n").find("mapping"), std::string::npos);
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;   // expected in the message
  const char* what;  // expected in the message
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, RejectedNamingFileKeyAndProblem) {
  const BadCase& c = GetParam();
  const std::string msg = error_of(replace(kGood, c.from, c.to));
  ASSERT_NE(msg, "") << c.name << " was accepted";
  EXPECT_EQ(msg.rfind("scenario.yaml: ", 0), 0u) << msg;
  EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Contract, BadScenario,
    ::testing::Values(
        BadCase{"WrongTypeString", "v_max: 0.8", "v_max: fast", "constraints.v_max", "number"},
        BadCase{"WrongTypeList", "altitude: 1.0", "altitude: [1, 2]", "altitude", "number"},
        BadCase{"WrongTypeInt", "agents: 2", "agents: 2.5", "team.agents", "whole number"},
        BadCase{"MissingGoal", "goal: [6.0, 0.0]\n", "", "goal", "required"},
        BadCase{"MissingTeam", "team:\n  agents: 2\n  grasp_distance: 1.2\n  robot_radius: 0.3\n",
                "", "team", "required"},
        BadCase{"MissingKappa", "  kappa_max: 2.5\n", "", "constraints.kappa_max", "required"},
        BadCase{"NanNumber", "v_max: 0.8", "v_max: .nan", "constraints.v_max", "finite"},
        BadCase{"InfNumber", "altitude: 1.0", "altitude: .inf", "altitude", "finite"},
        BadCase{"NanInList", "goal: [6.0, 0.0]", "goal: [6.0, .nan]", "goal[1]", "finite"},
        BadCase{"ShortList", "goal: [6.0, 0.0]", "goal: [6.0]", "goal", "2 numbers"},
        BadCase{"NegativeRadius", "radius: 0.3", "radius: -0.3", "obstacles[0].radius", "[0,"},
        // Moving obstacles (issue #29): velocity [vx, vy] in m/s, finite, at most 5 m/s.
        BadCase{"NanVelocity", "radius: 0.3}", "radius: 0.3, velocity: [0.1, .nan]}",
                "obstacles[0].velocity[1]", "finite"},
        BadCase{"InfVelocity", "radius: 0.3}", "radius: 0.3, velocity: [.inf, 0]}",
                "obstacles[0].velocity[0]", "finite"},
        BadCase{"AbsurdVelocity", "radius: 0.3}", "radius: 0.3, velocity: [30.0, 0.0]}",
                "obstacles[0].velocity", "speed at most 5 m/s"},
        BadCase{"ShortVelocity", "radius: 0.3}", "radius: 0.3, velocity: [0.3]}",
                "obstacles[0].velocity", "2 numbers"},
        BadCase{"VelocityNotNumbers", "radius: 0.3}", "radius: 0.3, velocity: fast}",
                "obstacles[0].velocity", "list of numbers"},
        BadCase{"StartInsideInflated", "center: [3.0, 0.1]", "center: [0.5, 0.5]", "start",
                "inside inflated obstacles[0]"},
        BadCase{"GoalInsideInflated", "center: [3.0, 0.1]", "center: [6.0, 1.2]", "goal",
                "inside inflated obstacles[0]"},
        BadCase{"OneAgent", "agents: 2", "agents: 1", "team.agents", "[2,"},
        BadCase{"NegativeAgents", "agents: 2", "agents: -3", "team.agents", "[2,"},
        BadCase{"UnknownKey", "sensing_range: 2.0", "sensing_range: 2.0\nsensing_rnage: 3",
                "sensing_rnage", "not a known key"},
        BadCase{"NegativeVmax", "v_max: 0.8", "v_max: -0.8", "constraints.v_max", "must be in"},
        BadCase{"ZeroSensing", "sensing_range: 2.0", "sensing_range: 0", "sensing_range",
                "must be in"},
        BadCase{"BadAirframe", "sensing_range: 2.0",
                "sensing_range: 2.0\nmanipulator: {airframe: octo}", "manipulator.airframe",
                "quad_x or hex"},
        BadCase{"LinkCountMismatch", "sensing_range: 2.0",
                "sensing_range: 2.0\nmanipulator: {arm_dof: 2, link_length: [0.2]}",
                "manipulator.link_length", "arm_dof entries"},
        BadCase{"ObstacleNotMapping", "  - {center: [3.0, 0.1], radius: 0.3}", "  - 3.0",
                "obstacles[0]", "mapping"},
        // A second value is never silently ignored, nor is a key without a value taken
        // for its default, nor a second document dropped.
        BadCase{"DuplicateKey", "altitude: 1.0", "altitude: 1.0\naltitude: -5", "altitude",
                "given twice"},
        BadCase{"DuplicateNestedKey", "  v_max: 0.8", "  v_max: 0.8\n  v_max: 0.9",
                "constraints.v_max", "given twice"},
        BadCase{"NullValue", "sensing_range: 2.0", "sensing_range: 2.0\npayload: {mass: ~}",
                "payload.mass", "has no value"},
        BadCase{"SecondDocument", "sensing_range: 2.0", "sensing_range: 2.0\n---\nname: other", "-",
                "2 YAML documents"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(ScenarioConfig, FileOnDiskLoads) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("coflow_cfg_" + std::to_string(::getpid()) + ".yaml");
  { std::ofstream(path) << kGood; }
  const auto s = load_scenario_file(path.string());
  EXPECT_EQ(s.team.agents, 2);
  std::filesystem::remove(path);
}

TEST(ScenarioConfig, HexcopterWithOneJointArm) {
  const auto s = load_scenario(Node::load_string(
      replace(kGood, "sensing_range: 2.0",
              "sensing_range: 2.0\nmanipulator: {airframe: hex, arm_dof: 1, link_length: [0.3]}"),
      "scenario.yaml"));
  EXPECT_EQ(s.manipulator.rotor_count(), 6);
  EXPECT_EQ(s.manipulator.arm_dof, 1);
  EXPECT_DOUBLE_EQ(s.manipulator.link_length_m[0], 0.3);
}

// GIVEN a key holding a newline, a NUL and five megabytes WHEN it is refused THEN the
// message is one line of sane length.
TEST(ScenarioConfig, AHostileKeyGivesOneShortLine) {
  // YAML escapes in a double-quoted key: a newline, a control character, then 5 MB (an
  // explicit key: implicit ones stop at 1024 characters).
  const std::string key = "\"bad\\nkey\\x01" + std::string(5u << 20, 'k') + "\"";
  const std::string msg = error_of(std::string(kGood) + "? " + key + "\n: 1\n");
  ASSERT_NE(msg, "");
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  EXPECT_NE(msg.find("bad\\nkey\\x01"), std::string::npos) << msg.substr(0, 200);
  EXPECT_NE(msg.find("not a known key"), std::string::npos) << msg.substr(0, 400);
  EXPECT_LT(msg.size(), 600u);
}

}  // namespace

namespace {

using coflow::config::load_run_settings;

coflow::config::RunSettings run_settings(const std::string& run_section) {
  return load_run_settings(Node::load_string(std::string(kGood) + run_section, "test.yaml"));
}

// GIVEN a `run.realtime` section WHEN it is read THEN each process kind gets its own priority
// by its process name (an agent's and a bridge's with their id), and the rest none.
TEST(RunSettings, RealtimePrioritiesGoToTheirProcessKind) {
  const auto s = run_settings("run:\n  realtime: {sim: 40, agent: 35, px4_bridge: 38}\n");
  EXPECT_EQ(s.realtime.of_process("coflow_sim"), 40);
  EXPECT_EQ(s.realtime.of_process("coflow_agent_2"), 35);
  EXPECT_EQ(s.realtime.of_process("coflow_agent_16"), 35);
  EXPECT_EQ(s.realtime.of_process("coflow_px4_bridge_1"), 38);
  EXPECT_EQ(s.realtime.of_process("coflow_planner"), 0);
  EXPECT_EQ(s.realtime.of_process("coflow_mocap_bridge"), 0);
  EXPECT_EQ(s.realtime.of_process("coflow_agentx_1"), 0);
  EXPECT_EQ(s.realtime.of_process("agent_1"), 0);
  EXPECT_EQ(run_settings("").realtime.of_process("coflow_sim"), 0);
}

// GIVEN a priority out of SCHED_FIFO's range for a process, or an unknown process kind WHEN
// read THEN one error naming the key.
TEST(RunSettings, ABadRealtimePriorityOrKindNamesTheKey) {
  for (const auto& [section, key] : std::vector<std::pair<std::string, std::string>>{
           {"run:\n  realtime: {agent: 99}\n", "agent"},
           {"run:\n  realtime: {agent: -1}\n", "agent"},
           {"run:\n  realtime: {agent: 2.5}\n", "agent"},
           {"run:\n  realtime: {tools: 10}\n", "tools"}}) {
    try {
      run_settings(section);
      ADD_FAILURE() << section << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
