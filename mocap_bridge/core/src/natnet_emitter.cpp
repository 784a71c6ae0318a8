#include "coflow/mocap/natnet_emitter.hpp"

namespace coflow::mocap {

EmitterTiming emitter_timing(std::uint64_t transmit_ticks, std::uint64_t clock_hz, double latency_s,
                             double timestamp_s) {
  EmitterTiming t;
  t.transmit_ticks = transmit_ticks;
  t.exposure_to_transmit_ticks =
      static_cast<std::uint64_t>(latency_s * static_cast<double>(clock_hz));
  t.processing_ticks = t.exposure_to_transmit_ticks / 2;
  t.timestamp_s = timestamp_s;
  return t;
}

std::size_t fill_natnet_frame(const EmitterPose* poses, std::size_t count,
                              const FrameConverter& conv, std::int32_t frame_number,
                              const EmitterTiming& t, NatNetFrame& out) {
  const std::size_t n = count < kMaxRigidBodies ? count : kMaxRigidBodies;
  out.frame_number = frame_number;
  out.rigid_body_count = n;
  out.labeled_markers_stored = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    conv.to_stream(poses[i].position_m, poses[i].orientation, p, q);
    NatNetRigidBody& b = out.rigid_bodies[i];
    b.id = poses[i].body_id;
    b.x = static_cast<float>(p.x());
    b.y = static_cast<float>(p.y());
    b.z = static_cast<float>(p.z());
    b.qx = static_cast<float>(q.x());
    b.qy = static_cast<float>(q.y());
    b.qz = static_cast<float>(q.z());
    b.qw = static_cast<float>(q.w());
    b.mean_error = 0.0f;
    b.params = poses[i].tracked ? 1 : 0;
  }
  const std::uint64_t latency =
      t.exposure_to_transmit_ticks < t.transmit_ticks ? t.exposure_to_transmit_ticks : 0;
  const std::uint64_t processing = t.processing_ticks < latency ? t.processing_ticks : latency;
  out.transmit_ticks = t.transmit_ticks;
  out.mid_exposure_ticks = t.transmit_ticks - latency;
  out.camera_data_received_ticks = t.transmit_ticks - processing;
  out.timestamp_s = t.timestamp_s;
  out.timecode = 0;
  out.timecode_subframe = 0;
  out.params = 0;
  return n;
}

}  // namespace coflow::mocap
