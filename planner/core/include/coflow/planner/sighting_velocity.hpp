#pragma once
// Velocity of an obstacle from successive sightings, for a source that reports positions
// only (msg::Obstacle.velocity_known false): the least-squares slope of position against
// time over the last kMaxSightings kept sightings. Bad sightings are dropped and counted,
// never an error: a non-finite time or position, a time not after the last kept one, or a
// jump from the last kept one faster than max_speed_mps (a mis-association or a glitch).
// Pure: fixed capacity, no allocation, no clock.

#include <Eigen/Core>
#include <array>

namespace coflow::planner {

class SightingVelocity {
 public:
  static constexpr int kMaxSightings = 16;

  // max_speed_mps: faster jumps are dropped; min_span_s: the kept sightings must span at
  // least this long for an estimate (a short span turns position noise into speed).
  explicit SightingVelocity(double max_speed_mps = 5.0, double min_span_s = 0.2)
      : max_speed_mps_(max_speed_mps), min_span_s_(min_span_s) {}

  // True when kept.
  bool add(double t_s, const Eigen::Vector2d& position_m);
  // The least-squares velocity [m/s] when at least two kept sightings span min_span_s.
  bool estimate(Eigen::Vector2d* velocity_mps) const;
  int kept() const { return count_; }
  int dropped() const { return dropped_; }

 private:
  struct Sighting {
    double t_s{0.0};
    Eigen::Vector2d p_m{0.0, 0.0};
  };
  std::array<Sighting, kMaxSightings> ring_{};
  int head_{0};   // next slot
  int count_{0};  // kept, at most kMaxSightings
  int dropped_{0};
  double max_speed_mps_;
  double min_span_s_;
};

}  // namespace coflow::planner
