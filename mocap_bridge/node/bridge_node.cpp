// coflow_mocap_bridge: motion-capture frames (NatNet live or a capture) -> the pose topic,
// stamped with their exposure time on this host's monotonic clock.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bridge_settings.hpp"
#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/natnet_udp_client.hpp"
#include "coflow/mocap/pose_pipeline.hpp"
#include "coflow/node/node.hpp"

namespace coflow::mocap {

namespace {

msg::MocapPose to_msg(const BodyPose& p, std::int64_t now_ns) {
  msg::MocapPose m;
  m.body_id(static_cast<std::uint32_t>(p.agent_id));
  m.frame_number(static_cast<std::uint64_t>(p.frame_number));
  m.exposure_time_ns(static_cast<std::uint64_t>(p.exposure_time_ns));
  m.sample_time_ns(static_cast<std::uint64_t>(now_ns));
  // Exposure -> publication on this host (Motive's system latency plus transit and us).
  m.latency_s(std::max(0.0, 1e-9 * static_cast<double>(now_ns - p.exposure_time_ns)));
  m.position_m().x(p.position_m.x());
  m.position_m().y(p.position_m.y());
  m.position_m().z(p.position_m.z());
  m.orientation().w(p.orientation.w());
  m.orientation().x(p.orientation.x());
  m.orientation().y(p.orientation.y());
  m.orientation().z(p.orientation.z());
  m.valid(p.valid);
  return m;
}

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
      pose_w.write(to_msg(poses[i], now));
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
