#pragma once
#include "coflow/node/node.hpp"
namespace coflow::planner {
// The coflow_planner process loop; returns the exit code.
int run_planner_node(node::NodeContext& ctx);
}  // namespace coflow::planner
