#pragma once
// Whether the simulator writes the obstacles it has sensed again, picked once from the run
// layout (run_layout.hpp):
//   RepeatedObstacles (wall clock): every obstacle sensed so far again, every second. Reliable
//     delivery repairs a lost sample, yet at 20 % loss over the air one planner never got the
//     first obstacle in 120 s and the team flew into it (1 flight of 3, multi_obstacle_k35);
//     the planner takes a repeat as known.
//   NoRepeats (lockstep): each is written once (its tick waits for every answer).
#include <memory>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"

namespace coflow::sim {

using ObstacleWriter = dds::Writer<decltype(dds::kObstacleTopic)>;

class ObstacleRepeater {
 public:
  virtual ~ObstacleRepeater() = default;
  // An obstacle just sensed (and written once by the tick).
  virtual void sensed(const msg::Obstacle& o) = 0;
  // At sim time `t_s`, after this tick's new ones: those sensed so far again, when due.
  virtual void repeat(double t_s, ObstacleWriter& w) = 0;
};

std::unique_ptr<ObstacleRepeater> make_obstacle_repeater(const node::NodeContext& ctx);

}  // namespace coflow::sim
