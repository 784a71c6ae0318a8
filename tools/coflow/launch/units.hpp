#pragma once
// `coflow launch --install-units DIR`: systemd units for computers that start coflow at
// boot, one per process (docs/deployment.md, section 8).
#include <vector>

#include "launch/plan.hpp"

namespace coflow::tools {

class StopSource;

// The pre-flight's first three checks, then the units; the exit status.
int install_units(const LaunchArgs& a, const Team& team, std::vector<ComputerPlan>& plans,
                  const StopSource& stop);

}  // namespace coflow::tools
