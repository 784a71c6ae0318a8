#pragma once
// The agent's sections of a scenario file (`agent:`, `failsafe:`) -> its core's settings. No DDS:
// `coflow plan` and `coflow run` check them too before anything starts.
#include "coflow/agent/failsafe.hpp"
#include "coflow/config/yaml_node.hpp"

namespace coflow::agent {

// Throws config::ConfigError naming the key (unknown key, wrong type, out of range).
FailsafeParams load_failsafe(const config::Node& root);

// Agent `agent_index`'s core settings: make_agent_config() of the scenario with the
// `agent:` section's gains, formation and posture on top (docs/agent.md lists the keys).
AgentConfig load_agent_config(const config::Node& root, const scenario::Scenario& s,
                              int agent_index);

}  // namespace coflow::agent
