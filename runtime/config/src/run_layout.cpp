#include "coflow/config/run_layout.hpp"

namespace coflow::config {

namespace {
using Role = RunProcess::Role;

const char* base_name(Role r) {
  switch (r) {
    case Role::kSim:
      return "sim";
    case Role::kPlanner:
      return "planner";
    case Role::kAgent:
      return "agent";
    case Role::kMocapBridge:
      return "mocap_bridge";
    case Role::kPx4Bridge:
      return "px4_bridge";
    case Role::kArmBridge:
      return "arm_bridge";
  }
  return "?";
}

bool per_aircraft(Role r) {
  return r == Role::kAgent || r == Role::kPx4Bridge || r == Role::kArmBridge;
}
}  // namespace

std::string RunProcess::label() const {
  if (role == Role::kPlanner && id == 1) return "planner standby";
  return per_aircraft(role) ? std::string(base_name(role)) + " " + std::to_string(id)
                            : std::string(base_name(role));
}

std::string RunProcess::name() const {
  if (role == Role::kPlanner && id == 1) return "planner_standby";
  return per_aircraft(role) ? std::string(base_name(role)) + "_" + std::to_string(id)
                            : std::string(base_name(role));
}

std::string RunProcess::binary() const { return std::string("coflow_") + base_name(role); }

std::vector<std::string> RunLayout::identities() const {
  std::vector<std::string> ids;
  ids.reserve(processes.size() + 1);
  for (const RunProcess& p : processes) ids.push_back(p.name());
  ids.emplace_back("operator");
  return ids;
}

std::optional<RunClock> parse_run_clock(std::string_view text) {
  if (text == "lockstep") return RunClock::kLockstep;
  if (text == "wall") return RunClock::kWall;
  return std::nullopt;
}

const char* to_string(RunClock c) { return c == RunClock::kLockstep ? "lockstep" : "wall"; }

RunLayout resolve_run_layout(const Node& root, int agents, RunClock clock) {
  RunLayout l;
  l.clock = clock;
  l.agents = agents;
  l.onboard = root.has("px4") ? OnboardSide::kPx4 : OnboardSide::kSimulator;
  l.poses =
      root.optional_child("mocap").has("source") ? PoseSide::kMocapBridge : PoseSide::kSimulator;
  l.simulator_emits_natnet =
      root.optional_child("sim").optional_child("natnet").optional_bool("enabled", false);
  l.arm_bridges = root.has("arm_servos");
  l.standby_planner = root.optional_child("run").optional_bool("standby_planner", false);
  // NatNet from the simulator is for a bridge to read: without one, nobody would publish the
  // poses the agents watch.
  if (l.simulator_emits_natnet && !l.uses_mocap_bridge()) {
    root.optional_child("sim").child("natnet").fail(
        "enabled", "needs a `mocap: {source: natnet}` section (the bridge that reads it)");
  }
  l.processes.push_back({Role::kSim, 0});
  l.processes.push_back({Role::kPlanner, 0});
  if (l.standby_planner) l.processes.push_back({Role::kPlanner, 1});
  for (int i = 1; i <= agents; ++i) l.processes.push_back({Role::kAgent, i});
  if (l.uses_mocap_bridge()) l.processes.push_back({Role::kMocapBridge, 0});
  for (int i = 1; l.through_px4() && i <= agents; ++i) l.processes.push_back({Role::kPx4Bridge, i});
  for (int i = 1; l.arm_bridges && i <= agents; ++i) l.processes.push_back({Role::kArmBridge, i});
  return l;
}

}  // namespace coflow::config
