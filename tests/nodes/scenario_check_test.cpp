// check::check_scenario_file, the one check of coflow plan, run and check: what no process
// could fly is refused before anything starts, naming the file and the key.
#include "scenario_check.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "coflow/config/yaml_node.hpp"

namespace {

namespace fs = std::filesystem;

std::string shipped() {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message for the shipped scenario plus `extra`; "" when it passes.
std::string refusal(const std::string& extra) {
  const fs::path f =
      fs::temp_directory_path() / ("coflow_check_" + std::to_string(getpid()) + ".yaml");
  std::ofstream(f) << shipped() << extra;
  std::string msg;
  try {
    coflow::check::check_scenario_file(f.string());
  } catch (const coflow::config::ConfigError& e) {
    msg = e.what();
  }
  fs::remove(f);
  return msg;
}

TEST(ScenarioCheck, TheShippedScenarioPasses) { EXPECT_EQ(refusal(""), ""); }

struct Case {
  const char* name;
  const char* extra;
  const char* key;
};
class Refused : public ::testing::TestWithParam<Case> {};

TEST_P(Refused, NamingTheKey) {
  const std::string msg = refusal(GetParam().extra);
  ASSERT_NE(msg, "") << GetParam().name << " passed";
  EXPECT_NE(msg.find(std::string(": ") + GetParam().key + ": "), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    WhatNoTeamCouldFly, Refused,
    ::testing::Values(
        Case{"StepNotDividingThePeriod", "sim: {step_s: 0.0003}\n", "sim.step_s"},
        Case{"RateWithoutWholeNanoseconds", "run: {control_rate_hz: 300}\n", "run.control_rate_hz"},
        Case{"RotorsTooWeak", "manipulator: {omega_max: 500}\n", "manipulator.omega_max"},
        Case{"IdleTooFast", "manipulator: {omega_min: 900}\n", "manipulator.omega_min"},
        Case{"PayloadTooHeavy", "payload: {mass: 10000}\n", "payload.mass"},
        Case{"NoGravity", "sim: {gravity: 0}\n", "sim.gravity"},
        Case{"MisspeltMocapSource", "mocap: {sourc: natnet}\n", "mocap.source"},
        Case{"UnknownAgentKey", "agent: {gains: {position_kp: [6, 6, 8]}, gain: 1}\n",
             "agent.gain"},
        Case{"UnknownGain", "agent: {gains: {kp: 1}}\n", "agent.gains.kp"},
        Case{"BadFailsafe", "failsafe: {land_after: 1}\n", "failsafe.land_after"},
        Case{"BadPlannerMethod", "planner: {method: astar}\n", "planner.method"},
        Case{"UnreadableReplay", "mocap: {source: pcap, file: /nonexistent.pcap}\n", "mocap.file"}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// The gains the documentation lists are read (they were ignored wholesale).
TEST(ScenarioCheck, AgentGainsAreRead) {
  EXPECT_EQ(refusal("agent: {gains: {position_kp: [5, 5, 7], max_tilt: 0.5}, formation: "
                    "{max_correction: 0.2}}\n"),
            "");
  EXPECT_NE(refusal("agent: {gains: {max_tilt: 3}}\n").find("agent.gains.max_tilt"),
            std::string::npos);
}

}  // namespace
