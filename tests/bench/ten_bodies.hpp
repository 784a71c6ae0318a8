#pragma once
// The benchmarks' NatNet frame: 10 tracked rigid bodies, encoded in version `v`, the map
// that sends body i to agent i, and the bridge's per-frame work on it.
#include <vector>

#include "coflow/mocap/body_map.hpp"
#include "coflow/mocap/mocap_frame.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/mocap/pose_pipeline.hpp"

namespace coflow::mocap {

inline std::vector<std::uint8_t> ten_body_packet(NatNetVersion v) {
  NatNetFrame f;
  f.frame_number = 162734;
  f.rigid_body_count = 10;
  for (std::size_t i = 0; i < 10; ++i) {
    NatNetRigidBody& b = f.rigid_bodies[i];
    b.id = static_cast<std::int32_t>(i + 1);
    b.x = 0.1f * static_cast<float>(i);
    b.y = 1.45f;
    b.z = -0.73f;
    b.qx = -0.05f;
    b.qy = 0.51f;
    b.qz = 0.04f;
    b.qw = -0.86f;
    b.params = 1;
  }
  f.mid_exposure_ticks = 1'000'000;
  f.camera_data_received_ticks = 1'015'000;
  f.transmit_ticks = 1'018'000;
  std::vector<std::uint8_t> buf(kMaxNatNetPacketBytes);
  buf.resize(encode_frame(f, v, buf.data(), buf.size()));
  return buf;
}

inline RigidBodyMap ten_agents() {
  std::vector<RigidBodyMap::Entry> e;
  for (std::int32_t i = 1; i <= 10; ++i) e.push_back({i, i});
  return RigidBodyMap(e);
}

// What the bridge does with each frame, before it publishes: parse, Motive's clocks to
// an exposure time, the Z-up world, the body map. The poses are poses[0, n).
struct TenBodyFrame {
  TenBodyFrame(NatNetVersion v, std::uint32_t clock_hz)
      : packet(ten_body_packet(v)), pipe({UpAxis::kY, 1.0}, ten_agents()) {
    dec.set_version(v);
    dec.set_clock_frequency(clock_hz);
  }
  // Returns n, or 0 when the packet did not decode.
  std::size_t decode(std::int64_t receive_ns) {
    if (dec.decode(packet.data(), packet.size()) != ParseError::kOk) return 0;
    to_mocap_frame(dec.frame(), dec.clock_frequency_hz(), receive_ns, nullptr, mf);
    return pipe.process(mf, poses);
  }
  std::vector<std::uint8_t> packet;
  NatNetDecoder dec;
  PosePipeline pipe;
  MocapFrame mf;
  PoseArray poses;
};

}  // namespace coflow::mocap
