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

bool may_restart(const config::RunProcess& p, const config::RunLayout& layout) {
  using Role = config::RunProcess::Role;
  switch (p.role) {
    case Role::kSim:
      return false;
    case Role::kPlanner:
      return layout.standby_planner;
    case Role::kAgent:
    case Role::kMocapBridge:
    case Role::kPx4Bridge:
    case Role::kArmBridge:
      return true;
  }
  return false;
}

std::function<bool(std::size_t)> restartable(const config::RunLayout& layout,
                                             const ProcessBackend& backend) {
  return [&layout, &backend](std::size_t i) { return may_restart(backend.process(i), layout); };
}

nlohmann::json restarts_json(const std::vector<Restart>& restarts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Restart& r : restarts)
    a.push_back({{"process", r.label}, {"after", r.how}, {"at_s", r.at_s}, {"life", r.life}});
  return a;
}

}  // namespace coflow::tools
