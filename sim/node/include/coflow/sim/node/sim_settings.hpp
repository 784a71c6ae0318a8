#pragma once
// The `sim:` section of a scenario file -> coflow::sim::SimConfig (docs/sim.md lists keys).
#include "coflow/config/yaml_node.hpp"
#include "coflow/sim/sim_config.hpp"

namespace coflow::sim {
SimConfig load_sim_config(const config::Node& root);

// `sim: {natnet: {...}}`: stream the emulated motion capture as NatNet on loopback (the
// hardware path through coflow_mocap_bridge) instead of on the pose topic.
struct NatNetEmitterSettings {
  bool enabled{false};
  std::uint16_t command_port{1510};
  std::uint16_t data_port{1511};
  bool up_axis_z{false};  // stream convention; Motive's default is Y-up
};
NatNetEmitterSettings load_natnet_emitter(const config::Node& root);

// Everything of the `sim:` section. No DDS: the tools check a scenario with it too.
struct SimSettings {
  SimConfig sim;
  bool sense_from_payload{false};  // `sense_from: payload` (default `desired`: the planner's x_c^d)
  NatNetEmitterSettings natnet;
  // Wall clock: how long (in tick periods) a tick waits after publishing the agents' state
  // for their commands computed from it (`answer_window`; 0: apply whatever is there).
  double answer_window{0.5};
  // Wall clock: a stall of the simulator (or of the machine) up to this long is caught up,
  // its ticks run back to back, so that the world's time keeps up with the wall's as the
  // agents' and the planner's clocks do (`catch_up`; 0: the ticks are dropped).
  double catch_up_s{0.5};
  // Wall clock, the simulator as each aircraft's flight controller: an aircraft without a
  // command for this long holds position on its own loops (`offboard_loss`; PX4's
  // COM_OF_LOSS_T, whose default is 1 s; 0: the last command stays, as before).
  double offboard_loss_s{0.5};
};
// Throws config::ConfigError naming the key.
SimSettings load_sim_settings(const config::Node& root);
}  // namespace coflow::sim
