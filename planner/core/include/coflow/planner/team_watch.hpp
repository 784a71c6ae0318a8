#pragma once
// The leader's rule for holding the team (docs/failsafe.md): until every agent has
// reported and reports nominal, at the start and whenever one is in a failsafe or silent,
// the leader holds, braking along its path; a person's HOLD holds it until GO (LAND and
// ABORT hold it for good: the agents land). An agent whose state has not come for longer
// than `silent_after_ns` is silent, and held for too (wall clock; its peers report it as
// well). Pure: the process feeds it the agents' states with their receipt times, the
// operator's commands as they arrive, and the time now.

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace coflow::planner {

// The largest team the leader watches (the scenario's maximum team size).
constexpr int kMaxTeam = 16;
// [s] Wall clock: an agent silent this long holds the team, as long as its peers wait for it
// (the default of the agents' failsafe.peer_timeout_s, whose key the planner reads too;
// tests/nodes checks that the two defaults agree).
constexpr double kDefaultAgentSilence_s = 0.1;

enum class AgentHealth : std::uint8_t { kNominal, kHold, kLanding, kFault };
enum class OperatorCommand : std::uint8_t { kGo, kHold, kLand, kAbort };

class TeamWatch {
 public:
  // `by_step`: the state of the highest step wins (lockstep, where steps are the run's
  // ticks); otherwise the last one received (wall clock, where a restarted agent counts
  // its steps from 0 again). `silent_after_ns` < 0: silence is not judged (lockstep, whose
  // inputs are waited for anyway).
  TeamWatch(int agents, bool by_step, std::int64_t silent_after_ns = -1);

  // Agent `index`'s state of tick `step`, received at `heard_ns` (the process's clock), with
  // its formation target's horizontal position. Returns false (ignored) for an index outside
  // the team.
  bool report(int index, std::int64_t step, AgentHealth health, std::int64_t heard_ns = 0,
              const Eigen::Vector2d& target_m = Eigen::Vector2d::Zero());
  void command(OperatorCommand c);

  // Hold now?
  bool must_hold(std::int64_t now_ns) const;
  // Agent `index` has been silent for longer than silent_after_ns at `now_ns`.
  bool silent(int index, std::int64_t now_ns) const;
  // Every agent has reported and none is silent.
  bool all_heard(std::int64_t now_ns) const;
  // [m; world xy] The mean of the agents' last formation targets: where the team's centroid
  // is meant to be (the formation's offsets about it sum to zero).
  Eigen::Vector2d centroid_m() const;
  bool operator_hold() const { return operator_hold_; }
  // Every agent's state of at least `step` is here (lockstep tick k waits for k-1).
  bool all_reported(std::int64_t step) const;
  int agents() const { return agents_; }
  std::int64_t newest_step(int index) const;

 private:
  int agents_;
  bool by_step_;
  std::int64_t silent_after_ns_;
  std::array<std::int64_t, kMaxTeam> step_{};
  std::array<std::int64_t, kMaxTeam> heard_ns_{};
  std::array<Eigen::Vector2d, kMaxTeam> target_m_{};
  std::array<AgentHealth, kMaxTeam> health_{};
  bool operator_hold_{false};
};

}  // namespace coflow::planner
