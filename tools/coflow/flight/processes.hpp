#pragma once
// The flight's processes with their own arguments, for `coflow run` and `coflow launch`
// alike: from the layout the strict check resolved (check::CheckedScenario::layout), so
// that both start exactly the same processes the same way.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/config/run_layout.hpp"
#include "flight/supervisor.hpp"
#include "scenario_check.hpp"

namespace coflow::tools {

// The arguments a process takes beyond every process's own (--scenario, --out, --clock,
// --domain, --partition, ...): "--id i" for an agent and an arm bridge, and for a PX4 bridge
// also "--px4-release R --mode M --namespace <prefix>_<i>".
std::vector<std::string> own_arguments(const config::RunProcess& p,
                                       const check::CheckedScenario& c);

// restart: on-failure: which of the backend's processes may be started again: the agents and
// the bridges (each rejoins from its aircraft's state), a planner only beside its peer (a lone
// one would start its plan from the start); never the simulator, which is the aircraft.
bool may_restart(const config::RunProcess& p, const config::RunLayout& layout);
std::function<bool(std::size_t)> restartable(const config::RunLayout& layout,
                                             const ProcessBackend& backend);

// The summary's "restarts": each restart as {process, after, at_s, life}.
nlohmann::json restarts_json(const std::vector<Restart>& restarts);

}  // namespace coflow::tools
