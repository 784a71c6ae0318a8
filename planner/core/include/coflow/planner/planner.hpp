#pragma once
// The leader planner (paper Sec. III-B, Alg. 1): steps the desired centroid x_c^d along
// a streamline of the flow field, replans with VCC when an obstacle becomes known, and
// filters the result (25) into the flown setpoint x_c^f.
//
// Real-time use: construct once, call add_obstacle() whenever the sensing side reports
// one (it runs the VCC replan there), and step(dt_s) once per control tick. step() costs
// O(known obstacles), allocates nothing and never throws; errors are a Status.

#include <Eigen/Core>
#include <cstddef>

#include "coflow/planner/config.hpp"
#include "coflow/planner/filter.hpp"
#include "coflow/planner/flow_field.hpp"

namespace coflow::planner {

enum class Status {
  kStarting,  // within the start activation region (h_s)
  kCruising,
  kArriving,  // braking on the finite-time arrival profile, or the filter settling
  kArrived,   // filtered centroid within arrival_tolerance_m of the goal, at rest
  kHolding,   // the team asked to hold: braking along the path, or at rest on it
  kFailed,    // see failure(); the setpoint comes to rest where it is
};

enum class FailureReason {
  kNone,
  kNoFeasibleStreamline,  // VCC found no streamline within kappa_max and clearance
  kStalled,               // stuck at a stagnation point (goal unreachable)
  kEnteredObstacle,       // the desired centroid is inside an inflated obstacle
  kTooManyObstacles,      // more than kMaxObstacles known
  kBadConfig,             // PlannerConfig out of range (see validate_config)
  kNoPathFound,           // a baseline found no collision-free path (RRT*; never Planner)
};

const char* to_string(Status s);
const char* to_string(FailureReason r);

// Returns nullptr when the config is usable, else the name of the first bad field.
const char* validate_config(const PlannerConfig& c);

// One control tick of the flown (filtered) centroid path.
struct Setpoint {
  double t_s{0.0};                              // [s] since the start
  Eigen::Vector2d position_m{0.0, 0.0};         // [m; world xy] x_c^f
  Eigen::Vector2d velocity_mps{0.0, 0.0};       // [m/s] (x_f[k+1] - x_f[k]) / dt
  Eigen::Vector2d acceleration_mps2{0.0, 0.0};  // [m/s^2] backward difference of velocity
  Eigen::Vector2d jerk_mps3{0.0, 0.0};          // [m/s^3] backward difference of acceleration
  double kappa_per_m{0.0};                      // [1/m] signed curvature of x_c^f
  Status status{Status::kStarting};
};

// The finite differences every planner forms its setpoints with (Planner::step and the
// baselines): velocity (x[k+1] - x[k]) / dt, acceleration and jerk backward differences,
// kappa = (v x a) / |v|^3.
class SetpointDifferences {
 public:
  void reset() { *this = SetpointDifferences{}; }
  // Fills `sp`'s velocity, acceleration, jerk and curvature for the tick from `x_now_m` to
  // `x_next_m` (dt_s > 0).
  void fill(const Eigen::Vector2d& x_now_m, const Eigen::Vector2d& x_next_m, double dt_s,
            Setpoint& sp);
  double last_speed_mps() const { return v_prev_mps_.norm(); }

 private:
  Eigen::Vector2d v_prev_mps_{0.0, 0.0};
  Eigen::Vector2d a_prev_mps2_{0.0, 0.0};
};

// Result of the VCC search (Alg. 1) for one newly known obstacle.
struct VccDecision {
  bool feasible{false};
  double offset_m{0.0};               // [m] lateral shift of the entry waypoint (>= 0)
  int side{1};                        // +1: passes left of the obstacle->goal axis
  Eigen::Vector2d entry_m{0.0, 0.0};  // [m] x_in: where the new streamline starts
  double transition_m{0.0};           // [m] arc length of the blend onto it
  Eigen::Vector2d rate0_m{0.0, 0.0};  // [m] initial offset rate (keeps the heading)
  double raw_max_kappa_per_m{0.0};    // [1/m] along the new streamline (roll-out)
  double flown_max_kappa_per_m{0.0};  // [1/m] along the filtered roll-out
  double flown_min_clearance_m{0.0};  // [m] along the filtered roll-out
  int candidates{0};                  // streamlines tried
};

// Summary of a streamline roll-out (Alg. 1 lines 8-9).
struct StreamlineTrace {
  bool passed{false};           // got past the obstacle (false: stalled or too long)
  double max_kappa_per_m{0.0};  // [1/m] max |kappa| along it
  double min_clearance_m{0.0};  // [m] to the nearest inflated surface
  double length_m{0.0};         // [m] arc length traced
};

// Rolls the streamline out from x_m until it is 2 r past obstacle `index` (or reaches
// the goal's fade disc), with arc-length step ds_m.
StreamlineTrace trace_streamline(const FlowField& field, const Eigen::Vector2d& x_m,
                                 std::size_t index, double ds_m);

class Planner {
 public:
  explicit Planner(const PlannerConfig& config);

  // A newly sensed obstacle (inflated radius). Returns true when it was new. Runs the
  // VCC replan from the current state; may set kFailed.
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m);
  // A newly sensed obstacle moving at constant velocity_mps, centre center_m now (at
  // time_s()). The planner inflates it further by moving_margin_m() and moves it with
  // its clock (docs/planner.md, "Moving obstacles"). A zero velocity is add_obstacle().
  bool add_moving_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                           const Eigen::Vector2d& velocity_mps);
  // [m] extra radius of an obstacle moving at velocity_mps: |u| (W/2 + alpha) margin.
  double moving_margin_m(const Eigen::Vector2d& velocity_mps) const;

  // Advances one tick and returns the setpoint at the tick's start time.
  // A non-finite or non-positive dt_s returns the last setpoint unchanged.
  Setpoint step(double dt_s);

  // Hold (the team reports a failsafe): the speed along the streamline ramps to zero and,
  // on release, back, each over 1.5 v_max / max_accel (a smoothstep, so the braking stays
  // within max_accel); the path itself is unchanged.
  void set_hold(bool hold) { hold_requested_ = hold; }
  bool hold_requested() const { return hold_requested_; }
  double speed_factor() const { return speed_factor_; }  // 1: free, 0: at rest

  // VCC search from the current state for known obstacle `index` (does not change state).
  VccDecision vcc_search(std::size_t index) const;

  const Eigen::Vector2d& desired_position_m() const { return q_; }  // x_c^d (raw)
  const Eigen::Vector2d& filtered_position_m() const { return filter_.output(); }
  Status status() const { return status_; }
  FailureReason failure() const { return failure_; }
  int failure_obstacle_id() const { return failure_id_; }
  int replans() const { return replans_; }            // VCC searches run
  int streamline_changes() const { return shifts_; }  // of which moved the streamline
  const VccDecision& last_decision() const { return last_decision_; }  // of the last replan
  const FlowField& field() const { return field_; }
  const PlannerConfig& config() const { return config_; }
  double arrival_distance_m() const { return arrival_distance_m_; }
  double time_s() const { return t_s_; }

 private:
  // Raw speed along the field direction at the flow point p.
  Eigen::Vector2d flow_velocity(const Eigen::Vector2d& p) const;
  void apply(const VccDecision& d);
  void advance_raw(double dt_s);
  VccDecision search_side(std::size_t index, const Eigen::Vector2d& shift_dir, VccDecision d) const;
  Eigen::Vector2d blend_point(const Eigen::Vector2d& p, double sigma) const;
  void fail(FailureReason r, int id);
  // Moving obstacles: pushes the raw step out so that no clearance shrinks faster than
  // moving_barrier_rate_per_s allows; within v_max.
  void keep_out(double dt_s, Eigen::Vector2d& p_next, Eigen::Vector2d& q_next) const;
  // Moving obstacles: checks the flown path every moving_recheck_s, replans when it fails.
  void recheck_moving(double dt_s);
  // After the field took obstacle `id` in: the entry check and the VCC replan.
  bool take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m);
  // Steps a copy with decision d applied and checks the flown path (filtered).
  enum class Verdict { kOk, kKappa, kClearance, kFailed };
  // stop_at_kappa false: runs on past a curvature excess (the verdict stays kKappa) so
  // that d.flown_max_kappa_per_m is the roll-out's maximum.
  Verdict verify(VccDecision& d, std::size_t index, bool stop_at_kappa = true) const;
  // No feasible streamline against moving obstacle `index`: the blend onto the current
  // streamline that turns the flown path least (transition_m 0: none keeps clearance).
  VccDecision vcc_fallback(std::size_t index) const;

  PlannerConfig config_;
  FlowField field_;
  TrajectoryFilter filter_;
  double arrival_distance_m_{1.0};

  Eigen::Vector2d q_{0.0, 0.0};          // raw desired centroid x_c^d = p + offset
  Eigen::Vector2d p_{0.0, 0.0};          // flow point on the current streamline
  Eigen::Vector2d offset0_m_{0.0, 0.0};  // offset at the start of the transition
  Eigen::Vector2d rate0_m_{0.0, 0.0};    // [m per unit sigma] offset rate at its start
  Eigen::Vector2d raw_dir_{0.0, 0.0};    // unit direction of the last raw step (0 at rest)
  double transition_sigma_{0.0};         // progress of the blend in [0, 1]
  double transition_L_m_{0.0};           // [m] blend length along the new streamline; 0: none
  bool raw_arrived_{false};
  bool hold_requested_{false};
  double hold_phase_{0.0};    // 0: free .. 1: stopped, ramped in step()
  double speed_factor_{1.0};  // 1 - smoothstep(hold_phase_)
  bool moved_{false};         // the raw point has left the start

  SetpointDifferences differences_;  // of the filtered path
  double t_s_{0.0};
  double stall_s_{0.0};
  Setpoint last_{};
  Status status_{Status::kStarting};
  FailureReason failure_{FailureReason::kNone};
  int failure_id_{-1};
  int replans_{0};
  int shifts_{0};
  VccDecision last_decision_{};
  bool rollout_{false};    // a scratch copy inside verify()
  double recheck_s_{0.0};  // [s] since the last check of the path against moving obstacles
};

}  // namespace coflow::planner
