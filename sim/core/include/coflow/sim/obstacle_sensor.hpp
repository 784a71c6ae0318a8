#pragma once
// The leader's obstacle sensing: obstacle j is reported once, the first time the payload
// centroid comes within sensing_range of its physical surface (horizontal distance to
// the cylinder axis minus its radius). A moving obstacle (constant velocity, scenario time
// = sim time) is sensed where it is at that time, and reported with its velocity.

#include <vector>

#include "coflow/scenario/scenario.hpp"
#include "coflow/sim/types.hpp"

namespace coflow::sim {

class ObstacleSensor {
 public:
  ObstacleSensor(const std::vector<scenario::Obstacle>& obstacles, double sensing_range_m);
  void update(std::int64_t time_ns, const Eigen::Vector3d& centroid_m);
  bool poll(ObstacleDetection& out);
  int detected_count() const { return detected_; }

 private:
  std::vector<scenario::Obstacle> obstacles_;
  double range_m_;
  std::vector<char> seen_;
  std::vector<ObstacleDetection> queue_;  // capacity = obstacle count, reserved once
  std::size_t queue_head_{0};
  int detected_{0};
};

}  // namespace coflow::sim
