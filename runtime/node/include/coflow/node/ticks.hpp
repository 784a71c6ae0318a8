#pragma once
// The tick protocol of every tick-driven coflow process, written once.
//
// A process (the agent, the planner, the lockstep test node) supplies small named steps;
// follow_ticks() runs them under the clock the run chose:
//   lockstep  ticks come from the simulator's clock topic; tick k is answered once, from
//             exactly the inputs of tick k (the process says when they are all here);
//   wall      the process's own loop at the control rate on CLOCK_MONOTONIC; a step may
//             ask to act at once (a fresh motion-capture pose), and the period then runs
//             from there.
// One timeout policy: a lockstep tick whose inputs are still incomplete after
// run.lockstep_timeout_s is logged with what is missing, counted, and answered with what
// is there; the simulator, which owns time, decides whether the run goes on. The inputs
// themselves are delivered durably (the lockstep QoS classes are transient local, see
// runtime/dds/src/qos.cpp), so no step ever resends or repeats a sample.
// While it waits, the driver keeps the process's manual-liveliness writers alive, so that
// a waiting process is never mistaken for a dead one, and a dead one is (tick_source.hpp).

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "coflow/msg/clock.h"
#include "coflow/node/context.hpp"

namespace coflow::node {

struct Tick {
  std::uint64_t step{0};             // k
  std::int64_t now_ns{0};            // [ns] the run's clock: sim time (lockstep) or CLOCK_MONOTONIC
  double dt_s{0.0};                  // [s] lockstep: to the next tick; wall: since the last answer
  std::uint32_t obstacles_known{0};  // lockstep: obstacles the simulator reported before tick k
};

class TickSteps {
 public:
  virtual ~TickSteps() = default;
  // Lockstep: the tick's own sample, once, before its inputs are taken. It carries the
  // team's part of tick k's inputs (each agent's answer to k-1, the onboard states of k:
  // idl/clock.idl), so that no process waits for one sample per agent.
  virtual void take_tick(const msg::Clock& /*tick*/) {}
  // Drains the readers; `now_ns` stamps what arrived (the run's clock).
  virtual void take_inputs(std::int64_t now_ns) = 0;
  // Lockstep: every input of tick k is here.
  virtual bool inputs_complete(const Tick& tick) const = 0;
  // What is still missing for tick k, for the timeout's log line.
  virtual std::string missing_inputs(const Tick& tick) const = 0;
  // Computes and publishes the answer to tick k; false when there is nothing to answer
  // from yet (no setpoint, say): the tick is then not counted as answered.
  virtual bool answer(const Tick& tick) = 0;
  // Wall clock: act now rather than at the next period (a fresh pose arrived).
  virtual bool due_early() { return false; }
  // Asserts the liveliness of the process's manual-liveliness writers (while waiting).
  virtual void keep_alive() {}
};

// What follow_ticks() saw, for the process's summary.
struct FollowStats {
  std::uint64_t answered{0};        // ticks answered
  std::uint64_t input_timeouts{0};  // lockstep ticks answered with incomplete inputs
  std::uint64_t early_cycles{0};    // wall: cycles started by due_early()
  std::uint64_t timer_cycles{0};    // wall: cycles started by the period
  std::uint64_t overruns{0};        // wall: timer cycles that started a whole period late
  std::string end{"stopped"};       // "finished" (the clock said so), "stopped", "clock lost"
  void to_json(nlohmann::json& j) const;
};

// Runs `steps` until the run's clock says finished, a stop is requested, or (lockstep)
// the simulator's clock writer is gone.
FollowStats follow_ticks(NodeContext& ctx, TickSteps& steps);

}  // namespace coflow::node
