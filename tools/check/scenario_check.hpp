#pragma once
// The one strict check of a scenario file, the same for `coflow plan`, `coflow run` and
// `coflow check`, made before any process starts: every section as its process will read
// it (unknown keys, wrong types, out-of-range values, a key given twice, a key without a
// value, a second YAML document), every core built from it (the planner, each agent, the
// simulator), and what no team could fly (a step that does not divide the control period,
// rotors that cannot hold the team up, a gravity the agents' model does not assume).
// Throws config::ConfigError: "<file>: <key>: <problem>", one line, exit 2.
#include <string>

#include "coflow/config/run_layout.hpp"
#include "coflow/config/run_settings.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::check {

struct CheckedScenario {
  scenario::Scenario scenario;
  config::RunSettings run;
  // Every process of the flight (the simulator, the planner, the agents, the bridges the
  // sections ask for), resolved once: coflow run and coflow launch start exactly these.
  config::RunLayout layout;
  // The PX4 bridges' options when the layout has them (vehicle i's namespace is
  // "<px4_namespace>_<i>").
  std::string px4_release, px4_mode, px4_namespace;
};

// `clock`: the run's (it decides nothing in the check, only the layout's clock).
CheckedScenario check_scenario_file(const std::string& path,
                                    config::RunClock clock = config::RunClock::kLockstep);

// The largest rotor speed at hover as a fraction of omega_max that a team may need: above
// it there is too little thrust left to climb, turn and reject disturbances.
inline constexpr double kMaxHoverSpeedFraction = 0.85;

}  // namespace coflow::check
