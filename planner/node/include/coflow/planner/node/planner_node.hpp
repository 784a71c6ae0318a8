#pragma once
// coflow_planner: the leader. Obstacles in (as sensed), one centroid setpoint out per
// tick, driven by the tick protocol (coflow/node/ticks.hpp). The agents' states say
// whether the team is flying (planner/core TeamWatch): until every agent reports nominal
// the leader holds, braking along its path. Lockstep: tick k waits for the obstacles the
// simulator reported before it; the agents' answers to k-1 come in the tick's sample.
//
// Hot standby (a run layout with two planners, docs/failsafe.md "A second planner"): each
// leads or follows. The leader decides from its inputs and writes its decisions; the follower
// applies them to a copy of the plan (DecidedPlanner, Follower), writes a forecast of the
// leader's plan only while the leader is silent, and takes over once the leader has been
// silent for `planner.standby.takeover_s` (wall) or its writer lost liveliness (lockstep).
// The setpoint topic is exclusive: the agents take the strongest live writer's samples, and
// a leader's strength grows with its epoch, so that a returning leader of an older epoch
// never takes the team back; it sees the newer one and follows.
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/ticks.hpp"
#include "coflow/planner/centroid_planner.hpp"
#include "coflow/planner/decided_planner.hpp"
#include "coflow/planner/factory.hpp"
#include "coflow/planner/sighting_velocity.hpp"
#include "coflow/planner/team_watch.hpp"

namespace coflow::planner {

class PlannerNode final : public node::TickSteps {
 public:
  explicit PlannerNode(node::NodeContext& ctx);
  int run();

  void take_tick(const msg::Clock& tick) override;
  void take_inputs(std::int64_t now_ns) override;
  bool inputs_complete(const node::Tick& t) const override;
  std::string missing_inputs(const node::Tick& t) const override;
  bool answer(const node::Tick& t) override;
  void keep_alive() override { setpoint_w_.assert_liveliness(); }

 private:
  bool lead(const node::Tick& t);
  // Wall clock: how many plan ticks this cycle steps (lockstep: one).
  std::uint64_t ticks_due(const node::Tick& t);
  bool follow(const node::Tick& t);
  void take_over(const node::Tick& t, const char* why, bool fresh = false);
  void demote(std::uint32_t epoch);
  void take_peer(std::int64_t now_ns);
  bool leader_gone() const;
  void apply_sensed(std::int64_t now_ns);
  void publish_decisions();
  void kill_if_due();
  void write_setpoint(const Setpoint& sp, const node::Tick& t, bool leading,
                      std::uint64_t plan_tick, std::int64_t stamp_ns);
  void take_obstacles(std::int64_t now_ns);
  void take_agents(std::int64_t now_ns);
  void take_agent(const msg::AgentState& a, std::int64_t now_ns);
  void take_missions();
  void take_payload_poses(const Setpoint& sp);
  void decide_hold(const node::Tick& t);
  // While the team holds at rest, the leader's setpoint goes where the team stopped: each
  // agent brakes to rest on its own in a hold (agent/core failsafe.hpp), along another
  // profile than the leader's braking on its path, and resumes only from a setpoint where it
  // stopped. A new plan from there (the known obstacles kept).
  void move_to_team(const node::Tick& t);
  // The plan in force: our own when leading, else the copy of the leader's.
  const DecidedPlanner& plan() const { return own_ ? *own_ : follower_->plan(); }
  const CentroidPlanner& planner() const { return plan().plan(); }
  nlohmann::json summary(const node::FollowStats& follow) const;

  node::NodeContext& ctx_;
  const PlannerConfig cfg_;
  // The paper's method or a baseline (`planner: {method: ...}`, planner/baselines); a new
  // one when the leader moves to where the team stopped.
  const Method method_;
  const BaselineConfig baselines_;
  const PlanFactory make_;
  // 0 the primary, 1 the standby (--standby); with_peer_: the layout has both.
  const int planner_id_;
  const bool with_peer_;
  // Wall clock, the primary with a peer: until it knows whether another planner leads.
  bool primary_deciding_;
  std::int64_t peer_matched_ns_{-1};  // when the peer's setpoint writer matched
  static constexpr std::int64_t kPeerSettle_ns = 100'000'000;  // its samples come by then
  // Wall clock with a standby: the setpoint's step is the plan tick (write_setpoint), and the
  // leader's tick is estimated by its clock (take_over).
  const bool step_is_plan_tick_;
  std::optional<DecidedPlanner> own_;  // leading
  // Wall clock, leading: when plan tick 0 began (our clock). Tick k is due at origin + k dt, and
  // a cycle steps the plan through every tick due by now (a late cycle catches up, at most
  // kMaxCatchUpTicks at once): the plan keeps the wall's time, and each setpoint is stamped with
  // its tick's time, so that a late cycle is no jump of the agents' reference.
  std::int64_t plan_origin_ns_{-1};
  static constexpr std::uint64_t kMaxCatchUpTicks = 20;  // 0.1 s at 200 Hz: the hold's time-out
  std::uint64_t catch_up_steps_{0}, late_shifts_{0};
  std::optional<Follower> follower_;  // following
  std::uint32_t epoch_{0};
  std::size_t decisions_sent_{0};
  struct KnownObstacle {
    int id;
    Eigen::Vector2d center_m;  // at t_ns
    double inflated_radius_m;
    Eigen::Vector2d velocity_mps;
    std::int64_t t_ns;
  };
  std::vector<KnownObstacle> sensed_;  // every obstacle sensed, in arrival order
  // Sources that give positions only: successive sightings of each, for its velocity.
  std::map<std::uint32_t, SightingVelocity> sightings_;
  std::set<std::uint32_t> moving_warned_;
  static constexpr double kMovingSpeedMps = 0.05;     // [m/s] slower is static
  static constexpr double kMaxExtrapolation_s = 5.0;  // [s] of a sample's age
  // Reported velocities that were not finite or over scenario::kMaxObstacleSpeedMps: the
  // obstacle is taken as static. Positions-only obstacles seen moving after they were
  // taken in (the planner keeps them static: docs/planner.md, "Moving obstacles").
  std::uint64_t bad_velocities_{0}, unmodelled_motion_{0};
  bool released_once_{false};  // the team has flown (before that, holding is waiting)
  Eigen::Vector2d last_position_m_{Eigen::Vector2d::Zero()};  // the last setpoint's
  double last_speed_mps_{0.0};
  TeamWatch team_;
  // Wall clock: setpoints go out at the topic's period, not every control tick (0: every).
  const std::int64_t setpoint_period_ns_;
  std::int64_t setpoint_sent_ns_{0};
  Status sent_status_{};

  dds::Reader<decltype(dds::kObstacleTopic)> obstacle_r_;
  // Wall clock only: in lockstep the tick's sample carries every agent's answer to k-1.
  // One per agent (its own topic: docs/security.md).
  std::vector<std::unique_ptr<dds::Reader<const decltype(dds::kAgentStateTopic)>>> agents_r_;
  // The payload's pose (body 0), when motion capture tracks it: how far it lags the path.
  dds::Reader<decltype(dds::kMocapPoseTopic)> poses_r_;
  dds::Reader<decltype(dds::kMissionTopic)> mission_r_;
  dds::Writer<decltype(dds::kSetpointTopic)> setpoint_w_;
  dds::Writer<decltype(dds::kPathTopic)> path_w_;
  // With a peer planner: the owner's setpoints (the exclusive topic shows the leader's), and
  // both planners' decisions.
  std::unique_ptr<dds::Reader<decltype(dds::kSetpointTopic)>> leader_r_;
  std::unique_ptr<dds::Reader<decltype(dds::kDecisionTopic)>> decisions_r_;
  std::unique_ptr<dds::Writer<decltype(dds::kDecisionTopic)>> decisions_w_;
  std::vector<Decision> peer_log_;  // the peer's decisions, by sequence
  LeaderClock leader_clock_;
  bool leader_heard_{false};
  std::int64_t leader_heard_ns_{0}, started_ns_{-1};
  std::uint64_t leader_step_{0};  // the newest confirmed leader setpoint's step (lockstep)
  std::uint64_t drops_at_leader_sample_{0};
  std::uint32_t leader_epoch_{0};
  // [ns] wall: forecasts after this much leader silence, the takeover after this much (and
  // after join_ns_ without ever hearing a leader); lockstep: -1, liveliness decides.
  const std::int64_t forecast_after_ns_, takeover_after_ns_, join_ns_;
  const std::uint64_t kill_after_ticks_;  // tests: SIGKILL (0: never), kill_if_due()
  std::uint64_t takeovers_{0}, demotions_{0}, forecasts_{0}, peer_log_conflicts_{0};
  nlohmann::json leadership_ = nlohmann::json::array();

  std::uint32_t obstacles_seen_{0}, obstacles_new_{0}, path_revision_{0};
  std::set<std::uint32_t> ids_seen_;
  std::uint64_t ticks_{0}, holds_{0}, payload_poses_{0}, unknown_agent_ids_{0};
  double max_kappa_{0.0}, max_speed_{0.0}, busy_max_s_{0.0}, payload_lag_max_m_{0.0};
  Status last_status_;
  nlohmann::json events_ = nlohmann::json::array();
};

}  // namespace coflow::planner
