#pragma once
// Who may publish and subscribe what: the least-privilege table behind every permissions
// document, one row per kind of process, taken from the topic table
// (runtime/dds/include/coflow/dds/topics.hpp) and from each process's writers and readers
// (*/node/*.cpp). docs/security.md prints it.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coflow::security {

enum class Role {
  kPlanner,      // coflow_planner: the leader
  kAgent,        // coflow_agent --id i: identity agent_<i>
  kSim,          // coflow_sim: the simulator, standing in for aircraft and motion capture
  kMocapBridge,  // coflow_mocap_bridge
  kPx4Bridge,    // px4_bridge_<i> (issue #13): flight controller <-> coflow
  kArmBridge,    // arm_bridge_<i> (issue #13): arm servos <-> coflow
  kOperator,     // a person: coflow mission, coflow topic, coflow run's progress
};

// The role of an identity name ("agent_3" -> kAgent); nullopt when it names none.
std::optional<Role> role_of(const std::string& identity);
std::string_view to_string(Role r);

struct Grants {
  std::vector<std::string_view> publish;  // topic names (without any per-run prefix)
  std::vector<std::string_view> subscribe;
};
Grants grants_for(Role r);

// Every identity of a team of `agents` agents, in a stable order: planner, agent_1..N,
// sim, mocap_bridge, px4_bridge_1..N, arm_bridge_1..N, operator.
std::vector<std::string> team_identities(int agents);

// The permissions pattern of a topic name: any per-run prefix (`--topic-prefix`), then
// the name, then for a per-instance topic "/" and any id (fnmatch, as Fast DDS 2.9 matches
// permissions topics).
std::string topic_pattern(std::string_view topic_name);

}  // namespace coflow::security
