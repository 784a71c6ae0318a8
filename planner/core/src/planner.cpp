#include "coflow/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coflow/planner/activation.hpp"

namespace coflow::planner {

namespace {
// Quintic smoothstep s(x) = 10x^3 - 15x^4 + 6x^5 (= h_g): max s' = 15/8, max |s''| = 10/sqrt(3).
constexpr double kQuinticMaxRate = 1.875;
constexpr double kQuinticMaxCurv = 5.773502691896258;
// Quintic Hermite H1(x) = x - 6x^3 + 8x^4 - 3x^5: H1(0)=0, H1'(0)=1, zero value, slope and
// second derivative at 1, H1''(0)=0. Carries the old heading into the blend.
inline double hermite_h1(double x) {
  const double x2 = x * x;
  return x * (1.0 + x2 * (-6.0 + x * (8.0 - 3.0 * x)));
}
// [m] Planner::keep_out lets a clearance decay towards this, never below it.
constexpr double kBarrierFloorM = 1e-3;
constexpr double kHermiteMaxRate = 1.0;   // max |H1'| on [0, 1] (at 0; the dip is -0.58)
constexpr double kHermiteMaxCurv = 3.95;  // max |H1''| on [0, 1] (near x = 0.25), rounded up

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::kStarting:
      return "starting";
    case Status::kCruising:
      return "cruising";
    case Status::kArriving:
      return "arriving";
    case Status::kArrived:
      return "arrived";
    case Status::kHolding:
      return "holding";
    case Status::kFailed:
      return "failed";
  }
  return "unknown";
}

const char* to_string(FailureReason r) {
  switch (r) {
    case FailureReason::kNone:
      return "none";
    case FailureReason::kNoFeasibleStreamline:
      return "no streamline within kappa_max and clearance up to vcc_max_offset";
    case FailureReason::kStalled:
      return "stalled at a stagnation point (goal unreachable)";
    case FailureReason::kEnteredObstacle:
      return "desired centroid inside an inflated obstacle";
    case FailureReason::kTooManyObstacles:
      return "more known obstacles than kMaxObstacles";
    case FailureReason::kBadConfig:
      return "planner configuration out of range";
    case FailureReason::kNoPathFound:
      return "no collision-free path found";
  }
  return "unknown";
}

const char* validate_config(const PlannerConfig& c) {
  if (!c.start_m.allFinite()) return "start";
  if (!c.goal_m.allFinite()) return "goal";
  if (!((c.goal_m - c.start_m).norm() > 1e-6)) return "goal";
  if (!finite_positive(c.v_max_mps)) return "v_max";
  if (!finite_positive(c.kappa_max_per_m)) return "kappa_max";
  if (!finite_positive(c.dt_s)) return "dt_s";
  if (!finite_positive(c.c_s_mps)) return "c_s";
  if (!finite_positive(c.start_activation_radius_m)) return "start_activation_radius";
  if (!finite_positive(c.epsilon)) return "epsilon";
  if (!finite_positive(c.goal_fade_radius_m)) return "goal_fade_radius";
  if (!finite_positive(c.goal_activation_radius_m)) return "goal_activation_radius";
  if (!finite_positive(c.max_accel_mps2)) return "max_accel";
  if (!finite_positive(c.max_jerk_mps3)) return "max_jerk";
  if (!finite_positive(c.arrival_tolerance_m)) return "arrival_tolerance";
  if (!finite_positive(c.arrival_speed_tolerance_mps)) return "arrival_speed_tolerance";
  if (!(std::isfinite(c.filter_window_s) && c.filter_window_s >= 0.0)) return "filter_window";
  if (c.filter_window_s / c.dt_s > kMaxFilterWindow) return "filter_window";
  if (!(std::isfinite(c.filter_alpha_s) && c.filter_alpha_s >= 0.0)) return "filter_alpha";
  if (!finite_positive(c.vcc_step_m)) return "vcc_step";
  if (!finite_positive(c.vcc_max_offset_m)) return "vcc_max_offset";
  if (!(c.vcc_max_offset_radii >= 0.0) || !std::isfinite(c.vcc_max_offset_radii))
    return "vcc_max_offset_radii";
  if (!(c.vcc_kappa_fraction > 0.0 && c.vcc_kappa_fraction <= 1.0)) return "vcc_kappa_fraction";
  if (!finite_positive(c.vcc_rollout_ds_m)) return "vcc_rollout_ds";
  if (!(std::isfinite(c.vcc_clearance_m) && c.vcc_clearance_m >= 0.0)) return "vcc_clearance";
  for (double f : c.transition_kappa_fractions)
    if (!finite_positive(f)) return "transition_kappa_fractions";
  if (!(std::isfinite(c.transition_min_length_m) && c.transition_min_length_m >= 0.0))
    return "transition_min_length";
  if (!(std::isfinite(c.kappa_min_speed_mps) && c.kappa_min_speed_mps >= 0.0))
    return "kappa_min_speed";
  if (!(std::isfinite(c.moving_lag_margin) && c.moving_lag_margin >= 0.0))
    return "moving_lag_margin";
  if (!finite_positive(c.moving_recheck_s)) return "moving_recheck";
  if (!finite_positive(c.moving_band_radii)) return "moving_band_radii";
  if (!finite_positive(c.moving_barrier_rate_per_s)) return "moving_barrier_rate";
  if (!finite_positive(c.moving_verify_horizon_s)) return "moving_verify_horizon";
  if (!finite_positive(c.stall_speed_mps)) return "stall_speed";
  if (!finite_positive(c.stall_time_s)) return "stall_time";
  return nullptr;
}

StreamlineTrace trace_streamline(const FlowField& field, const Eigen::Vector2d& x_m,
                                 std::size_t index, double ds_m) {
  StreamlineTrace t;
  t.min_clearance_m = std::numeric_limits<double>::infinity();
  const KnownObstacle& ob = field.obstacle(index);
  const double start_dist = (x_m - ob.center_m).norm();
  const double max_len = 3.0 * (start_dist + 2.0 * ob.radius_m) + 1.0;
  const double stop_goal = field.fade_radius_m();
  Eigen::Vector2d x = x_m;
  while (t.length_m <= max_len) {
    const FieldSample s = field.evaluate(x);
    const double n = s.direction.norm();
    t.min_clearance_m = std::min(t.min_clearance_m, field.clearance_m(x));
    if (!(n > 1e-3)) return t;  // stagnation: never gets past (head-on, erratum 6)
    t.max_kappa_per_m = std::max(t.max_kappa_per_m, std::fabs(streamline_curvature(s)));
    if ((x - ob.center_m).dot(ob.stream_dir) > 2.0 * ob.radius_m ||
        (x - field.goal_m()).norm() < stop_goal) {
      t.passed = true;
      return t;
    }
    // Midpoint step in arc length along the unit direction.
    const Eigen::Vector2d xm = x + 0.5 * ds_m * s.direction / n;
    const Eigen::Vector2d fm = field.direction(xm);
    const double nm = fm.norm();
    if (!(nm > 1e-3)) return t;
    x += ds_m * fm / nm;
    t.length_m += ds_m;
  }
  return t;
}

Planner::Planner(const PlannerConfig& config)
    : config_(config), field_(config.goal_m, config.obstacle_model, config.goal_fade_radius_m) {
  q_ = p_ = config_.start_m;
  field_.set_carrier_band_radii(config_.moving_band_radii);
  if (validate_config(config_) != nullptr) {
    failure_ = FailureReason::kBadConfig;
    status_ = Status::kFailed;
    filter_.reset(q_, 1, 0.0);
    last_.position_m = q_;
    last_.status = status_;
    return;
  }
  const int window =
      std::max(1, static_cast<int>(std::lround(config_.filter_window_s / config_.dt_s)));
  filter_.reset(q_, window, config_.filter_alpha_s);
  arrival_distance_m_ =
      planner::arrival_distance_m(config_.v_max_mps, config_.max_accel_mps2, config_.max_jerk_mps3,
                                  config_.goal_activation_radius_m);
  last_.position_m = q_;
}

void Planner::fail(FailureReason r, int id) {
  if (status_ == Status::kFailed) return;
  status_ = Status::kFailed;
  failure_ = r;
  failure_id_ = id;
}

Eigen::Vector2d Planner::flow_velocity(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d f = field_.direction(p);
  const double n = f.norm();
  if (!(n > 1e-12)) return Eigen::Vector2d::Zero();
  double speed = config_.c_s_mps * n;
  const double from_start = (p - config_.start_m).norm();
  if (from_start < config_.start_activation_radius_m)
    speed *= h_s(from_start / config_.start_activation_radius_m, config_.epsilon);
  speed = std::min(speed, config_.v_max_mps) * speed_factor_;  // (22); blends: v_max per step
  const double to_goal = (p - config_.goal_m).norm();
  if (to_goal < arrival_distance_m_)
    speed = std::min(speed, config_.v_max_mps * arrival_profile(to_goal / arrival_distance_m_));
  if (!field_.any_moving()) return speed / n * f;
  // Moving obstacles: v = s t + u with t = F/|F|, u the carrier velocity and s chosen so
  // that |v| = speed (the cap holds). Relative to an obstacle whose band holds p the
  // motion is s t + u - u_k, tangent to its inflated circle there. Solvable iff
  // speed >= |u_perp| (u's part across the streamline); else the best one can do within
  // the cap is to follow u_perp (docs/planner.md, "Moving obstacles").
  const Eigen::Vector2d t = f / n;
  const Eigen::Vector2d u = field_.carrier_velocity(p);
  const double along = t.dot(u);
  const Eigen::Vector2d u_perp = u - along * t;
  const double perp2 = u_perp.squaredNorm();
  if (speed * speed >= perp2) return (std::sqrt(speed * speed - perp2) - along) * t + u;
  return u_perp * (speed / std::sqrt(perp2));
}

bool Planner::add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (field_.contains(id)) return false;
  if (!center_m.allFinite() || !finite_positive(inflated_radius_m)) return false;
  if (!field_.add(id, center_m, inflated_radius_m)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  return take_in(id, center_m, field_.obstacle(field_.size() - 1).radius_m);
}

double Planner::moving_margin_m(const Eigen::Vector2d& velocity_mps) const {
  // The flown (filtered) point trails the raw one by about the filter's group delay,
  // W/2 + alpha; meanwhile the obstacle moves on by |u| times that.
  return config_.moving_lag_margin * (0.5 * config_.filter_window_s + config_.filter_alpha_s) *
         velocity_mps.norm();
}

bool Planner::add_moving_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                                  const Eigen::Vector2d& velocity_mps) {
  if (field_.contains(id)) return false;
  if (!center_m.allFinite() || !finite_positive(inflated_radius_m) || !velocity_mps.allFinite())
    return false;
  if (velocity_mps.isZero(0.0)) return add_obstacle(id, center_m, inflated_radius_m);
  const double margin = moving_margin_m(velocity_mps);
  const double r = inflated_radius_m + margin;
  field_.set_time(t_s_);  // the field's clock only runs while something moves
  if (!field_.add_moving(id, center_m, r, velocity_mps, margin)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  return take_in(id, center_m, r);
}

bool Planner::take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (status_ == Status::kFailed || status_ == Status::kArrived || raw_arrived_) return true;
  if ((q_ - center_m).norm() <= inflated_radius_m) {
    fail(FailureReason::kEnteredObstacle, id);
    return true;
  }
  ++replans_;
  const VccDecision d = vcc_search(field_.size() - 1);
  last_decision_ = d;
  // A moving obstacle changes the picture as it goes: recheck_moving() tries again soon.
  if (!d.feasible && field_.obstacle(field_.size() - 1).velocity_mps.isZero(0.0)) {
    fail(FailureReason::kNoFeasibleStreamline, id);
    return true;
  }
  if (!d.feasible) {
    apply(vcc_fallback(field_.size() - 1));
    return true;
  }
  apply(d);
  return true;
}

void Planner::apply(const VccDecision& d) {
  if (!(d.transition_m > 0.0)) return;
  offset0_m_ = q_ - d.entry_m;
  rate0_m_ = d.rate0_m;
  p_ = d.entry_m;
  transition_L_m_ = std::max(d.transition_m, 1e-6);
  transition_sigma_ = 0.0;
  // |dq| <= |dp| (1 + max s' |offset| / L): slow the flow so that |dq| / dt <= v_max.
  if (d.offset_m > 0.0) ++shifts_;
}

VccDecision Planner::vcc_search(std::size_t index) const {
  VccDecision d;
  const KnownObstacle& ob = field_.obstacle(index);
  const Eigen::Vector2d to_ob = ob.center_m - p_;
  const double dist = to_ob.norm();
  const Eigen::Vector2d normal =
      dist > 0.0 ? Eigen::Vector2d(-to_ob.y() / dist, to_ob.x() / dist) : Eigen::Vector2d(0.0, 1.0);
  // PlaneCheck(x_in, x_k, x_f): which side of the line from the obstacle to the goal the
  // robot is on; the streamline passes the obstacle on that side, so shift further that
  // way. On the line itself (head-on, erratum 6) the streamline ends on the front
  // stagnation point: break the tie to the left. If that side has no feasible streamline
  // (other obstacles in the way), try the other.
  // A moving obstacle: the axis of the stream relative to it, v_max towards the goal minus
  // its velocity (the team sees it come from there); the static axis otherwise.
  Eigen::Vector2d axis = config_.goal_m - ob.center_m;
  if (!ob.velocity_mps.isZero(0.0) && axis.norm() > 0.0)
    axis = config_.v_max_mps * axis.normalized() - ob.velocity_mps;
  const Eigen::Vector2d rel = p_ - ob.center_m;
  const double c = cross(axis, rel);
  const double tie = 1e-9 * axis.norm() * rel.norm();
  const int first_side = c < -tie ? -1 : 1;
  // The shift is along R_o^l [0, 1]: the left normal n of robot -> obstacle. n points to
  // the left of the axis when the robot is upstream (cross(axis, n) = axis . to_ob > 0).
  const int along_n = axis.dot(to_ob) >= 0.0 ? 1 : -1;
  for (int attempt = 0; attempt < 2; ++attempt) {
    d.side = (attempt == 0 ? first_side : -first_side);
    const int sgn = d.side * along_n;
    VccDecision r = search_side(index, normal * static_cast<double>(sgn), d);
    if (r.feasible) return r;
    d.candidates = r.candidates;
  }
  return d;
}

VccDecision Planner::search_side(std::size_t index, const Eigen::Vector2d& shift_dir,
                                 VccDecision d) const {
  const double kappa_target = config_.vcc_kappa_fraction * config_.kappa_max_per_m;
  const double step = config_.vcc_step_m;
  const KnownObstacle& searched = field_.obstacle(index);
  const double max_b =
      std::max(config_.vcc_max_offset_m, config_.vcc_max_offset_radii * searched.radius_m) + 1e-12;
  // Alg. 1 lines 8-10: roll the streamline out from x_in and check max kappa (and
  // clearance: the paper's "possibility of collision").
  StreamlineTrace trace;
  const auto geometric_ok = [&](double b) {
    ++d.candidates;
    const Eigen::Vector2d x_in = p_ + b * shift_dir;
    if (field_.clearance_m(x_in) < config_.vcc_clearance_m) return false;
    trace = trace_streamline(field_, x_in, index, config_.vcc_rollout_ds_m);
    return trace.passed && trace.max_kappa_per_m <= kappa_target &&
           trace.min_clearance_m >= config_.vcc_clearance_m;
  };
  // Coarse scan (4 steps at a time), then back down in single steps to the smallest
  // offset that passes: the same answer as stepping one at a time where max kappa falls
  // with the offset, at about a third of the roll-outs.
  const double coarse = 4.0 * step;
  double b = 0.0;
  while (b <= max_b && !geometric_ok(b)) b += coarse;
  if (b > max_b) return d;
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a search grid, bound checked
  for (double fine = std::max(0.0, b - coarse + step); fine < b - 1e-12; fine += step) {
    if (geometric_ok(fine)) {
      b = fine;
      break;
    }
  }
  if (!geometric_ok(b)) return d;  // re-trace the chosen one (trace holds the last roll-out)

  // Verify on the filtered roll-out. A clearance shortfall (the filter cuts the corner)
  // needs a wider streamline: grow the offset in doubling steps. A curvature excess may
  // come from the blend: try the other blend lengths first.
  double grow = step;
  bool first = true;
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a search grid, bound checked
  for (; b <= max_b; b += grow) {
    if (!first && !geometric_ok(b)) continue;
    first = false;
    const Eigen::Vector2d x_in = p_ + b * shift_dir;
    VccDecision cand = d;
    cand.offset_m = b;
    cand.entry_m = x_in;
    cand.raw_max_kappa_per_m = trace.max_kappa_per_m;
    const double o = (q_ - x_in).norm();
    // Heading change at the switch: old raw direction vs the new streamline's.
    const Eigen::Vector2d f_in = field_.direction(x_in);
    const Eigen::Vector2d t_in =
        f_in.norm() > 0.0 ? Eigen::Vector2d(f_in.normalized()) : Eigen::Vector2d::Zero();
    // Moving: keep the current heading. At rest the heading is free: head along the chord
    // to a point ahead on the new streamline.
    Eigen::Vector2d heading = raw_dir_;
    if (!(heading.norm() > 0.0)) {
      const double guess = std::max(config_.transition_min_length_m, 2.0 * o);
      const Eigen::Vector2d chord = x_in + guess * t_in - q_;
      heading = chord.norm() > 0.0 ? Eigen::Vector2d(chord.normalized()) : t_in;
    }
    const Eigen::Vector2d du = heading - t_in;
    for (double f : config_.transition_kappa_fractions) {
      // L with (5.77 |o0| + 3.95 L |du|) / L^2 <= f kappa_max: the blend's own curvature.
      const double fk = f * config_.kappa_max_per_m;
      const double a4 = kHermiteMaxCurv * du.norm();
      const double len = (a4 + std::sqrt(a4 * a4 + 4.0 * fk * kQuinticMaxCurv * o)) / (2.0 * fk);
      cand.transition_m =
          (o > 0.0 || du.norm() > 1e-9) ? std::max(config_.transition_min_length_m, len) : 0.0;
      cand.rate0_m = cand.transition_m * du;
      const Verdict v = verify(cand, index);
      if (v == Verdict::kOk) {
        cand.feasible = true;
        cand.candidates = d.candidates;
        return cand;
      }
      if (v == Verdict::kClearance) {
        grow *= 2.0;
        break;
      }
      grow = step;
      if (!(cand.transition_m > 0.0)) break;
    }
  }
  return d;
}

VccDecision Planner::vcc_fallback(std::size_t index) const {
  // VCC found no streamline against a moving obstacle: going on as is turns the raw path
  // at once onto the changed field (the filtered path then exceeds kappa_max within a
  // filter delay). Join the current streamline with the blend that keeps the heading
  // instead, the longest of a few, whichever the roll-out (run through, not stopped at the
  // first excess) finds turning least while keeping clearance. Not feasible: the next
  // check searches again.
  VccDecision best;
  if (!(raw_dir_.norm() > 0.0)) return best;
  const Eigen::Vector2d f_in = field_.direction(p_);
  if (!(f_in.norm() > 0.0)) return best;
  const Eigen::Vector2d du = raw_dir_ - f_in.normalized();
  const double o = (q_ - p_).norm();
  double best_kappa = std::numeric_limits<double>::infinity();
  for (double f : {0.5, 0.25, 0.125}) {
    VccDecision cand;
    cand.entry_m = p_;
    const double fk = f * config_.kappa_max_per_m;
    const double a4 = kHermiteMaxCurv * du.norm();
    const double len = (a4 + std::sqrt(a4 * a4 + 4.0 * fk * kQuinticMaxCurv * o)) / (2.0 * fk);
    cand.transition_m = std::max(config_.transition_min_length_m, len);
    cand.rate0_m = cand.transition_m * du;
    const Verdict v = verify(cand, index, false);
    if ((v == Verdict::kOk || v == Verdict::kKappa) && cand.flown_max_kappa_per_m < best_kappa) {
      best_kappa = cand.flown_max_kappa_per_m;
      best = cand;
    }
  }
  return best;
}

void Planner::recheck_moving(double dt_s) {
  // Moving obstacles change the flow under the team: every moving_recheck_s, the flown
  // path is checked again (the same roll-out as VCC's) against each moving obstacle not yet
  // passed, and VCC searches again from here when it fails. No feasible streamline now is
  // not a failure: the next check tries again (entering or stalling still fails).
  recheck_s_ += dt_s;
  if (recheck_s_ < config_.moving_recheck_s) return;
  recheck_s_ = 0.0;
  for (std::size_t i = 0; i < field_.size(); ++i) {
    const KnownObstacle& ob = field_.obstacle(i);
    if (ob.velocity_mps.isZero(0.0)) continue;
    if ((q_ - ob.center_m).dot(ob.stream_dir) > 2.0 * ob.radius_m) continue;  // passed
    VccDecision keep;
    if (verify(keep, i) == Verdict::kOk) continue;
    ++replans_;
    const VccDecision d = vcc_search(i);
    last_decision_ = d;
    apply(d.feasible ? d : vcc_fallback(i));
    return;
  }
}

Planner::Verdict Planner::verify(VccDecision& d, std::size_t index, bool stop_at_kappa) const {
  // The planner is deterministic: step a copy with the decision applied, exactly as the
  // real one will step (until another obstacle is sensed), and check the FILTERED path.
  Planner scratch = *this;
  scratch.rollout_ = true;  // a roll-out does not recheck (nor recurse)
  scratch.apply(d);
  // The roll-out checks the path's shape: flown at full speed even while the team holds.
  scratch.hold_requested_ = false;
  scratch.hold_phase_ = 0.0;
  scratch.speed_factor_ = 1.0;
  // The scratch copy's obstacle: a moving one moves on with the scratch's field.
  const KnownObstacle& ob = scratch.field_.obstacle(index);
  const double dt = config_.dt_s;
  const int settle =
      static_cast<int>(std::ceil((config_.filter_window_s + 3.0 * config_.filter_alpha_s) / dt)) +
      1;
  const int max_steps = static_cast<int>(std::ceil(120.0 / dt));
  double max_kappa = 0.0;
  double min_clear = std::numeric_limits<double>::infinity();
  int passed_at = -1;
  Verdict verdict = Verdict::kOk;
  for (int k = 0; k < max_steps; ++k) {
    const Setpoint sp = scratch.step(dt);
    if (scratch.status_ == Status::kFailed) {
      verdict = Verdict::kFailed;
      break;
    }
    const double speed = sp.velocity_mps.norm();
    if (speed > config_.v_max_mps * (1.0 + 1e-9)) {
      verdict = Verdict::kFailed;  // cannot happen by construction; never accept it
      break;
    }
    if (speed >= config_.kappa_min_speed_mps) {
      max_kappa = std::max(max_kappa, std::fabs(sp.kappa_per_m));
      if (max_kappa > config_.kappa_max_per_m) {
        verdict = Verdict::kKappa;
        if (stop_at_kappa) break;
      }
    }
    // Moving obstacles: the raw path keeps out of the circles grown by the motion margin;
    // the flown one must clear the sensed circles (the margin is for its lag).
    min_clear = std::min(min_clear, scratch.field_.any_moving()
                                        ? scratch.field_.sensed_clearance_m(sp.position_m)
                                        : scratch.field_.clearance_m(sp.position_m));
    if (min_clear < config_.vcc_clearance_m) {
      verdict = Verdict::kClearance;
      break;
    }
    if (passed_at < 0 &&
        ((scratch.q_ - ob.center_m).dot(ob.stream_dir) > 2.0 * ob.radius_m || scratch.raw_arrived_))
      passed_at = k;
    if (passed_at >= 0 && k - passed_at >= settle) break;
    // A moving obstacle: the roll-out is open loop (no rechecks), so far ahead it foresees
    // less than the rechecks will correct; judge the next moving_verify_horizon_s only.
    if (!ob.velocity_mps.isZero(0.0) && k * dt > config_.moving_verify_horizon_s) break;
    if (scratch.status_ == Status::kArrived) break;
  }
  d.flown_max_kappa_per_m = max_kappa;
  d.flown_min_clearance_m = min_clear;
  return verdict;
}

Eigen::Vector2d Planner::blend_point(const Eigen::Vector2d& p, double sigma) const {
  if (!(transition_L_m_ > 0.0) || sigma >= 1.0) return p;
  return p + (1.0 - h_g(sigma)) * offset0_m_ + hermite_h1(sigma) * rate0_m_;
}

void Planner::advance_raw(double dt_s) {
  Eigen::Vector2d p_next = p_;
  bool arrives = false;
  if (!raw_arrived_) {
    // Midpoint step of the flow point: |step| <= dt * speed cap.
    // Midpoint in time too when obstacles move: the field at t + dt/2, then at t + dt for
    // the clearance check of the step's end (step() leaves it there).
    const bool moving = field_.any_moving();
    const Eigen::Vector2d v1 = flow_velocity(p_);
    if (moving) field_.set_time(t_s_ + 0.5 * dt_s);
    const Eigen::Vector2d v = flow_velocity(p_ + 0.5 * dt_s * v1);
    if (moving) field_.set_time(t_s_ + dt_s);
    const double to_goal = (p_ - config_.goal_m).norm();
    const double speed = v.norm();
    if (to_goal < arrival_distance_m_ && to_goal <= std::max(speed, v1.norm()) * dt_s) {
      p_next = config_.goal_m;  // the last step lands on the goal (finite-time arrival)
      arrives = true;
    } else {
      p_next = p_ + dt_s * v;
    }
    // A hold is not a stall.
    if (to_goal >= arrival_distance_m_ && speed < config_.stall_speed_mps && speed_factor_ >= 1.0) {
      stall_s_ += dt_s;
      if (stall_s_ > config_.stall_time_s) {
        fail(FailureReason::kStalled, -1);
        return;
      }
    } else {
      stall_s_ = 0.0;
    }
  }
  double sigma = transition_sigma_;
  Eigen::Vector2d q_next = p_next;
  if (transition_L_m_ > 0.0) {
    // The blend progresses with the arc length of the flow point (once that rests on the
    // goal, with time). Offset rate adds to the flow speed, so shorten the step until the
    // raw step is within v_max * dt: a few halvings at most, constant time.
    const double v_step = config_.v_max_mps * dt_s * speed_factor_;
    double lambda = 1.0;
    for (int it = 0; it < 12; ++it) {
      const Eigen::Vector2d pl = p_ + lambda * (p_next - p_);
      const double ds = arrives && lambda == 1.0 ? (p_next - p_).norm() : (pl - p_).norm();
      double dsigma = raw_arrived_ ? v_step / (kQuinticMaxRate * offset0_m_.norm() +
                                               kHermiteMaxRate * rate0_m_.norm() + 1e-12)
                                   : ds / transition_L_m_;
      // Braking for the goal: finish the blend no later than the flow point arrives, so
      // that the raw path ends at rest on the goal without a late sideways creep.
      const double to_goal = (p_ - config_.goal_m).norm();
      if (!raw_arrived_ && to_goal < arrival_distance_m_)
        dsigma = (arrives && lambda == 1.0)
                     ? std::max(dsigma, 1.0 - transition_sigma_)
                     : std::max(dsigma, (1.0 - transition_sigma_) * ds / to_goal);
      sigma = transition_sigma_ + dsigma;
      q_next = blend_point(pl, sigma);
      const double len = (q_next - q_).norm();
      if (len <= v_step || it == 11) {
        if (lambda < 1.0) arrives = false;
        p_next = pl;
        if (len > v_step) q_next = q_ + (q_next - q_) * (v_step / len);  // last resort
        break;
      }
      lambda *= std::clamp(0.999 * v_step / len, 0.25, 0.999);  // len is ~linear in lambda
    }
  }
  if (field_.any_moving() && !raw_arrived_ && !arrives) keep_out(dt_s, p_next, q_next);
  int nearest = -1;
  if (field_.clearance_m(q_next, &nearest) < 0.0) {
    fail(FailureReason::kEnteredObstacle, field_.obstacle(static_cast<std::size_t>(nearest)).id);
    return;
  }
  p_ = p_next;
  raw_arrived_ = raw_arrived_ || arrives;
  if (transition_L_m_ > 0.0) {
    transition_sigma_ = sigma;
    if (sigma >= 1.0) transition_L_m_ = 0.0;
  }
  const Eigen::Vector2d dq = q_next - q_;
  const double len = dq.norm();
  raw_dir_ = len > 1e-12 ? Eigen::Vector2d(dq / len) : Eigen::Vector2d::Zero();
  moved_ = moved_ || len > 0.0;
  q_ = q_next;
}

void Planner::keep_out(double dt_s, Eigen::Vector2d& p_next, Eigen::Vector2d& q_next) const {
  // The flow keeps a moving circle only approximately where circles or their bands are
  // close (first-order images) and not at all where the speed cannot match the boundary's
  // (start, a hold): a discrete barrier lets each clearance shrink by at most the factor
  // (1 - rate dt) per step (towards 1 mm), pushing the step outward along the circle's
  // normal (the flow point with it, so that the blend's offset is kept). Inactive where the
  // flow already keeps clear; the field is at the step's end time here.
  const double keep = std::max(0.0, 1.0 - config_.moving_barrier_rate_per_s * dt_s);
  Eigen::Vector2d pushed_n = Eigen::Vector2d::Zero();
  double pushed = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < field_.size(); ++i) {
      const KnownObstacle& o = field_.obstacle(i);
      const Eigen::Vector2d c_now = o.center_m - dt_s * o.velocity_mps;
      const double d_now = (q_ - c_now).norm() - o.radius_m;
      if (!(d_now >= 0.0)) continue;
      const Eigen::Vector2d rel = q_next - o.center_m;
      const double dist = rel.norm();
      // Towards kBarrierFloorM, not 0: a clearance decaying geometrically to 0 would
      // end up below it by rounding.
      const double target =
          d_now < kBarrierFloorM ? d_now : kBarrierFloorM + keep * (d_now - kBarrierFloorM);
      const double lack = target - (dist - o.radius_m);
      if (!(lack > 0.0) || !(dist > 0.0)) continue;
      const Eigen::Vector2d n = rel / dist;
      q_next += lack * n;
      p_next += lack * n;
      if (lack > pushed) {
        pushed = lack;
        pushed_n = n;
      }
    }
  }
  if (!(pushed > 0.0)) return;
  // The cap: keep the step's part along the largest push, shorten the rest.
  const double v_step = config_.v_max_mps * dt_s;
  const Eigen::Vector2d dq = q_next - q_;
  const double len = dq.norm();
  if (len <= v_step) return;
  const double along = std::clamp(dq.dot(pushed_n), -v_step, v_step);
  const Eigen::Vector2d across = dq - dq.dot(pushed_n) * pushed_n;
  const double room = std::sqrt(std::max(0.0, v_step * v_step - along * along));
  const double an = across.norm();
  const Eigen::Vector2d dq_capped =
      along * pushed_n + (an > room && an > 0.0 ? Eigen::Vector2d(across * (room / an)) : across);
  p_next += dq_capped - dq;
  q_next = q_ + dq_capped;
}

void SetpointDifferences::fill(const Eigen::Vector2d& x_now_m, const Eigen::Vector2d& x_next_m,
                               double dt_s, Setpoint& sp) {
  sp.velocity_mps = (x_next_m - x_now_m) / dt_s;
  sp.acceleration_mps2 = (sp.velocity_mps - v_prev_mps_) / dt_s;
  sp.jerk_mps3 = (sp.acceleration_mps2 - a_prev_mps2_) / dt_s;
  v_prev_mps_ = sp.velocity_mps;
  a_prev_mps2_ = sp.acceleration_mps2;
  const double speed = sp.velocity_mps.norm();
  sp.kappa_per_m =
      speed > 1e-9 ? cross(sp.velocity_mps, sp.acceleration_mps2) / (speed * speed * speed) : 0.0;
}

Setpoint Planner::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return last_;
  Setpoint sp;
  sp.t_s = t_s_;
  const Eigen::Vector2d f_now = filter_.output();
  sp.position_m = f_now;

  // Hold ramp: smoothstep s(x) = 3x^2 - 2x^3 has |s'| <= 1.5, so over T = 1.5 v_max / a
  // the speed changes at no more than max_accel.
  const double ramp_s = 1.5 * config_.v_max_mps / config_.max_accel_mps2;
  hold_phase_ = std::clamp(hold_phase_ + (hold_requested_ ? dt_s : -dt_s) / ramp_s, 0.0, 1.0);
  speed_factor_ = 1.0 - hold_phase_ * hold_phase_ * (3.0 - 2.0 * hold_phase_);
  // Held before it ever moved (the team not flying yet): it stays on the start. There is
  // no motion to ramp down, and h_s ramps the start up once released. Creeping a few
  // micrometres ahead while held bent the filtered path of the first streamline change:
  // a team of 8 whose first obstacle was sensed at its start found no streamline.
  if (hold_requested_ && !moved_) speed_factor_ = 0.0;
  if (status_ != Status::kFailed) advance_raw(dt_s);

  const Eigen::Vector2d& f_next = filter_.push(q_, dt_s);
  differences_.fill(f_now, f_next, dt_s, sp);
  const double speed = sp.velocity_mps.norm();

  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    const bool settled = raw_arrived_ && !(transition_L_m_ > 0.0) &&
                         (f_now - config_.goal_m).norm() <= config_.arrival_tolerance_m &&
                         speed <= config_.arrival_speed_tolerance_mps;
    if (settled) {
      status_ = Status::kArrived;
    } else if (hold_requested_ || speed_factor_ < 1.0) {
      status_ = Status::kHolding;
    } else if (raw_arrived_ || (q_ - config_.goal_m).norm() < arrival_distance_m_) {
      status_ = Status::kArriving;
    } else if ((q_ - config_.start_m).norm() < config_.start_activation_radius_m) {
      status_ = Status::kStarting;
    } else {
      status_ = Status::kCruising;
    }
  }
  sp.status = status_;
  t_s_ += dt_s;
  if (field_.any_moving()) field_.set_time(t_s_);
  // After the clock moved on: a roll-out from here starts from a consistent state (the raw
  // point and the obstacles both at t_s_), so it predicts exactly what step() will do.
  if (field_.any_moving() && !rollout_ && status_ != Status::kFailed && !raw_arrived_)
    recheck_moving(dt_s);
  last_ = sp;
  return sp;
}

}  // namespace coflow::planner
