#include "coflow/planner/team_watch.hpp"

#include <algorithm>

namespace coflow::planner {

TeamWatch::TeamWatch(int agents, bool by_step)
    : agents_(std::clamp(agents, 0, kMaxTeam)), by_step_(by_step) {
  step_.fill(-1);
  health_.fill(AgentHealth::kNominal);
}

bool TeamWatch::report(int index, std::int64_t step, AgentHealth health) {
  if (index < 0 || index >= agents_) return false;
  const auto i = static_cast<std::size_t>(index);
  if (step >= step_[i] || !by_step_) {
    step_[i] = step;
    health_[i] = health;
  }
  return true;
}

void TeamWatch::command(OperatorCommand c) { operator_hold_ = c != OperatorCommand::kGo; }

bool TeamWatch::must_hold(int alive_writers) const {
  if (operator_hold_) return true;
  // An agent gone silent is told by its state writer's liveliness, not by a time-out of
  // our own; its peers report it too, and hold.
  if (alive_writers >= 0 && alive_writers < agents_) return true;
  for (int i = 0; i < agents_; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    if (step_[idx] < 0 || health_[idx] != AgentHealth::kNominal) return true;
  }
  return false;
}

bool TeamWatch::all_reported(std::int64_t step) const {
  for (int i = 0; i < agents_; ++i) {
    if (step_[static_cast<std::size_t>(i)] < step) return false;
  }
  return true;
}

std::int64_t TeamWatch::newest_step(int index) const {
  return index < 0 || index >= agents_ ? -1 : step_[static_cast<std::size_t>(index)];
}

}  // namespace coflow::planner
