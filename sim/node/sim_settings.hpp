#pragma once
// The `sim:` section of a scenario file -> coflow::sim::SimConfig (docs/sim.md lists keys).
#include "coflow/config/node.hpp"
#include "coflow/sim/sim_config.hpp"

namespace coflow::sim {
SimConfig load_sim_config(const config::Node& root);
}
