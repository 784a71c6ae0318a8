#pragma once
// The one strict check of a scenario file, the same for `coflow plan`, `coflow run` and
// `coflow check`, made before any process starts: every section as its process will read
// it (unknown keys, wrong types, out-of-range values, a key given twice, a key without a
// value, a second YAML document), every core built from it (the planner, each agent, the
// simulator), and what no team could fly (a step that does not divide the control period,
// rotors that cannot hold the team up, a gravity the agents' model does not assume).
// Throws config::ConfigError: "<file>: <key>: <problem>", one line, exit 2.
#include <string>

#include "coflow/config/run_settings.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::check {

struct CheckedScenario {
  scenario::Scenario scenario;
  config::RunSettings run;
  bool uses_bridge{false};  // a `mocap: {source: ...}` section: coflow run starts the bridge
  // A `px4:` section: coflow run starts one coflow_px4_bridge per agent with these options
  // (vehicle i's namespace is "<px4_namespace>_<i>").
  bool uses_px4{false};
  std::string px4_release, px4_mode, px4_namespace;
};

CheckedScenario check_scenario_file(const std::string& path);

// The largest rotor speed at hover as a fraction of omega_max that a team may need: above
// it there is too little thrust left to climb, turn and reject disturbances.
inline constexpr double kMaxHoverSpeedFraction = 0.85;

}  // namespace coflow::check
