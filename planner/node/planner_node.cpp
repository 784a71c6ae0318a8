#include "coflow/planner/node/planner_node.hpp"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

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

// Ownership strengths of the setpoint writers: a leader's grows with its epoch, so that the
// agents take the newest leader's setpoints over an older one's; a follower's is below any.
constexpr std::int32_t kFollowingStrength = 10;
std::int32_t leading_strength(std::uint32_t epoch) {
  return 100 + static_cast<std::int32_t>(std::min<std::uint32_t>(epoch, 1u << 20));
}

std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// The setpoint writer as it starts: the primary leads (epoch 0), the standby follows.
dds::QosTiming setpoint_writer_timing(const node::NodeContext& ctx) {
  dds::QosTiming q = node::setpoint_timing(ctx);
  // A primary that must first see whether another planner leads (wall clock, with a peer)
  // starts as a follower too (follow()).
  const bool leads_at_once =
      ctx.options().planner_id == 0 && (!ctx.layout().standby_planner || ctx.lockstep());
  q.ownership_strength = leads_at_once ? leading_strength(0) : kFollowingStrength;
  return q;
}

// [s] planner.standby: {forecast_after_s, takeover_s, join_s}.
double standby_s(const node::NodeContext& ctx, const char* key, double fallback) {
  return ctx.config_root().optional_child("planner").optional_child("standby").optional_double(
      key, fallback, 0.001, 60.0);
}

std::uint64_t kill_after_obstacle_ticks(int planner_id) {
  // Tests only: the primary kills itself (SIGKILL) this many plan ticks after it took in its
  // first obstacle, before it writes that tick's setpoint: a leader lost in the middle of an
  // avoidance, at a tick the same in every lockstep run.
  const char* v = std::getenv("COFLOW_TEST_KILL_PLANNER_AFTER_OBSTACLE_TICKS");
  return v != nullptr && planner_id == 0 ? std::strtoull(v, nullptr, 10) : 0;
}

Decision decision_from(const msg::PlannerDecision& m) {
  Decision d;
  d.sequence = m.sequence_number();
  d.plan_tick = m.plan_tick();
  d.kind = static_cast<DecisionKind>(m.kind());
  d.epoch = m.epoch();
  d.obstacle_id = static_cast<int>(m.obstacle_id());
  d.point_m = dds::to_eigen(m.point_m());
  d.radius_m = m.radius_m();
  d.velocity_mps = dds::to_eigen(m.velocity_mps());
  return d;
}

msg::PlannerDecision decision_to_msg(const Decision& d, int planner_id, std::uint64_t t_ns) {
  msg::PlannerDecision m;
  m.planner_id(static_cast<std::uint8_t>(planner_id));
  m.sample_time_ns(t_ns);
  m.epoch(d.epoch);
  m.sequence_number(d.sequence);
  m.plan_tick(d.plan_tick);
  m.kind(static_cast<std::uint8_t>(d.kind));
  m.obstacle_id(static_cast<std::uint32_t>(std::max(0, d.obstacle_id)));
  m.point_m(dds::to_msg(d.point_m));
  m.radius_m(d.radius_m);
  m.velocity_mps(dds::to_msg(d.velocity_mps));
  return m;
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
      make_([c = cfg_, m = method_, b = baselines_](const Eigen::Vector2d& start_m) {
        PlannerConfig from = c;
        from.start_m = start_m;
        return make_planner(m, from, b);
      }),
      planner_id_(ctx.options().planner_id),
      with_peer_(ctx.layout().standby_planner),
      primary_deciding_(planner_id_ == 0 && with_peer_ && !ctx.lockstep()),
      step_is_plan_tick_(with_peer_ && !ctx.lockstep()),
      team_(ctx.scenario().team.agents, ctx.lockstep(), agent_silence_ns(ctx)),
      setpoint_period_ns_(ctx.lockstep() || with_peer_
                              ? 0
                              : static_cast<std::int64_t>(dds::kSetpointTopic.info.period_s * 1e9)),
      obstacle_r_(ctx.participant(), dds::kObstacleTopic, &ctx.waiter()),
      // Wall clock only: in lockstep the tick's sample carries every agent's answer to k-1.
      agents_r_(ctx.lockstep() ? decltype(agents_r_){}
                               : dds::instance_readers(ctx.participant(), dds::kAgentStateTopic, 1,
                                                       ctx.scenario().team.agents, &ctx.waiter())),
      poses_r_(ctx.participant(), dds::kMocapPoseTopic.of(0), nullptr),
      mission_r_(ctx.participant(), dds::kMissionTopic, &ctx.waiter()),
      setpoint_w_(ctx.participant(), dds::kSetpointTopic, nullptr, setpoint_writer_timing(ctx)),
      path_w_(ctx.participant(), dds::kPathTopic),
      leader_clock_(ns(cfg_.dt_s)),
      forecast_after_ns_(ctx.lockstep() ? -1
                                        : ns(standby_s(ctx, "forecast_after_s", 1.5 * cfg_.dt_s))),
      takeover_after_ns_(ctx.lockstep() ? -1 : ns(standby_s(ctx, "takeover_s", 0.2))),
      join_ns_(ctx.lockstep() ? -1 : ns(standby_s(ctx, "join_s", 2.0))),
      kill_after_ticks_(kill_after_obstacle_ticks(ctx.options().planner_id)) {
  if (planner_id_ == 1 && !with_peer_)
    throw node::BadInput("--standby, but the scenario asks for no standby (run.standby_planner)");
  if (with_peer_) {
    leader_r_ = std::make_unique<dds::Reader<decltype(dds::kSetpointTopic)>>(
        ctx.participant(), dds::kSetpointTopic, &ctx.waiter(), node::setpoint_timing(ctx));
    // Our own writer matches our reader too: its liveliness is not the leader's.
    leader_r_->ignore_liveliness_of(setpoint_w_.instance_handle());
    decisions_r_ = std::make_unique<dds::Reader<decltype(dds::kDecisionTopic)>>(
        ctx.participant(), dds::kDecisionTopic, &ctx.waiter());
    decisions_w_ = std::make_unique<dds::Writer<decltype(dds::kDecisionTopic)>>(
        ctx.participant(), dds::kDecisionTopic);
  }
  if (planner_id_ == 0 && !primary_deciding_) {
    own_.emplace(make_, cfg_.start_m);
  } else {
    // A standby copies the leader's plan: its method's state must be copyable.
    if (!make_(cfg_.start_m)->clone())
      throw node::BadInput(std::string("planner.method ") + to_string(method_) +
                           " cannot run with a standby (its state cannot be copied)");
    follower_.emplace(make_, cfg_.start_m, cfg_.dt_s);
  }
  last_status_ = planner().status();
}

int PlannerNode::run() {
  const node::FollowStats follow = node::follow_ticks(ctx_, *this);
  node::write_text_file(
      ctx_.out_path(planner_id_ == 0 ? "planner_summary.json" : "planner_standby_summary.json"),
      summary(follow).dump(2));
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
  if (started_ns_ < 0) started_ns_ = now_ns;
  take_obstacles(now_ns);
  take_agents(now_ns);
  if (with_peer_) take_peer(now_ns);
}

void PlannerNode::take_obstacles(std::int64_t now_ns) {
  msg::Obstacle ob;
  while (obstacle_r_.take(ob)) {
    // Distinct obstacles: on the wall clock the simulator repeats what it has sensed.
    if (ids_seen_.insert(ob.id()).second) ++obstacles_seen_;
    const scenario::Obstacle o = adapter::from_msg(ob);
    const int id = static_cast<int>(ob.id());
    const bool known = std::any_of(sensed_.begin(), sensed_.end(),
                                   [id](const KnownObstacle& k) { return k.id == id; });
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
          track.estimate(&estimate) && estimate.norm() > kMovingSpeedMps && known &&
          moving_warned_.insert(ob.id()).second) {
        ++unmodelled_motion_;
        spdlog::warn(
            "obstacle {} moves at ({:.2f}, {:.2f}) m/s by its sightings; the planner took it in "
            "as static",
            ob.id(), estimate.x(), estimate.y());
      }
    }
    if (known) continue;  // a repeated report
    // It was at center_m at sample_time_ns: where it is now (never extrapolated backwards nor
    // beyond kMaxExtrapolation_s of a stale sample).
    const double age_s = std::clamp(
        1e-9 * static_cast<double>(now_ns - static_cast<std::int64_t>(ob.sample_time_ns())), 0.0,
        kMaxExtrapolation_s);
    sensed_.push_back({id, o.center_m + age_s * velocity,
                       scenario::inflated_radius_m(ctx_.scenario(), o), velocity, now_ns});
  }
  // A follower leaves them to the leader's decisions; it takes in what is left at takeover.
  if (own_) apply_sensed(now_ns);
}

void PlannerNode::apply_sensed(std::int64_t now_ns) {
  for (const KnownObstacle& k : sensed_) {
    Decision d;
    d.kind = DecisionKind::kObstacle;
    d.epoch = epoch_;
    d.obstacle_id = k.id;
    // A moving one where it is now (a takeover takes one in that the leader had not).
    d.point_m = k.center_m + 1e-9 * static_cast<double>(now_ns - k.t_ns) * k.velocity_mps;
    d.radius_m = k.inflated_radius_m;
    d.velocity_mps = k.velocity_mps;
    if (!own_->apply(d)) continue;  // known already
    ++obstacles_new_;
    spdlog::info(
        "obstacle {} known at ({:.2f}, {:.2f}) r={:.2f} m (inflated), velocity ({:.2f}, {:.2f}) "
        "m/s; "
        "replans "
        "{}, status {}",
        k.id, d.point_m.x(), d.point_m.y(), k.inflated_radius_m, k.velocity_mps.x(),
        k.velocity_mps.y(), planner().replans(), to_string(planner().status()));
    msg::PlannedPath path;
    path.revision(++path_revision_);
    path.known_obstacles(obstacles_seen_);
    path.status(adapter::to_msg(planner().status()));
    path_w_.write(path);
  }
}

void PlannerNode::take_peer(std::int64_t now_ns) {
  const int peer = 1 - planner_id_;
  msg::PlannerDecision m;
  while (decisions_r_->take(m)) {
    if (m.planner_id() != peer) continue;  // our own
    const Decision d = decision_from(m);
    if (d.sequence > peer_log_.size()) {
      ++peer_log_conflicts_;  // a gap: the log is kept whole or not at all (its depth)
      continue;
    }
    if (d.sequence == peer_log_.size()) {
      peer_log_.push_back(d);
    } else if (!(peer_log_[d.sequence] == d)) {
      // Another log under the same numbers: the peer started again. Its new one.
      ++peer_log_conflicts_;
      peer_log_.resize(d.sequence);
      peer_log_.push_back(d);
      if (follower_) {
        follower_.emplace(make_, cfg_.start_m, cfg_.dt_s);
        for (const Decision& x : peer_log_) follower_->take(x);
      }
      continue;
    }
    if (follower_ && !follower_->take(d)) ++peer_log_conflicts_;
  }
  msg::CentroidSetpoint sp;
  while (leader_r_->take(sp)) {
    if (sp.planner_id() == planner_id_ || sp.role() != msg::PLANNER_LEADING) continue;
    if (own_) {
      // Another leader, and the agents' readers take its setpoints over ours (we see them on
      // an exclusive reader only when its writer is the stronger): a newer epoch, or ours
      // went silent. Follow it.
      if (sp.epoch() < epoch_) continue;
      demote(sp.epoch());
    }
    leader_heard_ = true;
    leader_heard_ns_ = now_ns;
    leader_epoch_ = sp.epoch();
    drops_at_leader_sample_ = leader_r_->stats().liveliness_drops.load();
    leader_clock_.heard(sp.plan_tick(), sp.sample_time_ns(), now_ns);
    follower_->confirmed(sp.plan_tick(), sp.decisions());
    if (follower_->confirmed_tick() == sp.plan_tick() + 1) leader_step_ = sp.step();
  }
}

bool PlannerNode::leader_gone() const {
  // Lockstep: the leader's writer lost its liveliness (a live process waiting for a tick
  // keeps asserting it) and has written nothing since.
  return leader_heard_ && leader_r_->stats().liveliness_drops.load() > drops_at_leader_sample_;
}

void PlannerNode::take_agents(std::int64_t now_ns) {
  msg::AgentState a;
  for (const auto& r : agents_r_) {
    while (r->take(a)) take_agent(a, now_ns);
  }
}

void PlannerNode::take_agent(const msg::AgentState& a, std::int64_t now_ns) {
  const auto id = a.agent_id();
  if (id < 1 || !team_.report(static_cast<int>(id) - 1, static_cast<std::int64_t>(a.step()),
                              adapter::health_of(a.health()), now_ns,
                              Eigen::Vector2d(a.target_m().x(), a.target_m().y()))) {
    ++unknown_agent_ids_;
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
  // A follower answers tick k from the leader's setpoint of k (or takes over).
  const bool leader_in = !follower_ || (leader_heard_ && leader_step_ >= t.step) || leader_gone();
  return obstacles_seen_ >= t.obstacles_known &&
         team_.all_reported(static_cast<std::int64_t>(t.step) - 1) && leader_in;
}

std::string PlannerNode::missing_inputs(const node::Tick& t) const {
  std::string s =
      "obstacles " + std::to_string(obstacles_seen_) + " of " + std::to_string(t.obstacles_known);
  for (int i = 0; i < team_.agents(); ++i) {
    if (team_.newest_step(i) + 1 < static_cast<std::int64_t>(t.step)) {
      s += ", agent " + std::to_string(i + 1) + " at " + std::to_string(team_.newest_step(i));
    }
  }
  if (follower_) s += ", the leader's setpoint at " + std::to_string(leader_step_);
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
  Decision d;
  d.kind = hold ? DecisionKind::kHold : DecisionKind::kRelease;
  d.epoch = epoch_;
  own_->apply(d);
  if (hold) move_to_team(t);
}

void PlannerNode::move_to_team(const node::Tick& t) {
  // Within a centimetre, or still braking, or some agent unheard (its place unknown): stay.
  constexpr double kTolerance_m = 0.01, kRest_mps = 0.01;
  if (!released_once_ || last_speed_mps_ > kRest_mps || !team_.all_heard(t.now_ns)) return;
  const Eigen::Vector2d team_m = team_.centroid_m();
  const double off_m = (team_m - last_position_m_).norm();
  if (!(off_m > kTolerance_m) || !team_m.allFinite()) return;
  Decision d;
  d.kind = DecisionKind::kRestart;
  d.epoch = epoch_;
  d.point_m = team_m;
  own_->apply(d);
  spdlog::warn(
      "planner: the team stopped {:.3f} m from the leader's hold ({:.3f}, {:.3f}); planning again "
      "from ({:.3f}, {:.3f}) t_ns={} step={}",
      off_m, last_position_m_.x(), last_position_m_.y(), team_m.x(), team_m.y(), t.now_ns, t.step);
  events_.push_back({{"t_ns", t.now_ns}, {"step", t.step}, {"moved_to_team_m", off_m}});
}

bool PlannerNode::answer(const node::Tick& t) {
  if (follower_) return follow(t);
  return lead(t);
}

bool PlannerNode::follow(const node::Tick& t) {
  take_missions();  // the team's mode, for the takeover
  const std::int64_t silent_ns = t.now_ns - (leader_heard_ ? leader_heard_ns_ : started_ns_);
  if (primary_deciding_ && leader_heard_) {  // another leads: follow it
    primary_deciding_ = false;
    spdlog::warn("planner primary: another planner leads the team (epoch {}): following it",
                 leader_epoch_);
    leadership_.push_back({{"epoch", leader_epoch_}, {"lead", false}, {"t_ns", t.now_ns}});
  }
  // A primary on the wall clock writes nothing until it knows whether another planner leads
  // (a restarted one must not write its plan from the start, which the agents would take the
  // moment the leader misses a deadline): the peer's setpoint writer matched for a while with
  // no leading sample from it, or no peer at all within join_s.
  if (leader_r_->matched() >= 2 && peer_matched_ns_ < 0) peer_matched_ns_ = t.now_ns;
  if (primary_deciding_ &&
      ((peer_matched_ns_ >= 0 && t.now_ns - peer_matched_ns_ > kPeerSettle_ns) ||
       silent_ns > join_ns_)) {
    primary_deciding_ = false;
    take_over(t, "no other planner leads", true);
  } else if (leader_gone()) {
    take_over(t, "its setpoint writer lost liveliness");
  } else if (!leader_heard_ && join_ns_ >= 0 && silent_ns > join_ns_) {
    take_over(t, "no leader heard since the start");
  } else if (leader_heard_ && takeover_after_ns_ >= 0 && silent_ns > takeover_after_ns_) {
    take_over(t, "the leader is silent");
  }
  if (own_) return lead(t);
  ++ticks_;
  // Only while the leader is silent: the agents then take the forecast (the exclusive topic's
  // owner passes to it), and otherwise it would only cross the air for nothing.
  if (!leader_heard_ || forecast_after_ns_ < 0 || silent_ns <= forecast_after_ns_) return true;
  const std::uint64_t at = leader_clock_.tick_at(t.now_ns);
  const std::optional<Setpoint> sp = follower_->forecast(at);
  if (!sp) return true;
  ++forecasts_;
  // Stamped when the leader's tick began (our clock): the agents carry it by its age.
  write_setpoint(*sp, t, false, at, leader_clock_.time_of(at));
  return true;
}

void PlannerNode::take_over(const node::Tick& t, const char* why, bool fresh) {
  // Lockstep: the tick the leader did not answer (every earlier one is confirmed: the follower
  // answers tick k only from the leader's k, inputs_complete); wall: where its plan is by now.
  const std::uint64_t at =
      step_is_plan_tick_ && leader_clock_.known()
          ? std::max(follower_->confirmed_tick(), leader_clock_.tick_at(t.now_ns))
          : follower_->confirmed_tick();
  // A primary that found no other leader at its start leads as epoch 0; a takeover is one more.
  if (!fresh) epoch_ = std::max({epoch_, leader_epoch_, follower_->epoch()}) + 1;
  own_.emplace(follower_->take_over(at));
  follower_.reset();
  // Wall clock: our tick `at` is due when the leader's would have been (its clock, as we see it).
  plan_origin_ns_ =
      (leader_clock_.known() && step_is_plan_tick_ ? leader_clock_.time_of(at) : t.now_ns) -
      static_cast<std::int64_t>(at) * ns(cfg_.dt_s);
  Decision d;
  d.kind = DecisionKind::kTakeover;
  d.epoch = epoch_;
  own_->apply(d);
  setpoint_w_.set_strength(leading_strength(epoch_));
  // What the leader's own hold logic keeps of its plan (decide_hold, move_to_team), as of it.
  for (const Decision& x : own_->log()) released_once_ |= x.kind == DecisionKind::kRelease;
  if (own_->last()) {
    last_position_m_ = own_->last()->position_m;
    last_speed_mps_ = own_->last()->velocity_mps.norm();
  }
  decisions_sent_ = 0;  // our log is the leader's so far, and ours from here: all of it
  if (!fresh) ++takeovers_;
  spdlog::warn("planner {}: taking the lead ({}) at plan tick {} as epoch {}, t_ns={} step={}",
               planner_id_ == 0 ? "primary" : "standby", why, at, epoch_, t.now_ns, t.step);
  leadership_.push_back({{"t_ns", t.now_ns},
                         {"step", t.step},
                         {"plan_tick", at},
                         {"epoch", epoch_},
                         {"lead", true},
                         {"why", why}});
  apply_sensed(t.now_ns);  // what the leader had not taken in yet
}

void PlannerNode::demote(std::uint32_t epoch) {
  spdlog::warn("planner {}: a leader of epoch {} (ours {}) leads the team: following it",
               planner_id_ == 0 ? "primary" : "standby", epoch, epoch_);
  leadership_.push_back({{"epoch", epoch}, {"lead", false}});
  own_.reset();
  plan_origin_ns_ = -1;
  follower_.emplace(make_, cfg_.start_m, cfg_.dt_s);
  for (const Decision& x : peer_log_) follower_->take(x);
  setpoint_w_.set_strength(kFollowingStrength);
  ++demotions_;
}

std::uint64_t PlannerNode::ticks_due(const node::Tick& t) {
  if (ctx_.lockstep()) return 1;
  const std::int64_t dt_ns = ns(cfg_.dt_s);
  const auto taken = static_cast<std::int64_t>(own_->tick());
  if (plan_origin_ns_ < 0) plan_origin_ns_ = t.now_ns - taken * dt_ns;
  // The newest tick begun by now; the plan steps through it (none when a cycle came early).
  const std::int64_t due = std::max<std::int64_t>(0, (t.now_ns - plan_origin_ns_) / dt_ns);
  std::int64_t n = due + 1 - taken;
  if (n < 1) n = own_->last() ? 0 : 1;
  if (n > static_cast<std::int64_t>(kMaxCatchUpTicks)) {
    // A stall longer than the hold's time-out: the agents held, the plan resumes from here.
    plan_origin_ns_ += (n - static_cast<std::int64_t>(kMaxCatchUpTicks)) * dt_ns;
    n = static_cast<std::int64_t>(kMaxCatchUpTicks);
    ++late_shifts_;
  }
  if (n > 1) catch_up_steps_ += static_cast<std::uint64_t>(n - 1);
  return static_cast<std::uint64_t>(n);
}

bool PlannerNode::lead(const node::Tick& t) {
  decide_hold(t);
  const std::uint64_t n = ticks_due(t);
  const std::int64_t t0 = runtime::WallClock().now_ns();
  for (std::uint64_t i = 0; i < n; ++i) {
    const Setpoint s = own_->step(cfg_.dt_s);
    if (s.velocity_mps.norm() >= cfg_.kappa_min_speed_mps)
      max_kappa_ = std::max(max_kappa_, std::fabs(s.kappa_per_m));
    max_speed_ = std::max(max_speed_, s.velocity_mps.norm());
  }
  const Setpoint sp = *own_->last();
  last_position_m_ = sp.position_m;
  last_speed_mps_ = sp.velocity_mps.norm();
  busy_max_s_ =
      std::max(busy_max_s_, 1e-9 * static_cast<double>(runtime::WallClock().now_ns() - t0));
  if (planner().status() != last_status_) {
    spdlog::info("planner {} -> {} at t_ns={}", to_string(last_status_),
                 to_string(planner().status()), t.now_ns);
    last_status_ = planner().status();
  }
  take_payload_poses(sp);
  // Lockstep: every tick's (the agents answer tick k from exactly its setpoint). Wall clock:
  // at the topic's period (a tick within a quarter period early counts), the agents carry
  // it to their cycle by its age; it crosses the air to every agent.
  if (kill_after_ticks_ > 0) kill_if_due();
  if (with_peer_) publish_decisions();
  if (t.now_ns - setpoint_sent_ns_ >= setpoint_period_ns_ - setpoint_period_ns_ / 4 ||
      ticks_ == 0 || planner().status() != sent_status_) {
    // Stamped with its tick's time (wall: when the plan was due there, not when the cycle ran).
    const std::uint64_t tick = own_->tick() - 1;
    write_setpoint(sp, t, true, tick,
                   ctx_.lockstep()
                       ? t.now_ns
                       : plan_origin_ns_ + static_cast<std::int64_t>(tick) * ns(cfg_.dt_s));
    setpoint_sent_ns_ = t.now_ns;
    sent_status_ = planner().status();
  }
  ++ticks_;
  return true;
}

void PlannerNode::kill_if_due() {
  for (const Decision& d : own_->log()) {
    if (d.kind != DecisionKind::kObstacle) continue;
    if (own_->tick() >= d.plan_tick + kill_after_ticks_) ::raise(SIGKILL);
    return;
  }
}

void PlannerNode::publish_decisions() {
  // Before the setpoint that counts them (the standby waits for any that come after it).
  const std::vector<Decision>& log = own_->log();
  for (; decisions_sent_ < log.size(); ++decisions_sent_) {
    Decision d = log[decisions_sent_];
    decisions_w_->write(decision_to_msg(d, planner_id_, runtime::WallClock().now_ns()));
  }
}

void PlannerNode::write_setpoint(const Setpoint& sp, const node::Tick& t, bool leading,
                                 std::uint64_t plan_tick, std::int64_t stamp_ns) {
  // With a standby on the wall clock the step is the plan's tick, which both planners count
  // alike (each loop's own count differs): the agents compare the steps they fly.
  msg::CentroidSetpoint m = adapter::to_msg(
      sp, planner().desired_position_m(), ctx_.scenario().altitude_m,
      step_is_plan_tick_ ? plan_tick : t.step, static_cast<std::uint64_t>(stamp_ns));
  m.planner_id(static_cast<std::uint8_t>(planner_id_));
  m.role(leading ? msg::PLANNER_LEADING : msg::PLANNER_FOLLOWING);
  m.epoch(epoch_);
  m.plan_tick(plan_tick);
  m.decisions(static_cast<std::uint32_t>(plan().log().size()));
  setpoint_w_.write(m);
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
  j["replans"] = plan().replans_before() + planner().replans();
  j["streamline_changes"] = plan().changes_before() + planner().streamline_changes();
  j["moved_to_team"] = plan().restarts();
  j["planner_id"] = planner_id_;
  j["leading_at_end"] = own_.has_value();
  j["epoch"] = epoch_;
  j["takeovers"] = takeovers_;
  j["demotions"] = demotions_;
  j["forecasts_written"] = forecasts_;
  j["decisions"] = plan().log().size();
  j["decision_waits"] = follower_ ? follower_->waits() : 0;
  j["peer_log_conflicts"] = peer_log_conflicts_;
  j["leadership_events"] = leadership_;
  j["max_kappa"] = max_kappa_;
  j["max_setpoint_speed_mps"] = max_speed_;
  j["obstacles_received"] = obstacles_seen_;
  j["obstacles_new"] = obstacles_new_;
  j["obstacle_velocities_dropped"] = bad_velocities_;
  j["obstacles_moving_unmodelled"] = unmodelled_motion_;
  j["step_busy_max_s"] = busy_max_s_;
  // Wall clock: plan ticks stepped by late cycles to keep the wall's time, and stalls beyond
  // kMaxCatchUpTicks after which the plan resumed later than the wall (ticks_due).
  j["catch_up_steps"] = catch_up_steps_;
  j["late_shifts"] = late_shifts_;
  j["team_holds"] = holds_;
  j["payload_poses"] = payload_poses_;
  j["payload_to_setpoint_max_m"] = payload_lag_max_m_;
  j["hold_events"] = events_;
  j["dropped_unknown_agent_ids"] = unknown_agent_ids_;
  // The agents' states are the leader's per-tick input; a missed deadline is one late.
  std::uint64_t agent_deadlines = 0, agent_invalid = 0;
  for (const auto& r : agents_r_) {
    agent_deadlines += r->stats().deadline_missed.load();
    agent_invalid += r->stats().dropped_invalid.load();
  }
  j["deadline_misses"] = agent_deadlines;
  j["dropped_invalid"] = obstacle_r_.stats().dropped_invalid.load() + agent_invalid +
                         mission_r_.stats().dropped_invalid.load() +
                         poses_r_.stats().dropped_invalid.load();
  return j;
}

}  // namespace coflow::planner
