#pragma once
// Hot standby (docs/failsafe.md, "A second planner"): the plan as a log of decisions and a
// count of steps. Everything the leader decides from its inputs as they come (an obstacle
// taken in, a hold, a release, a new plan from where the team stopped) is one Decision, timed
// by the plan's own tick; the steps between them are deterministic. A standby that applies
// the leader's decisions at the same ticks computes the leader's setpoints bit for bit
// (tests/planner/decided_planner_test.cpp), so that when it takes over, the agents' setpoint
// goes on as if nothing happened.
//
//   DecidedPlanner  the plan: decisions applied at the current tick, then a step;
//   Follower        a standby's copy of the leader's plan, advanced to what the leader's
//                   setpoints confirm, and stepped ahead (a forecast without new decisions)
//                   to the instant it publishes for.
// Pure: no DDS, no clock (ticks and counts come from the caller).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "coflow/planner/centroid_planner.hpp"

namespace coflow::planner {

enum class DecisionKind : std::uint8_t {
  kObstacle = 0,  // obstacle_id, point_m (centre now), radius_m (inflated), velocity_mps
  kHold = 1,
  kRelease = 2,
  kRestart = 3,   // a new plan from point_m, the known obstacles kept, holding
  kTakeover = 4,  // the writer leads from here (no change to the plan)
};

struct Decision {
  std::uint32_t sequence{0};   // 0, 1, 2, ... in its planner's log
  std::uint64_t plan_tick{0};  // applied before the step of this tick
  DecisionKind kind{DecisionKind::kHold};
  std::uint32_t epoch{0};  // the writer's leadership epoch
  int obstacle_id{-1};
  Eigen::Vector2d point_m{Eigen::Vector2d::Zero()};
  double radius_m{0.0};
  Eigen::Vector2d velocity_mps{Eigen::Vector2d::Zero()};  // an obstacle's; zero: static
  bool operator==(const Decision& o) const;
};

// A new plan from a start point (the scenario's, or where the team stopped).
using PlanFactory = std::function<std::unique_ptr<CentroidPlanner>(const Eigen::Vector2d& start_m)>;

class DecidedPlanner {
 public:
  DecidedPlanner(PlanFactory make, const Eigen::Vector2d& start_m);
  // A copy (for a forecast); nullopt when the method's state cannot be copied
  // (CentroidPlanner::clone).
  std::optional<DecidedPlanner> copy() const;
  DecidedPlanner(DecidedPlanner&&) = default;
  DecidedPlanner& operator=(DecidedPlanner&&) = default;

  // Applies `d` now, before this tick's step (its plan_tick is not checked: the caller times
  // it). An obstacle already known or a hold already in force changes nothing and is not
  // logged; false then. Logged ones get the next sequence number.
  bool apply(Decision d);
  // One plan tick: the setpoint at its start (CentroidPlanner::step).
  Setpoint step(double dt_s);

  std::uint64_t tick() const { return tick_; }  // steps taken
  // Applied decisions, in order (what a standby needs to follow this plan).
  const std::vector<Decision>& log() const { return log_; }
  const CentroidPlanner& plan() const { return *plan_; }
  CentroidPlanner& plan() { return *plan_; }
  const std::optional<Setpoint>& last() const { return last_; }
  // Counters of the plans before the last restart (the summary's totals).
  int replans_before() const { return replans_before_; }
  int changes_before() const { return changes_before_; }
  int restarts() const { return restarts_; }

 private:
  struct Known {
    int id;
    Eigen::Vector2d center_m;  // as of t_s
    double inflated_radius_m;
    Eigen::Vector2d velocity_mps;
    double t_s;  // the plan's time when it was taken in
  };
  DecidedPlanner(const DecidedPlanner& o, std::unique_ptr<CentroidPlanner> plan);
  PlanFactory make_;
  std::unique_ptr<CentroidPlanner> plan_;
  std::vector<Known> known_;
  std::vector<Decision> log_;
  std::optional<Setpoint> last_;
  std::uint64_t tick_{0};
  double t_s_{0.0};  // the plan's time: the steps' dt summed
  int replans_before_{0}, changes_before_{0}, restarts_{0};
};

// A standby's copy of the leader's plan. The leader's decisions arrive on one reliable topic
// and its setpoints on another, best effort, in no guaranteed order between them: the copy
// advances only through ticks whose decisions it has all.
class Follower {
 public:
  Follower(PlanFactory make, const Eigen::Vector2d& start_m, double dt_s);

  // One of the leader's decisions (repeats ignored). False when it contradicts one already
  // taken under its sequence number (another log: the caller starts a new Follower).
  bool take(const Decision& d);
  // The leader's setpoint of `plan_tick` says it had applied `decisions` of them by then:
  // the copy advances through that tick, if every one of those decisions is here.
  void confirmed(std::uint64_t plan_tick, std::uint32_t decisions);
  // The leader's plan as of `plan_tick` (at least the confirmed one): the copy stepped ahead
  // on a copy of itself with the decisions here applied at their ticks, at most kMaxAhead. nullopt
  // before the first confirmation or when the method's state cannot be copied.
  std::optional<Setpoint> forecast(std::uint64_t plan_tick) const;
  // Takeover: the copy stepped to `plan_tick` (its next step is that tick's) becomes the
  // caller's own plan, its log the leader's so far.
  DecidedPlanner take_over(std::uint64_t plan_tick);

  std::uint64_t confirmed_tick() const { return plan_.tick(); }  // steps the copy took
  const DecidedPlanner& plan() const { return plan_; }
  bool started() const { return started_; }
  std::uint32_t applied() const { return static_cast<std::uint32_t>(plan_.log().size()); }
  std::uint32_t pending() const { return static_cast<std::uint32_t>(pending_.size()); }
  std::uint32_t epoch() const { return epoch_; }
  // Decisions that waited for their number: those that came after the setpoint confirming
  // their tick (counted once each).
  std::uint64_t waits() const { return waits_; }

  static constexpr std::uint64_t kMaxAhead = 100;  // ticks: 0.5 s at 200 Hz

 private:
  bool apply_due();  // the next pending decision, if due at the copy's tick
  DecidedPlanner plan_;
  double dt_s_;
  std::map<std::uint32_t, Decision> pending_;  // by sequence number
  std::uint32_t next_sequence_{0};
  std::uint32_t epoch_{0};
  bool started_{false};
  bool waiting_{false};
  std::uint64_t waits_{0};
};

// The leader's plan tick as of an instant of ours. Each setpoint carries its tick and the
// leader's stamp; (receipt - stamp) is the two clocks' offset plus that delivery's latency, and
// its minimum lately (as the agents' ArrivalClock keeps it) says when the newest setpoint would
// have come had it been delivered fastest. From there the leader's ticks run one dt apart. Only
// the difference of our receipts and its stamps is used, never one clock for the other; a
// leader that fell a tick behind (a late cycle) is seen in its stamps, not guessed.
class LeaderClock {
 public:
  explicit LeaderClock(std::int64_t dt_ns) : dt_ns_(dt_ns) {}
  void heard(std::uint64_t plan_tick, std::uint64_t stamp_ns, std::int64_t heard_ns);
  bool known() const { return known_; }
  // The tick the leader is at now (at least the newest heard), and when (our clock) that
  // tick began.
  std::uint64_t tick_at(std::int64_t now_ns) const;
  std::int64_t time_of(std::uint64_t plan_tick) const;

  static constexpr int kBlock = 200;  // samples: a new minimum every 1-2 s at 200 Hz

 private:
  std::int64_t offset_ns() const;
  std::int64_t dt_ns_;
  std::int64_t current_min_ns_{0}, previous_min_ns_{0};
  int in_block_{0};
  bool have_previous_{false}, known_{false};
  std::uint64_t newest_{0}, newest_stamp_ns_{0};
};

}  // namespace coflow::planner
