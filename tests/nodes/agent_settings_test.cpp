// The `agent:` section reaches the agent core's settings (it was once ignored wholesale: the
// truth of a run with other gains was byte-identical).
#include "coflow/agent/node/agent_settings.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/config/yaml_node.hpp"

namespace {

std::string shipped() {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

coflow::agent::AgentConfig config_with(const std::string& extra, int index) {
  const auto root = coflow::config::Node::load_string(shipped() + extra, "test.yaml");
  const auto s = coflow::config::load_scenario(root);
  return coflow::agent::load_agent_config(root, s, index);
}

TEST(AgentSettings, TheSectionsGainsFormationAndPostureReachTheCore) {
  const auto plain = config_with("", 0);
  const auto c = config_with(
      "agent: {gains: {position_kp: [5, 5, 7], max_tilt: 0.5, joint_kp: 90}, "
      "formation: {max_correction: 0.2, centroid_gain: 1.5}, ee_pitch: 0.1, joint_armature: "
      "0.0002}\n",
      0);
  EXPECT_EQ(c.gains.position_kp_per_s2, Eigen::Vector3d(5, 5, 7));
  EXPECT_DOUBLE_EQ(c.gains.max_tilt_rad, 0.5);
  EXPECT_DOUBLE_EQ(c.gains.joint_kp_per_s2, 90.0);
  EXPECT_DOUBLE_EQ(c.formation.max_correction_mps, 0.2);
  EXPECT_DOUBLE_EQ(c.formation.centroid_gain_per_s, 1.5);
  EXPECT_DOUBLE_EQ(c.ee_pitch_rad, 0.1);
  EXPECT_DOUBLE_EQ(c.manipulator.arm.joint_armature_kgm2, 0.0002);
  // What the section does not name keeps the default.
  EXPECT_EQ(c.gains.velocity_kd_per_s, plain.gains.velocity_kd_per_s);
  EXPECT_DOUBLE_EQ(c.formation.distance_gain_per_m2_s, plain.formation.distance_gain_per_m2_s);
  EXPECT_NE(c.gains.position_kp_per_s2, plain.gains.position_kp_per_s2);
  // The jerk's feed-forward: off by default for the shipped two-agent bar, on when asked.
  EXPECT_FALSE(plain.gains.jerk_feedforward);
  EXPECT_TRUE(config_with("agent: {gains: {jerk_feedforward: true}}\n", 0).gains.jerk_feedforward);
}

TEST(AgentSettings, AnUnknownKeyIsNamedWithItsPath) {
  try {
    config_with("agent: {formation: {gain: 1}}\n", 0);
    FAIL() << "accepted";
  } catch (const coflow::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("agent.formation.gain"), std::string::npos) << e.what();
  }
}

}  // namespace
