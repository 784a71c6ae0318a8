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
  // Of a per-instance topic ("<name>/<id>"): 0 every instance; i only aircraft i's, so that
  // agent_i's key cannot command another aircraft, nor px4_bridge_i's report its state.
  int instance{0};
  // Subscriptions of every instance even so: the team's states, which each aircraft reads of
  // all its peers (it publishes its own only).
  std::vector<std::string_view> every_instance{};
};
// `instance`: the identity's aircraft (agent_<i>, px4_bridge_<i>, arm_bridge_<i>), which
// then gets that aircraft's instances only; 0 for the team's processes and people.
Grants grants_for(Role r, int instance = 0);
// The aircraft of a numbered identity ("agent_2" -> 2), 0 for the others.
int instance_of(const std::string& identity);

// Every identity of a team of `agents` agents, in a stable order: planner, agent_1..N,
// sim, mocap_bridge, px4_bridge_1..N, arm_bridge_1..N, operator.
std::vector<std::string> team_identities(int agents);

// The permissions pattern of a topic name: any per-run prefix (`--topic-prefix`), then
// the name, then for a per-instance topic "/" and `instance` (any id when 0) (fnmatch, as
// Fast DDS 2.9 matches permissions topics).
std::string topic_pattern(std::string_view topic_name, int instance = 0);

}  // namespace coflow::security
