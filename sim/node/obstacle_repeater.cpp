#include "coflow/sim/node/obstacle_repeater.hpp"

#include <vector>

namespace coflow::sim {

namespace {

class RepeatedObstacles final : public ObstacleRepeater {
 public:
  void sensed(const msg::Obstacle& o) override { sensed_.push_back(o); }

  void repeat(double t_s, ObstacleWriter& w) override {
    constexpr double kObstacleRepeat_s = 1.0;
    if (!sensed_.empty() && t_s - repeated_at_s_ >= kObstacleRepeat_s) {
      repeated_at_s_ = t_s;
      for (const msg::Obstacle& o : sensed_) w.write(o);
    }
  }

 private:
  std::vector<msg::Obstacle> sensed_;  // every obstacle sensed so far
  double repeated_at_s_{0.0};          // [s] sim time of the last repeat
};

class NoRepeats final : public ObstacleRepeater {
 public:
  void sensed(const msg::Obstacle& /*o*/) override {}
  void repeat(double /*t_s*/, ObstacleWriter& /*w*/) override {}
};

}  // namespace

std::unique_ptr<ObstacleRepeater> make_obstacle_repeater(const node::NodeContext& ctx) {
  if (ctx.layout().lockstep()) return std::make_unique<NoRepeats>();
  return std::make_unique<RepeatedObstacles>();
}

}  // namespace coflow::sim
