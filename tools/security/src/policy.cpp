#include "coflow/security/policy.hpp"

#include <cctype>

#include "coflow/dds/topics.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::security {

namespace {

namespace d = coflow::dds;

// "agent_12" with prefix "agent_" -> true: a number of the team's ids follows (1..the largest
// team, no leading zero), so that no identity is issued for an aircraft no team can have.
bool numbered(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name[prefix.size()] == '0' || name.size() - prefix.size() > 2) return false;
  int id = 0;
  for (std::size_t i = prefix.size(); i < name.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(name[i])) == 0) return false;
    id = 10 * id + (name[i] - '0');
  }
  return id >= 1 && id <= scenario::kMaxTeamSize;
}

}  // namespace

std::optional<Role> role_of(const std::string& identity) {
  if (identity == "planner" || identity == "planner_standby") return Role::kPlanner;
  if (identity == "sim") return Role::kSim;
  if (identity == "mocap_bridge") return Role::kMocapBridge;
  if (identity == "operator") return Role::kOperator;
  if (numbered(identity, "agent_")) return Role::kAgent;
  if (numbered(identity, "px4_bridge_")) return Role::kPx4Bridge;
  if (numbered(identity, "arm_bridge_")) return Role::kArmBridge;
  return std::nullopt;
}

std::string_view to_string(Role r) {
  switch (r) {
    case Role::kPlanner:
      return "planner";
    case Role::kAgent:
      return "agent";
    case Role::kSim:
      return "sim";
    case Role::kMocapBridge:
      return "mocap_bridge";
    case Role::kPx4Bridge:
      return "px4_bridge";
    case Role::kArmBridge:
      return "arm_bridge";
    case Role::kOperator:
      return "operator";
  }
  return "?";
}

namespace {
Grants grants_for_every_instance(Role r);
}  // namespace

int instance_of(const std::string& identity) {
  for (const char* prefix : {"agent_", "px4_bridge_", "arm_bridge_"}) {
    if (numbered(identity, prefix)) return std::stoi(identity.substr(std::string(prefix).size()));
  }
  return 0;
}

Grants grants_for(Role r, int instance) {
  Grants g = grants_for_every_instance(r);
  if (r == Role::kAgent || r == Role::kPx4Bridge || r == Role::kArmBridge) g.instance = instance;
  if (r == Role::kAgent) g.every_instance = {d::kAgentStateTopic.info.name};
  return g;
}

namespace {
Grants grants_for_every_instance(Role r) {
  const auto clock = d::kClockTopic.info.name;
  const auto pose = d::kMocapPoseTopic.info.name;
  const auto onboard = d::kOnboardTopic.info.name;
  const auto arm_state = d::kArmStateTopic.info.name;
  const auto obstacles = d::kObstacleTopic.info.name;
  const auto setpoint = d::kSetpointTopic.info.name;
  const auto path = d::kPathTopic.info.name;
  const auto decision = d::kDecisionTopic.info.name;
  const auto mission = d::kMissionTopic.info.name;
  const auto mission_reply = d::kMissionReplyTopic.info.name;
  const auto state = d::kAgentStateTopic.info.name;
  const auto command = d::kCommandTopic.info.name;
  const auto truth = d::kTruthTopic.info.name;
  switch (r) {
    case Role::kPlanner:  // planner/node/planner_node.cpp (either of two: the standby too)
      return {{setpoint, path, decision},
              {clock, obstacles, state, pose, mission, setpoint, decision}};
    case Role::kAgent:  // agent/node/agent_node.cpp
      return {{state, command}, {clock, setpoint, onboard, pose, state, mission}};
    case Role::kSim:  // sim/node/sim_node.cpp (arm states: its PX4 side, a scenario's px4:)
      return {{clock, pose, onboard, arm_state, obstacles, truth}, {command, setpoint}};
    case Role::kMocapBridge:  // mocap_bridge/node/bridge_node.cpp
      return {{pose}, {}};
    case Role::kPx4Bridge:
      // hardware_bridge/px4/node/px4_bridge_node.cpp: the agent's command and its arm's
      // state in, the onboard state out; arming only on an operator's mission; the clock
      // of the run; its answer to a mission (a refusal's reason) back to the operator. Its
      // PX4 topics (rt/<ns>/fmu/...) are outside this table (docs/security.md).
      return {{onboard, mission_reply}, {command, mission, arm_state, clock}};
    case Role::kArmBridge:  // hardware_bridge/dynamixel/node/arm_bridge_node.cpp
      return {{arm_state}, {command, clock}};
    case Role::kOperator: {
      // People watch everything (coflow topic echo/hz, coflow run's progress) and command
      // the mission, nothing else.
      Grants g{{mission}, {}};
      for (const auto& t : d::kAllTopics) g.subscribe.push_back(t.name);
      return g;
    }
  }
  return {};
}
}  // namespace

std::vector<std::string> team_identities(int agents) {
  std::vector<std::string> ids{"planner", "planner_standby"};
  for (int i = 1; i <= agents; ++i) ids.push_back("agent_" + std::to_string(i));
  ids.emplace_back("sim");
  ids.emplace_back("mocap_bridge");
  for (int i = 1; i <= agents; ++i) ids.push_back("px4_bridge_" + std::to_string(i));
  for (int i = 1; i <= agents; ++i) ids.push_back("arm_bridge_" + std::to_string(i));
  ids.emplace_back("operator");
  return ids;
}

std::string topic_pattern(std::string_view topic_name, int instance) {
  // A per-instance topic is one DDS topic per agent (or body), "<name>/<id>": all of them, or
  // the one aircraft's.
  for (const auto& t : d::kAllTopics) {
    if (t.name == topic_name && t.per_instance)
      return "*" + std::string(topic_name) + "/" + (instance > 0 ? std::to_string(instance) : "*");
  }
  return "*" + std::string(topic_name);
}

}  // namespace coflow::security
