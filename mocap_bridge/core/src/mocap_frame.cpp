#include "coflow/mocap/mocap_frame.hpp"

#include <cmath>

namespace coflow::mocap {

void to_mocap_frame(const NatNetFrame& in, std::uint64_t hz, std::int64_t receive_time_ns,
                    const ClockSync* sync, MocapFrame& out) {
  out.frame_number = in.frame_number;
  out.source_timestamp_s = in.timestamp_s;
  out.receive_time_ns = receive_time_ns;
  const FrameLatency lat = frame_latency(in, hz);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out.system_latency_s = lat.valid ? lat.system_latency_s : kNaN;
  out.software_latency_s = lat.valid ? lat.software_latency_s : kNaN;
  if (sync != nullptr && sync->synced() && hz != 0 && in.mid_exposure_ticks != 0) {
    out.exposure_time_ns = sync->to_local_ns(in.mid_exposure_ticks, hz);
  } else if (lat.valid) {
    out.exposure_time_ns =
        receive_time_ns - static_cast<std::int64_t>(std::llround(lat.system_latency_s * 1e9));
  } else {
    out.exposure_time_ns = receive_time_ns;
  }
  out.body_count = in.rigid_body_count;
  for (std::size_t i = 0; i < in.rigid_body_count; ++i) {
    const NatNetRigidBody& b = in.rigid_bodies[i];
    StreamBody& s = out.bodies[i];
    s.body_id = b.id;
    s.position = Eigen::Vector3d(static_cast<double>(b.x), static_cast<double>(b.y),
                                 static_cast<double>(b.z));
    s.orientation = Eigen::Quaterniond(static_cast<double>(b.qw), static_cast<double>(b.qx),
                                       static_cast<double>(b.qy), static_cast<double>(b.qz));
    s.mean_error = static_cast<double>(b.mean_error);
    s.valid = b.tracking_valid();
  }
}

}  // namespace coflow::mocap
