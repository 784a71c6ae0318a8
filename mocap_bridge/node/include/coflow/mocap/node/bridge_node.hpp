#pragma once
// coflow_mocap_bridge: motion-capture frames (NatNet live, or a recorded capture) -> the
// pose topic, stamped with their exposure time on the run's clock. A live source drives it:
// a frame is published as soon as it is there. A recording is replayed at its own pace
// (mocap.replay_rate): each frame when the run's clock reaches it (sim time in lockstep,
// from the simulator's first tick on the wall clock), and the bridge stays up after the
// recording ends, so that the run goes on (its poses then go stale: the failsafe's call).
#include <memory>
#include <nlohmann/json.hpp>

#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/node/bridge_settings.hpp"
#include "coflow/mocap/node/replay_clock.hpp"
#include "coflow/mocap/pose_pipeline.hpp"
#include "coflow/mocap/replay_pacer.hpp"
#include "coflow/node/context.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/process.hpp"

namespace coflow::mocap {

class BridgeNode {
 public:
  explicit BridgeNode(node::NodeContext& ctx);
  int run();

 private:
  bool run_live();
  bool run_replay();
  // The run's time now (replay_clock.hpp).
  std::int64_t run_now_ns() const;
  bool take_clock();  // true when the run is over
  void reconnect_if_unanswered();
  void publish(const MocapFrame& frame);
  nlohmann::json summary(bool ended) const;

  node::NodeContext& ctx_;
  BridgeSettings s_;
  PosePipeline pipeline_;
  // Per body (topics.hpp): element b is body b, 0 the payload .. N.
  std::vector<std::unique_ptr<dds::Writer<decltype(dds::kMocapPoseTopic)>>> pose_w_;
  runtime::WallClock clock_;
  runtime::RateLimitedLog unknown_log_{std::chrono::milliseconds(2000)};
  MocapFrame frame_;
  PoseArray poses_;
  std::uint64_t published_{0}, unstamped_{0}, last_unknown_{0};
  std::int64_t last_connect_ns_;
  // Replays: the run's clock (ticks, and how the replay keeps pace with them) and the pace.
  std::unique_ptr<dds::Reader<decltype(dds::kClockTopic)>> clock_r_;
  msg::Clock tick_;
  bool have_tick_{false};
  std::int64_t first_tick_wall_ns_{0};
  std::unique_ptr<ReplayClock> replay_clock_;
  ReplayPacer pacer_;
  bool replay_ended_{false};
};

}  // namespace coflow::mocap
