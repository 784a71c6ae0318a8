#include "coflow/mocap/pose_pipeline.hpp"

namespace coflow::mocap {

std::size_t PosePipeline::process(const MocapFrame& frame, PoseArray& out) {
  ++stats_.frames;
  std::size_t n = 0;
  const std::size_t count = frame.body_count < out.size() ? frame.body_count : out.size();
  for (std::size_t i = 0; i < count; ++i) {
    const StreamBody& b = frame.bodies[i];
    const auto agent = map_.agent_for(b.body_id);
    if (!agent) {
      ++stats_.unknown_bodies;
      stats_.last_unknown_body_id = b.body_id;
      continue;
    }
    BodyPose& p = out[n++];
    p.agent_id = *agent;
    p.body_id = b.body_id;
    p.frame_number = frame.frame_number;
    p.exposure_time_ns = frame.exposure_time_ns;
    p.latency_s = frame.system_latency_s;
    const bool finite = converter_.convert(b.position, b.orientation, p.position_m, p.orientation);
    if (!finite) {
      ++stats_.non_finite;
      p.position_m.setZero();
      p.orientation.setIdentity();
    }
    p.mean_error_m = finite ? b.mean_error * converter_.length_scale_m() : 0.0;
    p.valid = b.valid && finite;
    if (!p.valid) ++stats_.invalid_poses;
  }
  stats_.poses += n;
  return n;
}

}  // namespace coflow::mocap
