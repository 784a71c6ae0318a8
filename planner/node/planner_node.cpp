#include "coflow/planner/node/planner_node.hpp"

#include <algorithm>
#include <cmath>

#include "coflow/planner/factory.hpp"
#include "coflow/planner/node/adapter.hpp"
#include "coflow/planner/offline.hpp"
#include "coflow/planner/plan_command.hpp"

namespace coflow::planner {

namespace {
// Wall clock: an agent whose state has not come for this long is silent, and the team holds
// for it (as its peers do: the agents' failsafe.peer_timeout_s, whose key and default this
// shares; tests/nodes checks that they agree).
std::int64_t agent_silence_ns(const node::NodeContext& ctx) {
  if (ctx.lockstep()) return -1;
  const double s = ctx.config_root()
                       .optional_child("failsafe")
                       .optional_double("peer_timeout_s", kDefaultAgentSilence_s, 0.005, 10.0);
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

PlannerConfig planner_config(const node::NodeContext& ctx) {
  PlannerConfig cfg = planner_config_from(ctx.scenario(), load_planner_config(ctx.config_root()));
  // Online the planner steps once per control tick.
  cfg.dt_s = 1.0 / ctx.run().control_rate_hz;
  if (const char* bad = validate_config(cfg))
    throw node::BadInput(std::string("planner: ") + bad + " is out of range");
  return cfg;
}
}  // namespace

PlannerNode::PlannerNode(node::NodeContext& ctx)
    : ctx_(ctx),
      cfg_(planner_config(ctx)),
      method_(load_planner_method(ctx.config_root())),
      baselines_(load_baseline_config(ctx.config_root())),
      planner_owner_(make_planner(method_, cfg_, baselines_)),
      team_(ctx.scenario().team.agents, ctx.lockstep(), agent_silence_ns(ctx)),
      setpoint_period_ns_(
          ctx.lockstep() ? 0 : static_cast<std::int64_t>(dds::kSetpointTopic.info.period_s * 1e9)),
      obstacle_r_(ctx.participant(), dds::kObstacleTopic, &ctx.waiter()),
      agents_r_(ctx.lockstep() ? nullptr
                               : std::make_unique<dds::Reader<decltype(dds::kAgentStateTopic)>>(
                                     ctx.participant(), dds::kAgentStateTopic, &ctx.waiter())),
      poses_r_(ctx.participant(), dds::kMocapPoseTopic.of(0), nullptr),
      mission_r_(ctx.participant(), dds::kMissionTopic, &ctx.waiter()),
      setpoint_w_(ctx.participant(), dds::kSetpointTopic),
      path_w_(ctx.participant(), dds::kPathTopic),
      last_status_(planner_owner_->status()) {}

int PlannerNode::run() {
  const node::FollowStats follow = node::follow_ticks(ctx_, *this);
  node::write_text_file(ctx_.out_path("planner_summary.json"), summary(follow).dump(2));
  spdlog::info("planner done: {} after {} ticks, {} replans", to_string(planner().status()), ticks_,
               planner().replans());
  return 0;
}

void PlannerNode::take_tick(const msg::Clock& tick) {
  for (std::size_t i = 0; i < tick.team().size(); ++i) {
    const msg::TeamAnswer& a = tick.team()[i];
    if (!a.answered()) continue;
    if (!team_.report(static_cast<int>(i), static_cast<std::int64_t>(a.step()),
                      adapter::health_of(a.health()),
                      static_cast<std::int64_t>(tick.sample_time_ns()),
                      Eigen::Vector2d(a.formation_target_m().x(), a.formation_target_m().y()))) {
      ++unknown_agent_ids_;
    }
  }
}

void PlannerNode::take_inputs(std::int64_t now_ns) {
  take_obstacles(now_ns);
  take_agents(now_ns);
}

void PlannerNode::take_obstacles(std::int64_t now_ns) {
  msg::Obstacle ob;
  while (obstacle_r_.take(ob)) {
    // Distinct obstacles: on the wall clock the simulator repeats what it has sensed.
    if (ids_seen_.insert(ob.id()).second) ++obstacles_seen_;
    const scenario::Obstacle o = adapter::from_msg(ob);
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    if (ob.velocity_known()) {
      velocity = dds::to_eigen(ob.velocity_mps());
      if (!velocity.allFinite() || velocity.norm() > scenario::kMaxObstacleSpeedMps) {
        ++bad_velocities_;
        velocity.setZero();
      }
    } else {
      // Positions only: successive sightings give the velocity (kept static once known).
      SightingVelocity& track = sightings_[ob.id()];
      Eigen::Vector2d estimate;
      if (track.add(1e-9 * static_cast<double>(ob.sample_time_ns()), o.center_m) &&
          track.estimate(&estimate) && estimate.norm() > kMovingSpeedMps &&
          planner().known_obstacles() > 0 && ids_taken_.count(ob.id()) > 0) {
        if (moving_warned_.insert(ob.id()).second) {
          ++unmodelled_motion_;
          spdlog::warn(
              "obstacle {} moves at ({:.2f}, {:.2f}) m/s by its sightings; the planner "
              "took it in as static",
              ob.id(), estimate.x(), estimate.y());
        }
      }
    }
    // Where it is now: it was at center_m at sample_time_ns (never extrapolated backwards
    // nor beyond kMaxExtrapolation_s of a stale sample).
    const double age_s = std::clamp(
        1e-9 * static_cast<double>(now_ns - static_cast<std::int64_t>(ob.sample_time_ns())), 0.0,
        kMaxExtrapolation_s);
    const Eigen::Vector2d center_now = o.center_m + age_s * velocity;
    const double inflated_m = scenario::inflated_radius_m(ctx_.scenario(), o);
    const bool is_new =
        velocity.isZero(0.0)
            ? planner().add_obstacle(static_cast<int>(ob.id()), o.center_m, inflated_m)
            : planner().add_moving_obstacle(static_cast<int>(ob.id()), center_now, inflated_m,
                                            velocity);
    if (!is_new) continue;  // known already (a repeated report)
    ids_taken_.insert(ob.id());
    known_.push_back({static_cast<int>(ob.id()), center_now, inflated_m, velocity, now_ns});
    ++obstacles_new_;
    spdlog::info(
        "obstacle {} known at ({:.2f}, {:.2f}) r={:.2f} m, velocity ({:.2f}, {:.2f}) m/s; replans "
        "{}, status {}",
        ob.id(), center_now.x(), center_now.y(), o.radius_m, velocity.x(), velocity.y(),
        planner().replans(), to_string(planner().status()));
    msg::PlannedPath path;
    path.revision(++path_revision_);
    path.known_obstacles(obstacles_seen_);
    path.status(adapter::to_msg(planner().status()));
    path_w_.write(path);
  }
}

void PlannerNode::take_agents(std::int64_t now_ns) {
  msg::AgentState a;
  while (agents_r_ && agents_r_->take(a)) {
    const auto id = a.agent_id();
    if (id < 1 || !team_.report(static_cast<int>(id) - 1, static_cast<std::int64_t>(a.step()),
                                adapter::health_of(a.health()), now_ns,
                                Eigen::Vector2d(a.target_m().x(), a.target_m().y()))) {
      ++unknown_agent_ids_;
    }
  }
}

void PlannerNode::take_missions() {
  msg::Mission mission;
  while (mission_r_.take(mission)) {
    // Arming and disarming are the flight-controller bridges' business, not the plan's.
    if (mission.command() == msg::MISSION_ARM || mission.command() == msg::MISSION_DISARM) continue;
    team_.command(adapter::command_of(mission));
    spdlog::info("mission seq={} command={}: {}", mission.sequence_number(),
                 static_cast<int>(mission.command()),
                 team_.operator_hold() ? "holding" : "released by the operator");
  }
}

bool PlannerNode::inputs_complete(const node::Tick& t) const {
  // Every obstacle reported before tick k, and the agents' states of k-1: every run then
  // sees them at the same tick.
  return obstacles_seen_ >= t.obstacles_known &&
         team_.all_reported(static_cast<std::int64_t>(t.step) - 1);
}

std::string PlannerNode::missing_inputs(const node::Tick& t) const {
  std::string s =
      "obstacles " + std::to_string(obstacles_seen_) + " of " + std::to_string(t.obstacles_known);
  for (int i = 0; i < team_.agents(); ++i) {
    if (team_.newest_step(i) + 1 < static_cast<std::int64_t>(t.step)) {
      s += ", agent " + std::to_string(i + 1) + " at " + std::to_string(team_.newest_step(i));
    }
  }
  return s;
}

// The hold decision (planner/core TeamWatch), logged when it changes.
void PlannerNode::decide_hold(const node::Tick& t) {
  take_missions();
  const bool hold = team_.must_hold(t.now_ns);
  if (hold != planner().hold_requested()) {
    if (hold && ticks_ > 0) ++holds_;
    if (!hold) released_once_ = true;
    spdlog::info("team {} at t_ns={} step={}", hold ? "not flying: holding" : "flying: released",
                 t.now_ns, t.step);
    events_.push_back({{"t_ns", t.now_ns}, {"step", t.step}, {"hold", hold}});
  }
  planner().set_hold(hold);
  if (hold) move_to_team(t);
}

void PlannerNode::move_to_team(const node::Tick& t) {
  // Within a centimetre, or still braking, or some agent unheard (its place unknown): stay.
  constexpr double kTolerance_m = 0.01, kRest_mps = 0.01;
  if (!released_once_ || last_speed_mps_ > kRest_mps || !team_.all_heard(t.now_ns)) return;
  const Eigen::Vector2d team_m = team_.centroid_m();
  const double off_m = (team_m - last_position_m_).norm();
  if (!(off_m > kTolerance_m) || !team_m.allFinite()) return;
  PlannerConfig c = cfg_;
  c.start_m = team_m;
  replans_before_ += planner().replans();
  changes_before_ += planner().streamline_changes();
  planner_owner_ = make_planner(method_, c, baselines_);
  for (const KnownObstacle& o : known_) {
    if (o.velocity_mps.isZero(0.0)) {
      planner().add_obstacle(o.id, o.center_m, o.inflated_radius_m);
    } else {
      const double age_s = 1e-9 * static_cast<double>(t.now_ns - o.t_ns);
      planner().add_moving_obstacle(o.id, o.center_m + age_s * o.velocity_mps, o.inflated_radius_m,
                                    o.velocity_mps);
    }
  }
  planner().set_hold(true);
  ++restarts_;
  spdlog::warn(
      "planner: the team stopped {:.3f} m from the leader's hold ({:.3f}, {:.3f}); planning again "
      "from ({:.3f}, {:.3f}) t_ns={} step={}",
      off_m, last_position_m_.x(), last_position_m_.y(), team_m.x(), team_m.y(), t.now_ns, t.step);
  events_.push_back({{"t_ns", t.now_ns}, {"step", t.step}, {"moved_to_team_m", off_m}});
}

bool PlannerNode::answer(const node::Tick& t) {
  decide_hold(t);
  const std::int64_t t0 = runtime::WallClock().now_ns();
  const Setpoint sp = planner().step(cfg_.dt_s);
  last_position_m_ = sp.position_m;
  last_speed_mps_ = sp.velocity_mps.norm();
  busy_max_s_ =
      std::max(busy_max_s_, 1e-9 * static_cast<double>(runtime::WallClock().now_ns() - t0));
  if (sp.velocity_mps.norm() >= cfg_.kappa_min_speed_mps)
    max_kappa_ = std::max(max_kappa_, std::fabs(sp.kappa_per_m));
  max_speed_ = std::max(max_speed_, sp.velocity_mps.norm());
  if (planner().status() != last_status_) {
    spdlog::info("planner {} -> {} at t_ns={}", to_string(last_status_),
                 to_string(planner().status()), t.now_ns);
    last_status_ = planner().status();
  }
  take_payload_poses(sp);
  // Lockstep: every tick's (the agents answer tick k from exactly its setpoint). Wall clock:
  // at the topic's period (a tick within a quarter period early counts), the agents carry
  // it to their cycle by its age; it crosses the air to every agent.
  if (t.now_ns - setpoint_sent_ns_ >= setpoint_period_ns_ - setpoint_period_ns_ / 4 ||
      ticks_ == 0 || planner().status() != sent_status_) {
    setpoint_w_.write(adapter::to_msg(sp, planner().desired_position_m(),
                                      ctx_.scenario().altitude_m, t.step,
                                      static_cast<std::uint64_t>(t.now_ns)));
    setpoint_sent_ns_ = t.now_ns;
    sent_status_ = planner().status();
  }
  ++ticks_;
  return true;
}

void PlannerNode::take_payload_poses(const Setpoint& sp) {
  msg::MocapPose pose;
  while (poses_r_.take(pose)) {
    if (pose.body_id() != 0 || !pose.valid()) continue;
    ++payload_poses_;
    payload_lag_max_m_ =
        std::max(payload_lag_max_m_, (adapter::position_xy(pose) - sp.position_m).norm());
  }
}

nlohmann::json PlannerNode::summary(const node::FollowStats& follow) const {
  nlohmann::json j;
  follow.to_json(j);
  j["method"] = planner().name();
  j["status"] = to_string(planner().status());
  j["failure"] = to_string(planner().failure());
  j["replans"] = replans_before_ + planner().replans();
  j["streamline_changes"] = changes_before_ + planner().streamline_changes();
  j["moved_to_team"] = restarts_;
  j["max_kappa"] = max_kappa_;
  j["max_setpoint_speed_mps"] = max_speed_;
  j["obstacles_received"] = obstacles_seen_;
  j["obstacles_new"] = obstacles_new_;
  j["obstacle_velocities_dropped"] = bad_velocities_;
  j["obstacles_moving_unmodelled"] = unmodelled_motion_;
  j["step_busy_max_s"] = busy_max_s_;
  j["team_holds"] = holds_;
  j["payload_poses"] = payload_poses_;
  j["payload_to_setpoint_max_m"] = payload_lag_max_m_;
  j["hold_events"] = events_;
  j["dropped_unknown_agent_ids"] = unknown_agent_ids_;
  // The agents' states are the leader's per-tick input; a missed deadline is one late.
  j["deadline_misses"] = agents_r_ ? agents_r_->stats().deadline_missed.load() : 0;
  j["dropped_invalid"] = obstacle_r_.stats().dropped_invalid.load() +
                         (agents_r_ ? agents_r_->stats().dropped_invalid.load() : 0) +
                         mission_r_.stats().dropped_invalid.load() +
                         poses_r_.stats().dropped_invalid.load();
  return j;
}

}  // namespace coflow::planner
