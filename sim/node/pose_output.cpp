#include "coflow/sim/node/pose_output.hpp"

#include <array>
#include <vector>

#include "coflow/dds/eigen.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/frame_convention.hpp"
#include "coflow/mocap/natnet_emitter.hpp"
#include "coflow/mocap/natnet_types.hpp"
#include "coflow/mocap/natnet_udp_sender.hpp"
#include "coflow/sim/node/adapter.hpp"

namespace coflow::sim {

namespace {

// The simulator is the motion capture: bodies 0 (the payload) .. N, each on its own topic.
// Lockstep: each pose stamped on the run's clock, as the cameras took it; on the stand none
// (lockstep agents fly the onboard state: no poses to keep fresh).
class TopicPoses : public PoseOutput {
 public:
  TopicPoses(node::NodeContext& ctx, int agents)
      : writers_(dds::instance_writers(ctx.participant(), dds::kMocapPoseTopic, 0, agents)) {}

  void frame(const MocapFrame& frame) override {
    for (int b = 0; b < frame.body_count; ++b) {
      msg::MocapPose pose = adapter::to_msg(frame, frame.samples[static_cast<std::size_t>(b)]);
      stamp(frame, pose);
      write(pose);
    }
  }

 protected:
  virtual void stamp(const MocapFrame& /*frame*/, msg::MocapPose& /*pose*/) const {}
  void write(const msg::MocapPose& pose) {
    if (pose.body_id() < writers_.size()) writers_[pose.body_id()]->write(pose);
  }

 private:
  std::vector<std::unique_ptr<dds::Writer<decltype(dds::kMocapPoseTopic)>>> writers_;
};

// Wall clock: each pose stamped on CLOCK_MONOTONIC like the bridge's, so that every process can
// measure the pipeline from this publication; on the stand the resting team's, kept fresh.
class WallTopicPoses final : public TopicPoses {
 public:
  using TopicPoses::TopicPoses;

  void standing(const Simulator& sim, std::uint64_t k) override {
    const std::int64_t now_ns = runtime::WallClock().now_ns();
    for (int b = 0; b <= sim.agent_count(); ++b) {
      const RigidBodyState& body = b == 0 ? sim.payload() : sim.agent(b).body;
      msg::MocapPose pose;
      pose.body_id(static_cast<std::uint32_t>(b));
      pose.frame_number(k);
      pose.exposure_time_ns(static_cast<std::uint64_t>(now_ns));
      pose.sample_time_ns(static_cast<std::uint64_t>(now_ns));
      pose.position_m(dds::to_msg(body.position_m));
      pose.orientation(dds::to_msg(body.orientation.normalized()));
      pose.valid(true);
      write(pose);
    }
  }

 private:
  void stamp(const MocapFrame& frame, msg::MocapPose& pose) const override {
    const std::int64_t now_ns = runtime::WallClock().now_ns();
    pose.sample_time_ns(static_cast<std::uint64_t>(now_ns));
    pose.exposure_time_ns(
        static_cast<std::uint64_t>(now_ns - static_cast<std::int64_t>(frame.latency_s * 1e9)));
  }
};

// The hardware path in rehearsal: NatNet on loopback, like Motive, for coflow_mocap_bridge.
class NatNetPoses final : public PoseOutput {
 public:
  explicit NatNetPoses(const NatNetEmitterSettings& s) {
    mocap::NatNetSenderConfig nc;
    nc.command_port = s.command_port;
    nc.data_address = "127.0.0.1";
    nc.data_port = s.data_port;
    tx_ = std::make_unique<mocap::NatNetUdpSender>(nc);
    mocap::FrameConvention fc;
    fc.up_axis = s.up_axis_z ? mocap::UpAxis::kZ : mocap::UpAxis::kY;
    convention_ = std::make_unique<mocap::FrameConverter>(fc);
    spdlog::info("NatNet: streaming to 127.0.0.1:{}, commands on {}", nc.data_port,
                 nc.command_port);
  }

  void frame(const MocapFrame& frame) override {
    // Bodies 1..N (the payload, body 0, is not a rigid body of Motive's here).
    std::size_t m = 0;
    for (int b = 1; b < frame.body_count && m < poses_.size(); ++b, ++m) {
      const MocapSample& smp = frame.samples[static_cast<std::size_t>(b)];
      poses_[m] = {static_cast<std::int32_t>(smp.body_id), smp.position_m, smp.orientation,
                   smp.valid};
    }
    const mocap::EmitterTiming timing =
        mocap::emitter_timing(tx_->ticks_now(), tx_->clock_hz(), frame.latency_s,
                              1e-9 * static_cast<double>(frame.exposure_time_ns));
    mocap::fill_natnet_frame(poses_.data(), m, *convention_,
                             static_cast<std::int32_t>(frame.frame_number), timing, natnet_);
    tx_->send_frame(natnet_);
  }

  void service() override { tx_->service_commands(); }

 private:
  std::unique_ptr<mocap::NatNetUdpSender> tx_;
  std::unique_ptr<mocap::FrameConverter> convention_;
  mocap::NatNetFrame natnet_;
  std::array<mocap::EmitterPose, kMaxAgents> poses_{};
};

// The bridge's poses come from a recording or a real Motive: the cameras' frames go nowhere.
class NoPoses final : public PoseOutput {
 public:
  void frame(const MocapFrame& /*frame*/) override {}
};

}  // namespace

std::unique_ptr<PoseOutput> make_pose_output(node::NodeContext& ctx, const SimSettings& settings,
                                             int agents) {
  const config::RunLayout& l = ctx.layout();
  if (!l.uses_mocap_bridge()) {
    if (l.lockstep()) return std::make_unique<TopicPoses>(ctx, agents);
    return std::make_unique<WallTopicPoses>(ctx, agents);
  }
  if (l.simulator_emits_natnet) return std::make_unique<NatNetPoses>(settings.natnet);
  return std::make_unique<NoPoses>();
}

}  // namespace coflow::sim
