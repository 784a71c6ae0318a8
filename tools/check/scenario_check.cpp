#include "scenario_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/node/agent_settings.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/mocap/node/bridge_settings.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/planner/plan_command.hpp"
#include "coflow/px4/settings.hpp"
#include "coflow/sim/node/sim_settings.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::check {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// One rotor's speed at hover for the agent's share of the team's weight.
void check_hover(const config::Node& root, const scenario::Scenario& s, double gravity_mps2) {
  const scenario::Manipulator& m = s.manipulator;
  const double share_kg = m.total_mass_kg() + s.payload.mass_kg / s.team.agents;
  const double per_rotor_n = share_kg * gravity_mps2 / m.rotor_count();
  const double omega = std::sqrt(per_rotor_n / m.k_f);
  const config::Node man = root.optional_child("manipulator");
  const double limit = kMaxHoverSpeedFraction * m.omega_max_rad_s;
  const double omega_alone = std::sqrt(m.total_mass_kg() * gravity_mps2 / m.rotor_count() / m.k_f);
  if (omega > limit && omega_alone <= limit) {
    // The aircraft could fly alone: it is the payload the team cannot carry.
    root.optional_child("payload").fail(
        "mass", "the team of " + std::to_string(s.team.agents) + " cannot carry " +
                    fmt(s.payload.mass_kg) + " kg: each rotor would need " + fmt(omega) +
                    " rad/s, more than " + fmt(100 * kMaxHoverSpeedFraction) +
                    " % of manipulator.omega_max " + fmt(m.omega_max_rad_s));
  }
  if (omega > limit) {
    man.fail("omega_max", "each rotor needs " + fmt(omega) +
                              " rad/s to hold up its share of the team (" + fmt(share_kg) +
                              " kg with payload.mass), more than " +
                              fmt(100 * kMaxHoverSpeedFraction) + " % of omega_max " +
                              fmt(m.omega_max_rad_s) + ": nothing left to climb or turn");
  }
  if (omega < m.omega_min_rad_s) {
    man.fail("omega_min", "each rotor would need " + fmt(omega) +
                              " rad/s at hover, below its idle speed " + fmt(m.omega_min_rad_s) +
                              ": the team could not come down");
  }
}

void check_step(const config::Node& root, const config::RunSettings& run, const sim::SimConfig& c) {
  const double period_s = 1.0 / run.control_rate_hz;
  const double steps = period_s / c.step_s;
  if (std::fabs(steps - std::round(steps)) > 1e-6 * steps) {
    root.optional_child("sim").fail(
        "step_s", "must divide the control period 1/run.control_rate_hz (" + fmt(1e3 * period_s) +
                      " ms) into whole steps, not " + fmt(1e3 * c.step_s) + " ms");
  }
}

}  // namespace

CheckedScenario check_scenario_file(const std::string& path, config::RunClock clock) {
  const config::Node root = config::Node::load_file(path);
  CheckedScenario out;
  out.scenario = config::load_scenario(root);
  const scenario::Scenario& s = out.scenario;
  out.run = config::load_run_settings(root);
  // The planner, as coflow_planner builds it.
  planner::PlannerConfig pc = planner::planner_config_from(s, planner::load_planner_config(root));
  pc.dt_s = 1.0 / out.run.control_rate_hz;
  if (const char* bad = planner::validate_config(pc))
    root.optional_child("planner").fail(bad, "is out of range");
  planner::load_planner_method(root);
  planner::load_baseline_config(root);
  // Each agent, as coflow_agent builds it.
  agent::load_failsafe(root);
  for (int i = 0; i < s.team.agents; ++i) {
    const agent::AgentConfig ac = agent::load_agent_config(root, s, i);
    const agent::AgentCore core(ac);
    (void)core;
  }
  // The simulator, as coflow_sim builds it (its own checks: hover, mocap rate, grasp).
  const sim::SimSettings ss = sim::load_sim_settings(root);
  check_step(root, out.run, ss.sim);
  if (std::fabs(ss.sim.gravity_mps2 - agent::kDefaultGravityMps2) >
      0.02 * agent::kDefaultGravityMps2) {
    root.optional_child("sim").fail(
        "gravity", "the agents' model flies in " + fmt(agent::kDefaultGravityMps2) +
                       " m/s^2; a world of " + fmt(ss.sim.gravity_mps2) +
                       " m/s^2 would throw the team off its path");
  }
  check_hover(root, s, ss.sim.gravity_mps2);
  try {
    const sim::Simulator sim(s, ss.sim);
    (void)sim;
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(root.file(), "sim", e.what());
  }
  if (root.has("mocap")) {
    // A section without a source would be read by nobody (a misspelt `sourc:` flew without
    // the bridge, silently).
    if (!mocap::scenario_uses_bridge(root))
      root.child("mocap").fail("source", "is required (natnet, pcap or csv)");
    mocap::parse_bridge_config(root, s.team.agents);
  }
  const px4::Px4Settings px4s = px4::load_px4_settings(root);
  out.layout = config::resolve_run_layout(root, s.team.agents, clock);
  out.px4_release = px4s.release_text;
  out.px4_mode = px4s.mode_text;
  out.px4_namespace = px4s.namespace_prefix;
  return out;
}

}  // namespace coflow::check
