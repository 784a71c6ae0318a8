#include "coflow/planner/sighting_velocity.hpp"

#include <cmath>

namespace coflow::planner {

bool SightingVelocity::add(double t_s, const Eigen::Vector2d& position_m) {
  if (!std::isfinite(t_s) || !position_m.allFinite()) {
    ++dropped_;
    return false;
  }
  if (count_ > 0) {
    const Sighting& last = ring_[(head_ + kMaxSightings - 1) % kMaxSightings];
    const double dt = t_s - last.t_s;
    if (!(dt > 0.0) || (position_m - last.p_m).norm() > max_speed_mps_ * dt) {
      ++dropped_;
      return false;
    }
  }
  ring_[head_] = {t_s, position_m};
  head_ = (head_ + 1) % kMaxSightings;
  if (count_ < kMaxSightings) ++count_;
  return true;
}

bool SightingVelocity::estimate(Eigen::Vector2d* velocity_mps) const {
  if (count_ < 2) return false;
  const int first = (head_ + kMaxSightings - count_) % kMaxSightings;
  const int last = (head_ + kMaxSightings - 1) % kMaxSightings;
  if (!(ring_[last].t_s - ring_[first].t_s >= min_span_s_)) return false;
  // Centred sums, relative to the first sighting (keeps large clock values exact enough).
  const double t0 = ring_[first].t_s;
  double t_mean = 0.0;
  Eigen::Vector2d p_mean = Eigen::Vector2d::Zero();
  for (int k = 0; k < count_; ++k) {
    const Sighting& s = ring_[(first + k) % kMaxSightings];
    t_mean += s.t_s - t0;
    p_mean += s.p_m;
  }
  t_mean /= count_;
  p_mean /= count_;
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (int k = 0; k < count_; ++k) {
    const Sighting& s = ring_[(first + k) % kMaxSightings];
    const double dt = s.t_s - t0 - t_mean;
    stt += dt * dt;
    stp += dt * (s.p_m - p_mean);
  }
  if (!(stt > 0.0)) return false;
  if (velocity_mps != nullptr) *velocity_mps = stp / stt;
  return true;
}

}  // namespace coflow::planner
