#pragma once
// The online centroid planner as the planner process drives it: obstacles in as they are
// sensed, one setpoint out per control tick, a hold for the team's failsafe. Implemented
// by HpfPlanner (the paper's method: Planner, unchanged) and by the baselines of
// planner/baselines (DMP, APF, RRT*, the paper's equations as printed), built by
// make_planner() (coflow/planner/factory.hpp) from the scenario's `planner: {method: ...}`.
//
// Contract for every implementation: pure (no clock, no I/O, no logging); step() never
// throws and returns the setpoint at the tick's start time (position now, velocity
// (x[k+1] - x[k]) / dt, acceleration its backward difference, kappa from those), as
// Planner::step does; errors are Status::kFailed plus failure().

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "coflow/planner/config.hpp"
#include "coflow/planner/planner.hpp"

namespace coflow::planner {

enum class Method {
  kHpf,         // the paper's method (Planner): harmonic potential flow + VCC + filter
  kDmp,         // dynamic movement primitive with obstacle coupling (the paper's baseline)
  kApf,         // Khatib's artificial potential field, speed-capped
  kRrtStar,     // OMPL RRT* on Dubins curves, time-parametrised, replanning
  kHpfPrinted,  // the paper's equations exactly as printed (negative control)
};

inline constexpr Method kAllMethods[] = {Method::kHpf, Method::kDmp, Method::kApf, Method::kRrtStar,
                                         Method::kHpfPrinted};

// "hpf", "dmp", "apf", "rrtstar", "hpf_printed" (the `planner: method` values).
const char* to_string(Method m);
// Parses a `planner: method` value; false when unknown.
bool parse_method(const std::string& text, Method* out);
// "hpf, dmp, apf, rrtstar, hpf_printed" (for error messages).
const char* method_choices();

class CentroidPlanner {
 public:
  virtual ~CentroidPlanner() = default;

  // The method's name (to_string of its Method).
  virtual const char* name() const = 0;
  // A newly sensed obstacle (inflated radius). True when it was new. May replan.
  virtual bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) = 0;
  // A newly sensed obstacle moving at constant velocity_mps, centre center_m now (at the
  // next step's start). Methods that model motion (hpf, apf, rrtstar) override it; the
  // others take it in as a static obstacle where it is now.
  virtual bool add_moving_obstacle(int id, const Eigen::Vector2d& center_m,
                                   double inflated_radius_m,
                                   const Eigen::Vector2d& /*velocity_mps*/) {
    return add_obstacle(id, center_m, inflated_radius_m);
  }
  // One control tick. A non-finite or non-positive dt_s returns the last setpoint.
  virtual Setpoint step(double dt_s) = 0;
  // Hold (the team's failsafe): the speed along the path ramps to zero, and back on release.
  virtual void set_hold(bool hold) = 0;
  virtual bool hold_requested() const = 0;

  virtual Status status() const = 0;
  virtual FailureReason failure() const = 0;
  virtual int failure_obstacle_id() const = 0;  // -1 when none
  // Replans run (hpf: VCC searches; RRT*: tree searches, the initial one included;
  // DMP, APF: obstacles taken into the law while moving).
  virtual int replans() const = 0;
  // Of which changed the path (hpf: moved to another streamline; RRT*: new path).
  virtual int streamline_changes() const = 0;
  // The point sensing is measured from (hpf: the raw desired centroid x_c^d).
  virtual const Eigen::Vector2d& desired_position_m() const = 0;
  virtual std::size_t known_obstacles() const = 0;
  // A copy of the whole state, which steps on exactly as this one (a standby's forecast,
  // decided_planner.hpp); nullptr when the method's state cannot be copied.
  virtual std::unique_ptr<CentroidPlanner> clone() const { return nullptr; }
};

// The paper's method behind the interface: forwards every call to Planner, so its
// output is exactly Planner's (a test checks it bit for bit).
class HpfPlanner final : public CentroidPlanner {
 public:
  explicit HpfPlanner(const PlannerConfig& config) : planner_(config) {}

  const char* name() const override { return to_string(Method::kHpf); }
  bool add_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) override {
    return planner_.add_obstacle(id, center_m, inflated_radius_m);
  }
  bool add_moving_obstacle(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                           const Eigen::Vector2d& velocity_mps) override {
    return planner_.add_moving_obstacle(id, center_m, inflated_radius_m, velocity_mps);
  }
  Setpoint step(double dt_s) override { return planner_.step(dt_s); }
  void set_hold(bool hold) override { planner_.set_hold(hold); }
  bool hold_requested() const override { return planner_.hold_requested(); }
  Status status() const override { return planner_.status(); }
  FailureReason failure() const override { return planner_.failure(); }
  int failure_obstacle_id() const override { return planner_.failure_obstacle_id(); }
  int replans() const override { return planner_.replans(); }
  int streamline_changes() const override { return planner_.streamline_changes(); }
  const Eigen::Vector2d& desired_position_m() const override {
    return planner_.desired_position_m();
  }
  std::size_t known_obstacles() const override { return planner_.field().size(); }
  std::unique_ptr<CentroidPlanner> clone() const override {
    return std::make_unique<HpfPlanner>(*this);
  }

  const Planner& planner() const { return planner_; }

 private:
  Planner planner_;
};

}  // namespace coflow::planner
