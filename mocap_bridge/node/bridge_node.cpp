// coflow_mocap_bridge: motion-capture frames (NatNet live or a capture) -> the pose topic,
// stamped with their exposure time on this host's monotonic clock.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "adapter.hpp"
#include "bridge_settings.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/natnet_udp_client.hpp"
#include "coflow/mocap/pose_pipeline.hpp"
#include "coflow/node/node.hpp"

namespace coflow::mocap {

namespace {

int run(node::NodeContext& ctx) {
  BridgeSettings s;
  try {
    s = load_bridge_settings(ctx.config_root(), ctx.scenario().team.agents);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  PosePipeline pipeline(s.convention, s.map);
  dds::Writer<decltype(dds::kMocapPoseTopic)> pose_w(ctx.participant(), dds::kMocapPoseTopic);
  runtime::WallClock clock;
  runtime::RateLimitedLog unknown_log(std::chrono::milliseconds(2000));
  MocapFrame frame;
  PoseArray poses;
  std::uint64_t published = 0;
  std::uint64_t unstamped = 0;
  std::uint64_t last_unknown = 0;
  spdlog::info("bridge: {} source, up axis {}, {} m per unit", s.source,
               s.convention.up_axis == UpAxis::kY ? "y" : "z", s.convention.length_scale_m);
  bool ended = false;
  std::int64_t last_connect_ns = clock.now_ns();
  while (!ctx.stop_requested()) {
    // Until the server has answered (server info carries its clock frequency, without
    // which exposure times are unknown), ask again every second: Motive, or the
    // simulator, may have started after us.
    if (s.natnet != nullptr && !s.natnet->decoder().has_server_info() &&
        clock.now_ns() - last_connect_ns > 1000000000LL) {
      s.natnet->connect();
      last_connect_ns = clock.now_ns();
    }
    const SourceStatus st = s.make_source->next_frame(std::chrono::milliseconds(100), frame);
    if (st == SourceStatus::kTimeout) continue;
    if (st == SourceStatus::kEndOfStream) {
      ended = true;
      break;
    }
    if (st == SourceStatus::kError) {
      spdlog::error("bridge: source failed: {}", s.make_source->describe());
      return 1;
    }
    // Without Motive's clocks (no server info yet) a frame has no exposure time: such a
    // pose would be stamped with its arrival and look fresher than it is. Drop, count.
    if (std::isnan(frame.system_latency_s)) {
      ++unstamped;
      continue;
    }
    const std::size_t n = pipeline.process(frame, poses);
    const std::int64_t now = clock.now_ns();
    for (std::size_t i = 0; i < n; ++i) {
      pose_w.write(adapter::to_msg(poses[i], now));
      ++published;
    }
    if (pipeline.stats().unknown_bodies > last_unknown) {
      last_unknown = pipeline.stats().unknown_bodies;
      unknown_log.warn("bridge: ignoring rigid body " + std::to_string(pipeline.stats().last_unknown_body_id) +
                       " (not mapped to an agent)");
    }
  }
  const SourceCounters c = s.make_source->counters();
  nlohmann::json j;
  j["frames"] = c.frames;
  j["packets"] = c.packets;
  j["rejected_packets"] = c.rejected;
  j["poses_published"] = published;
  j["invalid_poses"] = pipeline.stats().invalid_poses;
  j["unknown_bodies"] = pipeline.stats().unknown_bodies;
  j["dropped_without_exposure_time"] = unstamped;
  j["end"] = ended ? "end of stream" : "stopped";
  node::write_text_file(ctx.out_path("mocap_bridge_summary.json"), j.dump(2));
  spdlog::info("bridge done: {} frames, {} poses published, {} packets rejected", c.frames, published,
               c.rejected);
  return 0;
}

}  // namespace

}  // namespace coflow::mocap

int main(int argc, char** argv) {
  int rc = 0;
  auto ctx = coflow::node::NodeContext::create(argc, argv, "coflow_mocap_bridge", false, rc);
  if (!ctx) return rc;
  try {
    rc = coflow::mocap::run(*ctx);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    rc = 1;
  }
  coflow::runtime::flush_logging();
  return rc;
}
