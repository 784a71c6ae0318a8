#pragma once
// The flight's processes with their own arguments, for `coflow run` and `coflow launch`
// alike: from the layout the strict check resolved (check::CheckedScenario::layout), so
// that both start exactly the same processes the same way.
#include <string>
#include <vector>

#include "coflow/config/run_layout.hpp"
#include "scenario_check.hpp"

namespace coflow::tools {

// The arguments a process takes beyond every process's own (--scenario, --out, --clock,
// --domain, --partition, ...): "--id i" for an agent and an arm bridge, and for a PX4 bridge
// also "--px4-release R --mode M --namespace <prefix>_<i>".
std::vector<std::string> own_arguments(const config::RunProcess& p,
                                       const check::CheckedScenario& c);

}  // namespace coflow::tools
