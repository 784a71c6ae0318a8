#include "coflow/planner/decided_planner.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace coflow::planner {

bool Decision::operator==(const Decision& o) const {
  return sequence == o.sequence && plan_tick == o.plan_tick && kind == o.kind && epoch == o.epoch &&
         obstacle_id == o.obstacle_id && point_m == o.point_m && radius_m == o.radius_m &&
         velocity_mps == o.velocity_mps;
}

DecidedPlanner::DecidedPlanner(PlanFactory make, const Eigen::Vector2d& start_m)
    : make_(std::move(make)), plan_(make_(start_m)) {}

DecidedPlanner::DecidedPlanner(const DecidedPlanner& o, std::unique_ptr<CentroidPlanner> plan)
    : make_(o.make_),
      plan_(std::move(plan)),
      known_(o.known_),
      log_(o.log_),
      last_(o.last_),
      tick_(o.tick_),
      t_s_(o.t_s_),
      replans_before_(o.replans_before_),
      changes_before_(o.changes_before_),
      restarts_(o.restarts_) {}

std::optional<DecidedPlanner> DecidedPlanner::copy() const {
  std::unique_ptr<CentroidPlanner> p = plan_->clone();
  if (!p) return std::nullopt;
  return DecidedPlanner(*this, std::move(p));
}

bool DecidedPlanner::apply(Decision d) {
  switch (d.kind) {
    case DecisionKind::kObstacle: {
      const bool added =
          d.velocity_mps.isZero(0.0)
              ? plan_->add_obstacle(d.obstacle_id, d.point_m, d.radius_m)
              : plan_->add_moving_obstacle(d.obstacle_id, d.point_m, d.radius_m, d.velocity_mps);
      if (!added) return false;
      known_.push_back({d.obstacle_id, d.point_m, d.radius_m, d.velocity_mps, t_s_});
      break;
    }
    case DecisionKind::kHold:
    case DecisionKind::kRelease: {
      const bool hold = d.kind == DecisionKind::kHold;
      if (plan_->hold_requested() == hold) return false;
      plan_->set_hold(hold);
      break;
    }
    case DecisionKind::kRestart:
      // As the leader does when the team stopped elsewhere than its plan (planner_node.cpp):
      // a new plan from there, every known obstacle in it, holding until released.
      replans_before_ += plan_->replans();
      changes_before_ += plan_->streamline_changes();
      plan_ = make_(d.point_m);
      for (const Known& k : known_) {
        if (k.velocity_mps.isZero(0.0)) {
          plan_->add_obstacle(k.id, k.center_m, k.inflated_radius_m);
        } else {  // where it has moved to since
          plan_->add_moving_obstacle(k.id, k.center_m + (t_s_ - k.t_s) * k.velocity_mps,
                                     k.inflated_radius_m, k.velocity_mps);
        }
      }
      plan_->set_hold(true);
      ++restarts_;
      break;
    case DecisionKind::kTakeover:
      break;
  }
  d.sequence = static_cast<std::uint32_t>(log_.size());
  d.plan_tick = tick_;
  log_.push_back(d);
  return true;
}

Setpoint DecidedPlanner::step(double dt_s) {
  last_ = plan_->step(dt_s);
  ++tick_;
  if (std::isfinite(dt_s) && dt_s > 0.0) t_s_ += dt_s;
  return *last_;
}

Follower::Follower(PlanFactory make, const Eigen::Vector2d& start_m, double dt_s)
    : plan_(std::move(make), start_m), dt_s_(dt_s) {}

bool Follower::take(const Decision& d) {
  if (d.sequence < next_sequence_)
    return plan_.log()[d.sequence].kind == d.kind &&
           plan_.log()[d.sequence].plan_tick == d.plan_tick;
  const auto [it, fresh] = pending_.emplace(d.sequence, d);
  return fresh || it->second == d;
}

bool Follower::apply_due() {
  const auto it = pending_.find(next_sequence_);
  if (it == pending_.end() || it->second.plan_tick != plan_.tick()) return false;
  const Decision d = it->second;
  pending_.erase(it);
  if (d.kind == DecisionKind::kTakeover) epoch_ = d.epoch;
  plan_.apply(d);
  ++next_sequence_;
  return true;
}

void Follower::confirmed(std::uint64_t plan_tick, std::uint32_t decisions) {
  started_ = true;
  while (plan_.tick() <= plan_tick) {
    while (apply_due()) {
    }
    // A decision the leader had applied by then, not here yet: its tick is unknown, so no
    // step may pass it. It comes (the topic is reliable), and a later setpoint confirms.
    if (next_sequence_ < decisions && pending_.count(next_sequence_) == 0) {
      if (!waiting_) ++waits_;
      waiting_ = true;
      return;
    }
    waiting_ = false;
    plan_.step(dt_s_);
  }
}

std::optional<Setpoint> Follower::forecast(std::uint64_t plan_tick) const {
  if (!started_) return std::nullopt;
  if (plan_tick < plan_.tick()) return plan_.last();
  std::optional<DecidedPlanner> ahead = plan_.copy();
  if (!ahead) return std::nullopt;
  const std::uint64_t until = std::min(plan_tick, plan_.tick() + kMaxAhead);
  // The leader's decisions already here are applied at their ticks, as it did: a decision
  // whose confirming setpoint was lost (the obstacle taken in) must not be forecast without.
  std::uint32_t next = next_sequence_;
  Setpoint sp{};
  while (ahead->tick() <= until) {
    for (auto it = pending_.find(next);
         it != pending_.end() && it->second.plan_tick == ahead->tick(); it = pending_.find(++next))
      ahead->apply(it->second);
    sp = ahead->step(dt_s_);
  }
  return sp;
}

DecidedPlanner Follower::take_over(std::uint64_t plan_tick) {
  // The leader's decisions here in order are its plan's, whether confirmed or not.
  while (plan_.tick() < plan_tick) {
    while (apply_due()) {
    }
    plan_.step(dt_s_);
  }
  while (apply_due()) {
  }
  pending_.clear();
  return std::move(plan_);
}

void LeaderClock::heard(std::uint64_t plan_tick, std::uint64_t stamp_ns, std::int64_t heard_ns) {
  const std::int64_t offset_ns = heard_ns - static_cast<std::int64_t>(stamp_ns);
  if (in_block_ == 0 || offset_ns < current_min_ns_) current_min_ns_ = offset_ns;
  if (++in_block_ == kBlock) {
    previous_min_ns_ = current_min_ns_;
    have_previous_ = true;
    in_block_ = 0;
  }
  if (!known_ || plan_tick >= newest_) {
    newest_ = plan_tick;
    newest_stamp_ns_ = stamp_ns;
  }
  known_ = true;
}

std::int64_t LeaderClock::offset_ns() const {
  if (!have_previous_) return current_min_ns_;
  return in_block_ == 0 ? previous_min_ns_ : std::min(previous_min_ns_, current_min_ns_);
}

std::int64_t LeaderClock::time_of(std::uint64_t plan_tick) const {
  const std::int64_t newest_ns = static_cast<std::int64_t>(newest_stamp_ns_) + offset_ns();
  return newest_ns +
         (static_cast<std::int64_t>(plan_tick) - static_cast<std::int64_t>(newest_)) * dt_ns_;
}

std::uint64_t LeaderClock::tick_at(std::int64_t now_ns) const {
  const std::int64_t since_ns = now_ns - time_of(newest_);
  return since_ns <= 0 ? newest_ : newest_ + static_cast<std::uint64_t>(since_ns / dt_ns_);
}

}  // namespace coflow::planner
