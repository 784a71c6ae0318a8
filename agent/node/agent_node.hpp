#pragma once
#include "coflow/node/node.hpp"
namespace coflow::agent {
// The coflow_agent process loop (one manipulator); returns the exit code.
int run_agent_node(node::NodeContext& ctx);
}  // namespace coflow::agent
