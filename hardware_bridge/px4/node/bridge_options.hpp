#pragma once
// coflow_px4_bridge's own options (beside the common ones of every process, context.hpp):
//   --namespace NS          PX4's vehicle namespace: topics rt/NS/fmu/... ("" = none)
//   --px4-release R         1.14, 1.15 or 1.16 (any patch release of a line)
//   --mode M                actuator_motors (= direct_actuator) or thrust_torque
// They are taken out of argv before the common parser sees the rest. Pure (no DDS).
#include <string>
#include <vector>

#include "coflow/px4/release.hpp"
#include "coflow/px4/setpoints.hpp"

namespace coflow::px4::node {

struct BridgeOptions {
  std::string ns;  // vehicle namespace, "" for none
  Release release{Release::kV1_16};
  ControlMode mode{ControlMode::kDirectActuator};
};

// Splits argv into the bridge's options and the rest (argv[0] kept). On bad input returns
// false with one line in `error` ("--px4-release 1.13: unknown release (1.14, 1.15, 1.16)").
bool take_bridge_options(int argc, char** argv, BridgeOptions& out, std::vector<char*>& rest,
                         std::string& error);

}  // namespace coflow::px4::node
