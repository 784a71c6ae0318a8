#include "coflow/mocap/node/bridge_node.hpp"

#include <cmath>

#include "coflow/mocap/natnet_udp_client.hpp"
#include "coflow/mocap/node/adapter.hpp"

namespace coflow::mocap {

BridgeNode::BridgeNode(node::NodeContext& ctx)
    : ctx_(ctx),
      s_(load_bridge_settings(ctx.config_root(), ctx.scenario().team.agents)),
      pipeline_(s_.convention, s_.map),
      pose_w_(dds::instance_writers(ctx.participant(), dds::kMocapPoseTopic, 0,
                                    ctx.scenario().team.agents)),
      last_connect_ns_(clock_.now_ns()),
      replay_clock_(make_replay_clock(ctx)),
      pacer_(s_.replay_rate) {
  if (s_.natnet == nullptr) {
    clock_r_ = std::make_unique<dds::Reader<decltype(dds::kClockTopic)>>(
        ctx.participant(), dds::kClockTopic, &ctx.waiter());
  }
  spdlog::info("bridge: {} source, up axis {}, {} m per unit", s_.source,
               s_.convention.up_axis == UpAxis::kY ? "y" : "z", s_.convention.length_scale_m);
}

int BridgeNode::run() {
  const bool ended = s_.natnet != nullptr ? run_live() : run_replay();
  if (!ended && !ctx_.stop_requested() && s_.natnet != nullptr) return 1;  // the source failed
  node::write_text_file(ctx_.out_path("mocap_bridge_summary.json"),
                        summary(replay_ended_ || ended).dump(2));
  const SourceCounters c = s_.make_source->counters();
  spdlog::info("bridge done: {} frames, {} poses published, {} packets rejected", c.frames,
               published_, c.rejected);
  return 0;
}

// A live NatNet stream: every frame as it comes.
bool BridgeNode::run_live() {
  while (!ctx_.stop_requested()) {
    reconnect_if_unanswered();
    const SourceStatus st = s_.make_source->next_frame(std::chrono::milliseconds(100), frame_);
    if (st == SourceStatus::kTimeout) continue;
    if (st == SourceStatus::kEndOfStream) return true;
    if (st == SourceStatus::kError) {
      spdlog::error("bridge: source failed: {}", s_.make_source->describe());
      return false;
    }
    publish(frame_);
  }
  return false;
}

bool BridgeNode::take_clock() {
  bool finished = false;
  while (clock_r_->take(tick_)) {
    if (!have_tick_) first_tick_wall_ns_ = clock_.now_ns();
    have_tick_ = true;
    finished = finished || tick_.finished();
  }
  return finished;
}

std::int64_t BridgeNode::run_now_ns() const { return replay_clock_->now_ns(have_tick_, tick_); }

// A recording: each frame when the run's clock reaches its time.
bool BridgeNode::run_replay() {
  dds::Waiter& w = ctx_.waiter();
  // On the wall clock with no simulator (a rehearsal on hardware), the replay starts at once.
  replay_clock_->await_simulator(ctx_, *clock_r_);
  const bool have_sim = clock_r_->matched() > 0;
  bool pending = false;
  std::int64_t due_ns = 0;
  while (!ctx_.stop_requested()) {
    const auto seen = w.generation();
    if (take_clock()) return true;  // the run is over
    if (!pacer_.started() && (have_tick_ || !have_sim)) {
      pacer_.start(replay_clock_->start_ns(have_tick_, first_tick_wall_ns_));
    }
    if (pacer_.started() && !pending && !replay_ended_) {
      const SourceStatus st = s_.make_source->next_frame(std::chrono::milliseconds(0), frame_);
      if (st == SourceStatus::kFrame) {
        pending = true;
        due_ns = pacer_.due_ns(frame_.exposure_time_ns);
      } else if (st != SourceStatus::kTimeout) {
        replay_ended_ = true;
        spdlog::info("bridge: the recording ended after {} frames; its poses go stale now",
                     s_.make_source->counters().frames);
      }
    }
    if (pending && run_now_ns() >= due_ns) {
      // Stamped on the run's clock: exposed when due, as if Motive had just seen it.
      frame_.exposure_time_ns = due_ns;
      publish(frame_);
      pending = false;
      continue;
    }
    replay_clock_->wait(w, seen, pending, due_ns);
  }
  return false;
}

// Until the server has answered (its server info carries the clock frequency, without
// which exposure times are unknown), ask again every second: Motive, or the simulator,
// may have started after us.
void BridgeNode::reconnect_if_unanswered() {
  if (s_.natnet == nullptr || s_.natnet->decoder().has_server_info()) return;
  if (clock_.now_ns() - last_connect_ns_ <= 1000000000LL) return;
  s_.natnet->connect();
  last_connect_ns_ = clock_.now_ns();
}

void BridgeNode::publish(const MocapFrame& frame) {
  // Without Motive's clocks (no server info yet) a frame has no exposure time: such a
  // pose would be stamped with its arrival and look fresher than it is. Drop, count.
  if (std::isnan(frame.system_latency_s)) {
    ++unstamped_;
    return;
  }
  const std::size_t n = pipeline_.process(frame, poses_);
  const std::int64_t now = s_.natnet != nullptr ? clock_.now_ns() : run_now_ns();
  for (std::size_t i = 0; i < n; ++i) {
    const msg::MocapPose pose = adapter::to_msg(poses_[i], now);
    if (pose.body_id() >= pose_w_.size()) continue;  // the body map allows 0..N only
    pose_w_[pose.body_id()]->write(pose);
    ++published_;
  }
  if (pipeline_.stats().unknown_bodies > last_unknown_) {
    last_unknown_ = pipeline_.stats().unknown_bodies;
    unknown_log_.warn("bridge: ignoring rigid body " +
                      std::to_string(pipeline_.stats().last_unknown_body_id) +
                      " (not mapped to an agent)");
  }
}

nlohmann::json BridgeNode::summary(bool ended) const {
  const SourceCounters c = s_.make_source->counters();
  nlohmann::json j;
  j["frames"] = c.frames;
  j["packets"] = c.packets;
  j["rejected_packets"] = c.rejected;
  j["poses_published"] = published_;
  j["invalid_poses"] = pipeline_.stats().invalid_poses;
  j["unknown_bodies"] = pipeline_.stats().unknown_bodies;
  j["dropped_without_exposure_time"] = unstamped_;
  j["end"] = ended ? "end of stream" : "stopped";
  if (s_.natnet == nullptr) j["replay_rate"] = s_.replay_rate;
  return j;
}

}  // namespace coflow::mocap
