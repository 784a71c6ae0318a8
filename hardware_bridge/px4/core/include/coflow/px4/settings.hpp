#pragma once
// The scenario's `px4:` section: fly the team through PX4 (issue #13). `coflow run` then starts
// one coflow_px4_bridge per agent, and the simulator speaks PX4's side with the stand-in
// (sim/px4_standin) instead of taking the agents' rotor commands. Pure (a YAML node in, no
// DDS, no files): the bridge, the simulator and the tools' check all read it here.
// docs/scenarios.md lists the keys.
//
//   px4:
//     release: "1.16"          # 1.14, 1.15, 1.16: the firmware's (the bridges' --px4-release)
//     mode: actuator_motors    # or thrust_torque (1.14: thrust_torque only)
//     namespace: uav           # vehicle i's topics are rt/<namespace>_<i>/fmu/...
//     com_of_loss_t: 1.0       # [s] the stand-in's COM_OF_LOSS_T
//     loss_action: position    # the stand-in's COM_OBL_RC_ACT: position, land or hold
//     arm_within_s: 60         # [s, host steady clock] the simulator ends the run if the
//                              # team is not armed by then (a person's time, not the run's)
#include <string>

#include "coflow/config/yaml_node.hpp"
#include "coflow/px4/release.hpp"
#include "coflow/px4/setpoints.hpp"

namespace coflow::px4 {

enum class LossAction : std::uint8_t { kPosition, kLand, kHold };

struct Px4Settings {
  bool enabled{false};  // the section is there
  Release release{Release::kV1_16};
  std::string release_text{"1.16"};
  ControlMode mode{ControlMode::kDirectActuator};
  std::string mode_text{"actuator_motors"};
  std::string namespace_prefix{"uav"};
  double com_of_loss_t_s{1.0};
  LossAction loss_action{LossAction::kPosition};
  double arm_within_s{60.0};
  // Vehicle `agent_id`'s namespace: "<prefix>_<id>".
  std::string vehicle_namespace(int agent_id) const {
    return namespace_prefix + "_" + std::to_string(agent_id);
  }
};

// Throws config::ConfigError naming the key.
Px4Settings load_px4_settings(const config::Node& root);

}  // namespace coflow::px4
