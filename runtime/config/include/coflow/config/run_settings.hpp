#pragma once
// Run-level settings (`run:` section of the scenario file), read by every process and by
// the tools' check. No DDS.
#include <string_view>

#include "coflow/config/yaml_node.hpp"

namespace coflow::config {

// `run.realtime`: each process kind's SCHED_FIFO priority (1..98) on the wall clock, where a
// control cycle has a deadline and a starved process is a late command (docs/deployment.md,
// "Real-time scheduling"); 0 leaves the process to the normal scheduler. Lockstep ignores it.
struct RealtimePriorities {
  int sim{0};
  int planner{0};
  int agent{0};
  int mocap_bridge{0};
  int px4_bridge{0};
  int arm_bridge{0};
  // The priority of the process named `coflow_<kind>` (an agent's and a bridge's with their
  // "_<id>" or not); 0 for any other name.
  int of_process(std::string_view process_name) const;
};

struct RunSettings {
  double control_rate_hz{200.0};   // [Hz] tick rate of the simulator and the agents
  double max_sim_time_s{120.0};    // [s] the run ends (not reached) after this
  double lockstep_timeout_s{5.0};  // [s] wall time a lockstep tick may wait for its inputs
  double record_rate_hz{100.0};    // [Hz] rows of truth.csv
  double settle_time_s{0.5};       // [s] after arrival, recorded before the run ends
  double peer_loss_s{2.0};  // [s] lockstep: an agent's liveliness lost this long ends the run
                            // (long enough that a process starved on a loaded
                            // machine is not taken for a dead one)
  RealtimePriorities realtime;
};

// Throws ConfigError naming the key.
RunSettings load_run_settings(const Node& root);

}  // namespace coflow::config
