#pragma once
// What the simulator reports of how its ticks went, picked once from the run layout
// (run_layout.hpp):
//   WallTickReport (wall clock): ticks.csv (docs/sim.md, "ticks.csv"): each tick's time, how
//     late it started, how long it waited for the answers, and for each agent how many ticks
//     old the state was that its command in force answers (0: this tick's; more: a stalled
//     agent's rotors fly an old one; -1: none yet); and in sim_summary.json when time started
//     and how the answer windows closed.
//   NoTickReport (lockstep): nothing (every tick is exact: it waits for every answer).
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/node/context.hpp"
#include "coflow/node/tick_source.hpp"

namespace coflow::sim {

class TickReport {
 public:
  virtual ~TickReport() = default;
  // Tick k's answers are in, at sim time `t_s`.
  virtual void row(std::uint64_t k, double t_s) = 0;
  virtual void flush() {}
  // Its part of sim_summary.json.
  virtual void summary(nlohmann::json& /*j*/) const {}
};

// ticks.csv only where the run writes truth.csv (an --out directory).
std::unique_ptr<TickReport> make_tick_report(const node::NodeContext& ctx,
                                             const node::TickSource& source, int agents);

}  // namespace coflow::sim
