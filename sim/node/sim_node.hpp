#pragma once
#include "coflow/node/node.hpp"

namespace coflow::sim {
// The coflow_sim process: owns time, publishes clock, poses, onboard states, obstacle
// detections and truth; consumes actuator commands (lockstep: waits for every agent's
// command of each tick). Writes truth.csv and sim_summary.json. Returns the exit code.
int run_sim_node(node::NodeContext& ctx);
}  // namespace coflow::sim
