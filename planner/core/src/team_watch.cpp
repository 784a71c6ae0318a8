#include "coflow/planner/team_watch.hpp"

#include <algorithm>

namespace coflow::planner {

TeamWatch::TeamWatch(int agents, bool by_step, std::int64_t silent_after_ns)
    : agents_(std::clamp(agents, 0, kMaxTeam)),
      by_step_(by_step),
      silent_after_ns_(silent_after_ns) {
  step_.fill(-1);
  heard_ns_.fill(0);
  target_m_.fill(Eigen::Vector2d::Zero());
  health_.fill(AgentHealth::kNominal);
}

bool TeamWatch::report(int index, std::int64_t step, AgentHealth health, std::int64_t heard_ns,
                       const Eigen::Vector2d& target_m) {
  if (index < 0 || index >= agents_) return false;
  const auto i = static_cast<std::size_t>(index);
  if (step >= step_[i] || !by_step_) {
    step_[i] = step;
    health_[i] = health;
    heard_ns_[i] = heard_ns;
    target_m_[i] = target_m;
  }
  return true;
}

bool TeamWatch::all_heard(std::int64_t now_ns) const {
  for (int i = 0; i < agents_; ++i) {
    if (step_[static_cast<std::size_t>(i)] < 0 || silent(i, now_ns)) return false;
  }
  return agents_ > 0;
}

Eigen::Vector2d TeamWatch::centroid_m() const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < agents_; ++i) sum += target_m_[static_cast<std::size_t>(i)];
  return agents_ > 0 ? Eigen::Vector2d(sum / agents_) : sum;
}

bool TeamWatch::silent(int index, std::int64_t now_ns) const {
  if (index < 0 || index >= agents_ || silent_after_ns_ < 0) return false;
  const auto i = static_cast<std::size_t>(index);
  return step_[i] >= 0 && now_ns - heard_ns_[i] > silent_after_ns_;
}

void TeamWatch::command(OperatorCommand c) { operator_hold_ = c != OperatorCommand::kGo; }

bool TeamWatch::must_hold(std::int64_t now_ns) const {
  if (operator_hold_) return true;
  for (int i = 0; i < agents_; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    if (step_[idx] < 0 || health_[idx] != AgentHealth::kNominal || silent(i, now_ns)) return true;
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
