#include "coflow/sim/obstacle_sensor.hpp"

namespace coflow::sim {

ObstacleSensor::ObstacleSensor(const std::vector<scenario::Obstacle>& obstacles,
                               double sensing_range_m)
    : obstacles_(obstacles), range_m_(sensing_range_m), seen_(obstacles.size(), 0) {
  queue_.reserve(obstacles.size());
}

void ObstacleSensor::update(std::int64_t time_ns, const Eigen::Vector3d& centroid_m) {
  if (detected_ == static_cast<int>(obstacles_.size())) return;
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    if (seen_[j]) continue;
    const Eigen::Vector2d center = obstacles_[j].center_at(static_cast<double>(time_ns) * 1e-9);
    const double surface = (centroid_m.head<2>() - center).norm() - obstacles_[j].radius_m;
    if (surface > range_m_) continue;
    seen_[j] = 1;
    ++detected_;
    ObstacleDetection d;
    d.id = static_cast<std::uint32_t>(j);
    d.center_m = center;
    d.radius_m = obstacles_[j].radius_m;
    d.velocity_mps = obstacles_[j].velocity_mps;
    d.first_seen_ns = time_ns;
    d.surface_distance_m = surface;
    queue_.push_back(d);  // never beyond the reserved capacity: each obstacle once
  }
}

bool ObstacleSensor::poll(ObstacleDetection& out) {
  if (queue_head_ >= queue_.size()) return false;
  out = queue_[queue_head_++];
  return true;
}

}  // namespace coflow::sim
