#include "coflow/mocap/node/adapter.hpp"

#include <algorithm>

#include "coflow/dds/eigen.hpp"

namespace coflow::mocap::adapter {

msg::MocapPose to_msg(const BodyPose& p, std::int64_t now_ns) {
  msg::MocapPose m;
  m.body_id(static_cast<std::uint32_t>(p.agent_id));
  m.frame_number(static_cast<std::uint64_t>(p.frame_number));
  m.exposure_time_ns(static_cast<std::uint64_t>(p.exposure_time_ns));
  m.sample_time_ns(static_cast<std::uint64_t>(now_ns));
  // Exposure -> publication on this host (Motive's system latency plus transit and us).
  m.latency_s(std::max(0.0, 1e-9 * static_cast<double>(now_ns - p.exposure_time_ns)));
  m.position_m(dds::to_msg(p.position_m));
  m.orientation(dds::to_msg(p.orientation));
  m.valid(p.valid);
  return m;
}

}  // namespace coflow::mocap::adapter
