#pragma once
// Each aircraft's flight controller as the simulator stands in for it, picked once from the
// run layout (run_layout.hpp):
//   the simulator's own: it publishes each onboard state (in lockstep inside the tick's sample
//     too) and takes the agents' rotor commands;
//   PX4's: PX4 stand-ins on PX4's own topics (px4_side.hpp) behind one coflow_px4_bridge per
//     aircraft; the rotors follow PX4's setpoints, the arms the agents' commands, and the team
//     waits on its stand until every vehicle is armed in OFFBOARD.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "coflow/node/context.hpp"
#include "coflow/sim/node/sim_settings.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim {

class OnboardOutput {
 public:
  virtual ~OnboardOutput() = default;
  // Discovery: the processes beside the planner that join the barrier (the agents, and their
  // bridges), whether this side's endpoints are matched, and what to say while they are not.
  virtual int processes() const = 0;
  virtual bool matched() const = 0;
  virtual std::string describe_matching() const { return {}; }
  // [tick periods] how long a wall-clock tick waits for the answers to its state (0 through
  // PX4: its setpoints stream on their own).
  virtual double answer_window(double configured) const { return configured; }
  // Tick k's onboard states, and in lockstep (the simulator's own) inside the tick's sample.
  virtual void publish(std::uint64_t k, std::int64_t run_ns, msg::Clock& tick) = 0;
  // An agent's command; the number of commands the simulator refused (0 or 1).
  virtual std::uint64_t command(int agent_id, const RotorVector& rotors, const ArmCommand& arm) = 0;
  // While tick k waits for its answers (PX4 streams its topics again), or nothing.
  virtual std::function<void()> while_waiting(std::int64_t /*run_ns*/) { return {}; }
  // Every answer of the tick is in: PX4's setpoints onto the rotors; refused commands.
  virtual std::uint64_t answered(std::int64_t /*run_ns*/) { return 0; }
  // The team waits on its stand (the dynamics do not advance), and stand_expired() says ""
  // while it may, else why the run ends after `stood_s` on it ([s] of the host's steady
  // clock: a person's time, whatever the run's clock).
  virtual bool on_stand() const { return false; }
  virtual std::string stand_expired(double /*stood_s*/) const { return {}; }
  // A team whose agents all land ends the run once it rests (not through PX4, whose failsafe
  // may hold the team in the air while the agents ask to land).
  virtual bool landing_ends_run() const { return true; }
  // Its part of sim_summary.json, after `stood_s` on the stand.
  virtual void summary(nlohmann::json& /*j*/, double /*stood_s*/) const {}
};

std::unique_ptr<OnboardOutput> make_onboard_output(node::NodeContext& ctx, Simulator& sim,
                                                   const SimSettings& settings);

}  // namespace coflow::sim
