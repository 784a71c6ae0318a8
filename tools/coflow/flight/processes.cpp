#include "processes.hpp"

namespace coflow::tools {

std::vector<std::string> own_arguments(const config::RunProcess& p,
                                       const check::CheckedScenario& c) {
  using Role = config::RunProcess::Role;
  switch (p.role) {
    case Role::kPlanner:
      if (p.id == 1) return {"--standby"};
      return {};
    case Role::kSim:
    case Role::kMocapBridge:
      return {};
    case Role::kAgent:
    case Role::kArmBridge:
      return {"--id", std::to_string(p.id)};
    case Role::kPx4Bridge:
      return {"--id",          std::to_string(p.id),
              "--px4-release", c.px4_release,
              "--mode",        c.px4_mode,
              "--namespace",   c.px4_namespace + "_" + std::to_string(p.id)};
  }
  return {};
}

}  // namespace coflow::tools
