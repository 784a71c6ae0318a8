#include "coflow/planner/rrt_star_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "coflow/planner/dubins.hpp"

namespace coflow::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Uniform SE(2) samples from an RNG with a local seed, so that a search does not depend
// on how many OMPL RNGs the process created before it.
class SeededSe2Sampler : public ob::StateSampler {
 public:
  SeededSe2Sampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.uniformReal(b.low[0], b.high[0]));
    s->setY(rng_.uniformReal(b.low[1], b.high[1]));
    s->setYaw(rng_.uniformReal(-M_PI, M_PI));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(std::clamp(n->getX() + rng_.uniformReal(-distance, distance), b.low[0], b.high[0]));
    s->setY(std::clamp(n->getY() + rng_.uniformReal(-distance, distance), b.low[1], b.high[1]));
    s->setYaw(std::remainder(n->getYaw() + rng_.uniformReal(-distance, distance), 2.0 * M_PI));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(std::clamp(rng_.gaussian(m->getX(), stddev), b.low[0], b.high[0]));
    s->setY(std::clamp(rng_.gaussian(m->getY(), stddev), b.low[1], b.high[1]));
    s->setYaw(std::remainder(rng_.gaussian(m->getYaw(), stddev), 2.0 * M_PI));
  }
};

Pose2 pose_of(const ob::State* st) {
  const auto* s = st->as<ob::SE2StateSpace::StateType>();
  return {Eigen::Vector2d(s->getX(), s->getY()), s->getYaw()};
}

void set_pose(ob::State* st, const Pose2& p) {
  auto* s = st->as<ob::SE2StateSpace::StateType>();
  s->setXY(p.p_m.x(), p.p_m.y());
  s->setYaw(std::remainder(p.heading_rad, 2.0 * M_PI));
}

// SE(2) with the forward Dubins length as distance and Dubins curves as interpolation
// (coflow's shortest_dubins: Debian's OMPL 1.5.2 DubinsStateSpace asserts, and so aborts
// the process, on some near-degenerate LSR cases; seen at a few thousand iterations).
class DubinsSpace : public ob::SE2StateSpace {
 public:
  explicit DubinsSpace(double radius_m) : radius_m_(radius_m) { setName("CoflowDubins"); }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  double distance(const ob::State* a, const ob::State* b) const override {
    const DubinsCurve c = shortest_dubins(pose_of(a), pose_of(b), radius_m_);
    return c.valid ? c.total_m() : std::numeric_limits<double>::infinity();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    const Pose2 p0 = pose_of(from);
    const DubinsCurve c = shortest_dubins(p0, pose_of(to), radius_m_);
    if (!c.valid) {
      copyState(state, t < 1.0 ? from : to);
      return;
    }
    set_pose(state, dubins_pose(p0, c, t * c.total_m()));
  }
  double radius_m() const { return radius_m_; }

 private:
  double radius_m_;
};

// Checks states along the Dubins curve every `resolution`, solving the curve once.
class DubinsMotionCheck : public ob::MotionValidator {
 public:
  DubinsMotionCheck(const ob::SpaceInformationPtr& si, double radius_m, double resolution_m)
      : ob::MotionValidator(si), radius_m_(radius_m), resolution_m_(resolution_m) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return checkMotion(s1, s2, unused);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Pose2 p0 = pose_of(s1);
    const DubinsCurve c = shortest_dubins(p0, pose_of(s2), radius_m_);
    if (!c.valid) return false;
    const double len = c.total_m();
    const int n = std::max(1, static_cast<int>(std::ceil(len / resolution_m_)));
    ob::State* probe = si_->allocState();
    bool ok = si_->isValid(s2);
    int last = 0;
    for (int i = 1; ok && i < n; ++i) {
      set_pose(probe, dubins_pose(p0, c, len * i / n));
      ok = si_->isValid(probe);
      if (ok) last = i;
    }
    if (!ok) {
      if (last_valid.first != nullptr)
        set_pose(last_valid.first, dubins_pose(p0, c, len * last / n));
      last_valid.second = static_cast<double>(last) / n;
      ++invalid_;
    } else {
      ++valid_;
    }
    si_->freeState(probe);
    return ok;
  }

 private:
  double radius_m_;
  double resolution_m_;
};

// Exact neighbours with few Dubins solutions: the Dubins length is at least the
// straight distance, so candidates are visited by straight distance and the search stops
// once that exceeds the k-th (or the radius). OMPL's linear structure evaluates the
// distance in every sort comparison (O(n log n) Dubins solutions a query) and its default
// for non-metric spaces falls back to that for k-nearest. Ties break by insertion order:
// deterministic. T is RRTstar::Motion* (a `state` member).
template <typename T>
class DubinsNN : public ompl::NearestNeighborsLinear<T> {
 public:
  T nearest(const T& data) const override {
    std::vector<T> one;
    nearestK(data, 1, one);
    if (one.empty()) throw ompl::Exception("no elements in the nearest-neighbour structure");
    return one.front();
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    search(data, k, std::numeric_limits<double>::infinity(), nbh);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    search(data, this->data_.size(), radius, nbh);
  }

 private:
  void search(const T& data, std::size_t k, double radius, std::vector<T>& nbh) const {
    nbh.clear();
    if (k == 0) return;
    const Pose2 q = pose_of(data->state);
    order_.clear();
    for (std::size_t i = 0; i < this->data_.size(); ++i) {
      const double e = (pose_of(this->data_[i]->state).p_m - q.p_m).norm();
      if (e <= radius) order_.emplace_back(e, i);
    }
    std::sort(order_.begin(), order_.end());
    best_.clear();  // (distance, index), sorted
    for (const auto& [e, i] : order_) {
      if (best_.size() >= k && e > best_.back().first) break;
      const double d = ompl::NearestNeighbors<T>::distFun_(this->data_[i], data);
      if (d > radius) continue;
      const auto at = std::upper_bound(best_.begin(), best_.end(), std::make_pair(d, i));
      best_.insert(at, {d, i});
      if (best_.size() > k) best_.pop_back();
    }
    for (const auto& b : best_) nbh.push_back(this->data_[b.second]);
  }
  mutable std::vector<std::pair<double, std::size_t>> order_;
  mutable std::vector<std::pair<double, std::size_t>> best_;
};

// RRT* whose own RNG (goal bias) has a local seed.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) {
    rng_.setLocalSeed(seed);
  }
};

// OMPL logs through a global handler; a pure core logs nothing. The global seed is set
// once too (every generator a search uses has its own seed anyway).
void quiet_and_seeded(std::uint32_t seed) {
  static bool done = false;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  if (!done) {
    ompl::RNG::setSeed(seed);
    done = true;
  }
}

DubinsSegment advance(const DubinsSegment& seg) {
  const Pose2 end = advance_pose({seg.start_m, seg.heading_rad}, seg.curvature_per_m, seg.length_m);
  DubinsSegment next;
  next.s0_m = seg.s0_m + seg.length_m;
  next.start_m = end.p_m;
  next.heading_rad = end.heading_rad;
  return next;
}

}  // namespace

RrtStarPlanner::RrtStarPlanner(const PlannerConfig& config, const RrtStarConfig& rrt)
    : config_(config), rrt_(rrt) {
  x_ = config_.start_m;
  track_.reset(x_);
  BaselineConfig b;
  b.rrtstar = rrt_;
  if (validate_config(config_) != nullptr || validate_baseline_config(b) != nullptr) {
    fail(FailureReason::kBadConfig, -1);
    return;
  }
  quiet_and_seeded(rrt_.seed);
  hold_.configure(config_);
  profile_ = SpeedProfile::from(config_);
  approach_dir_ = (config_.goal_m - config_.start_m).normalized();
  Pose from;
  from.p = config_.start_m;
  from.heading = std::atan2(approach_dir_.y(), approach_dir_.x());
  if (!search(from)) fail(FailureReason::kNoPathFound, -1);
}

void RrtStarPlanner::fail(FailureReason r, int id) {
  if (status_ == Status::kFailed) return;
  status_ = Status::kFailed;
  failure_ = r;
  failure_id_ = id;
}

double RrtStarPlanner::path_length_m() const {
  return path_.empty() ? 0.0 : path_.back().s0_m + path_.back().length_m;
}

RrtStarPlanner::Pose RrtStarPlanner::pose_at(double s) const {
  Pose out;
  if (path_.empty()) {
    out.p = x_;
    return out;
  }
  if (cursor_ >= path_.size() || path_[cursor_].s0_m > s) cursor_ = 0;
  while (cursor_ + 1 < path_.size() && path_[cursor_ + 1].s0_m <= s) ++cursor_;
  DubinsSegment part = path_[cursor_];
  part.length_m = std::clamp(s - part.s0_m, 0.0, part.length_m);
  const DubinsSegment end = advance(part);
  out.p = end.start_m;
  out.heading = end.heading_rad;
  return out;
}

bool RrtStarPlanner::rest_is_clear(const detail::Circle& c) const {
  const double total = path_length_m();
  const double ds = rrt_.check_resolution_m;
  for (double s = s_m_;; s += ds) {
    const double at = std::min(s, total);
    if ((pose_at(at).p - c.center_m).norm() - c.radius_m < rrt_.clearance_m) return false;
    if (at >= total) return true;
  }
}

bool RrtStarPlanner::search(const Pose& from) {
  ++replans_;
  const std::uint32_t seed = rrt_.seed * 2654435761u + static_cast<std::uint32_t>(replans_);
  const double radius = 1.0 / config_.kappa_max_per_m;
  const Eigen::Vector2d goal = config_.goal_m;
  const double goal_heading = std::atan2(approach_dir_.y(), approach_dir_.x());

  // The last stretch is straight along the approach direction when it is clear and ahead.
  const double straight = profile_.arrival_m + 0.1;
  const Eigen::Vector2d pre_goal = goal - straight * approach_dir_;
  bool use_straight = (from.p - pre_goal).dot(approach_dir_) < -2.0 * radius;
  for (double s = 0.0; use_straight && s <= straight; s += rrt_.check_resolution_m)
    use_straight = obstacles_.clearance_m(pre_goal + s * approach_dir_) >= rrt_.clearance_m;
  const Eigen::Vector2d target = use_straight ? pre_goal : goal;

  auto space = std::make_shared<DubinsSpace>(radius);
  Eigen::Vector2d lo = from.p.cwiseMin(goal).cwiseMin(config_.start_m);
  Eigen::Vector2d hi = from.p.cwiseMax(goal).cwiseMax(config_.start_m);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const detail::Circle& c = obstacles_[i];
    lo = lo.cwiseMin(c.center_m - Eigen::Vector2d::Constant(c.radius_m));
    hi = hi.cwiseMax(c.center_m + Eigen::Vector2d::Constant(c.radius_m));
  }
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x() - rrt_.bounds_margin_m);
  bounds.setLow(1, lo.y() - rrt_.bounds_margin_m);
  bounds.setHigh(0, hi.x() + rrt_.bounds_margin_m);
  bounds.setHigh(1, hi.y() + rrt_.bounds_margin_m);
  space->setBounds(bounds);
  space->setStateSamplerAllocator([seed](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSe2Sampler>(sp, seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const detail::KnownCircles obstacles = obstacles_;
  // The flown path keeps clearance_m at its checked points and may dip a hair below it
  // between them: a search from there must not start in an invalid state.
  const double clearance =
      std::min(rrt_.clearance_m, std::max(0.0, 0.5 * obstacles_.clearance_m(from.p)));
  ob::SpaceInformation* raw_si = si.get();
  si->setStateValidityChecker([raw_si, obstacles, clearance](const ob::State* st) {
    if (!raw_si->satisfiesBounds(st)) return false;
    const auto* s = st->as<ob::SE2StateSpace::StateType>();
    return obstacles.clearance_m(Eigen::Vector2d(s->getX(), s->getY())) >= clearance;
  });
  si->setMotionValidator(std::make_shared<DubinsMotionCheck>(si, radius, rrt_.check_resolution_m));
  si->setup();

  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(from.p.x(), from.p.y());
  start->setYaw(from.heading);
  ob::ScopedState<ob::SE2StateSpace> end(space);
  end->setXY(target.x(), target.y());
  end->setYaw(goal_heading);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, end, 1e-3);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto rrt = std::make_shared<SeededRrtStar>(si, seed ^ 0x9e3779b9u);
  rrt->setNearestNeighbors<DubinsNN>();
  rrt->setRange(rrt_.range_m);
  rrt->setGoalBias(rrt_.goal_bias);
  rrt->setProblemDefinition(pdef);
  rrt->setup();
  for (int round = 0; round < rrt_.max_rounds && !pdef->hasExactSolution(); ++round) {
    ob::IterationTerminationCondition itc(static_cast<unsigned int>(rrt_.iterations));
    rrt->solve(itc);
    iterations_ += itc.getTimesCalled();
  }
  if (!pdef->hasExactSolution()) return false;
  auto* sol = pdef->getSolutionPath()->as<og::PathGeometric>();
  const std::vector<ob::State*>& states = sol->getStates();
  if (states.size() < 2) return false;

  // Greedy shortening: from each kept waypoint, the farthest one a valid curve reaches.
  std::vector<const ob::State*> kept{states.front()};
  for (std::size_t i = 0; i + 1 < states.size();) {
    std::size_t j = states.size() - 1;
    while (j > i + 1 && !si->checkMotion(states[i], states[j])) --j;
    kept.push_back(states[j]);
    i = j;
  }

  std::vector<DubinsSegment> path;
  DubinsSegment cur;
  cur.start_m = from.p;
  cur.heading_rad = from.heading;
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    const DubinsCurve dc = shortest_dubins(pose_of(kept[i]), pose_of(kept[i + 1]), radius);
    if (!dc.valid) return false;
    for (int k = 0; k < 3; ++k) {
      if (!(dc.length_m[k] > 0.0)) continue;
      cur.curvature_per_m = dc.curvature_per_m[k];
      cur.length_m = dc.length_m[k];
      path.push_back(cur);
      cur = advance(cur);
    }
  }
  if (use_straight) {
    cur.curvature_per_m = 0.0;
    cur.length_m = (goal - cur.start_m).norm();
    cur.heading_rad = goal_heading;
    path.push_back(cur);
  }
  if (path.empty()) return false;
  path_ = std::move(path);
  cursor_ = 0;
  s_m_ = 0.0;
  ++changes_;
  return true;
}

bool RrtStarPlanner::add_obstacle(int id, const Eigen::Vector2d& center_m,
                                  double inflated_radius_m) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m)) return false;
  if (!obstacles_.add(id, center_m, inflated_radius_m)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  return take_in(id, center_m, inflated_radius_m);
}

bool RrtStarPlanner::add_moving_obstacle(int id, const Eigen::Vector2d& center_m,
                                         double inflated_radius_m,
                                         const Eigen::Vector2d& velocity_mps) {
  if (obstacles_.contains(id)) return false;
  if (!center_m.allFinite() || !detail::finite_positive(inflated_radius_m) ||
      !velocity_mps.allFinite())
    return false;
  obstacles_.set_time(t_s_);  // the set's clock only runs while something moves
  if (!obstacles_.add_moving(id, center_m, inflated_radius_m, velocity_mps)) {
    fail(FailureReason::kTooManyObstacles, id);
    return true;
  }
  if (status_ == Status::kFailed || landed_) return true;
  if ((x_ - center_m).norm() <= inflated_radius_m) {
    fail(FailureReason::kEnteredObstacle, id);
    return true;
  }
  if (rest_is_clear_of_moving()) return true;
  // A failed search against a moving obstacle keeps the old path: the next check retries.
  search(pose_at(s_m_));
  recheck_s_ = 0.0;
  return true;
}

bool RrtStarPlanner::rest_is_clear_of_moving() const {
  const double total = path_length_m();
  const double ds = rrt_.check_resolution_m;
  const double t0 = obstacles_.time_s();
  for (double s = s_m_;; s += ds) {
    const double at = std::min(s, total);
    const Eigen::Vector2d p = pose_at(at).p;
    const double t = t0 + (at - s_m_) / config_.v_max_mps;
    for (std::size_t i = 0; i < obstacles_.size(); ++i) {
      const detail::Circle& c = obstacles_[i];
      if (c.velocity_mps.isZero(0.0)) continue;
      if ((p - c.center_at(t)).norm() - c.radius_m < rrt_.clearance_m) return false;
    }
    if (at >= total) return true;
  }
}

bool RrtStarPlanner::take_in(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (status_ == Status::kFailed || landed_) return true;
  if ((x_ - center_m).norm() <= inflated_radius_m) {
    fail(FailureReason::kEnteredObstacle, id);
    return true;
  }
  if (rest_is_clear(obstacles_[obstacles_.size() - 1])) return true;
  if (!search(pose_at(s_m_))) fail(FailureReason::kNoPathFound, id);
  return true;
}

Setpoint RrtStarPlanner::step(double dt_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return track_.last();
  const double factor = hold_.advance(dt_s);
  Eigen::Vector2d x_next = x_;
  if (status_ != Status::kFailed && !landed_) {
    const double total = path_length_m();
    const double rem = total - s_m_;
    const double v1 = profile_.speed_mps(t_s_, rem) * factor;
    const double v2 = profile_.speed_mps(t_s_ + 0.5 * dt_s, rem - 0.5 * dt_s * v1) * factor;
    if (rem < profile_.arrival_m && rem <= std::max(v1, v2) * dt_s) {
      s_m_ = total;  // the last step lands on the goal
      landed_ = true;
    } else {
      s_m_ = std::min(total, s_m_ + v2 * dt_s);
    }
    x_next = landed_ ? config_.goal_m : pose_at(s_m_).p;
  }
  t_s_ += dt_s;
  if (obstacles_.any_moving()) {
    obstacles_.set_time(t_s_);
    recheck_s_ += dt_s;
    if (status_ != Status::kFailed && !landed_ && recheck_s_ >= kMovingRecheckS) {
      recheck_s_ = 0.0;
      // pose_at moves its cursor forward only: the path from the next tick's point on.
      if (!rest_is_clear_of_moving()) search(pose_at(s_m_));
    }
  }
  const double to_goal = (x_ - config_.goal_m).norm();
  const double speed = (x_next - x_).norm() / dt_s;
  if (status_ != Status::kFailed && status_ != Status::kArrived) {
    const bool arrived = landed_ && to_goal <= config_.arrival_tolerance_m &&
                         speed <= config_.arrival_speed_tolerance_mps;
    status_ = detail::classify(false, arrived, hold_.active(), path_length_m() - s_m_,
                               profile_.arrival_m, t_s_ < profile_.ramp_s);
  }
  Setpoint sp = track_.advance(x_next, dt_s, status_);
  x_ = x_next;
  return sp;
}

}  // namespace coflow::planner
