#pragma once
// Run-level settings (`run:` section of the scenario file), read by every process and by
// the tools' check. No DDS.
#include "coflow/config/yaml_node.hpp"

namespace coflow::config {

struct RunSettings {
  double control_rate_hz{200.0};   // [Hz] tick rate of the simulator and the agents
  double max_sim_time_s{120.0};    // [s] the run ends (not reached) after this
  double lockstep_timeout_s{5.0};  // [s] wall time a lockstep tick may wait for its inputs
  double record_rate_hz{100.0};    // [Hz] rows of truth.csv
  double settle_time_s{0.5};       // [s] after arrival, recorded before the run ends
  double peer_loss_s{2.0};  // [s] lockstep: an agent's liveliness lost this long ends the run
                            // (long enough that a process starved on a loaded
                            // machine is not taken for a dead one)
};

// Throws ConfigError naming the key.
RunSettings load_run_settings(const Node& root);

}  // namespace coflow::config
