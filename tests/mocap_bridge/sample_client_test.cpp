// The capture traffic.pcapng replayed through coflow's decoder must agree with what
// OptiTrack's own SampleClient printed for the same session (SampleClient_output.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "coflow/mocap/capture_replay_source.hpp"
#include "coflow/mocap/timing.hpp"
#include "testdata.hpp"

namespace coflow::mocap {
namespace {

struct PrintedBody {
  int id = 0;
  int valid = 0;
  double v[7] = {};  // x y z qx qy qz qw
  bool has_values = false;
};

struct PrintedFrame {
  long frame = 0;
  double timestamp_s = NAN;
  double software_ms = NAN;
  double system_ms = NAN;
  std::vector<PrintedBody> bodies;
};

// SampleClient prints from two threads, so unrelated lines can interleave with a frame's
// lines; only the lines this parser keys on are used.
std::map<long, PrintedFrame> parse_sample_client(const std::string& path) {
  std::map<long, PrintedFrame> frames;
  std::ifstream in(path);
  std::string line;
  PrintedFrame* cur = nullptr;
  bool want_values = false;
  while (std::getline(in, line)) {
    long id = 0;
    double x = 0;
    int rb_id = 0;
    float err = 0;
    int valid = 0;
    if (std::sscanf(line.c_str(), "FrameID : %ld", &id) == 1) {
      cur = &frames[id];
      cur->frame = id;
      want_values = false;
    } else if (cur == nullptr) {
      continue;
    } else if (std::sscanf(line.c_str(), "Timestamp : %lf", &x) == 1) {
      cur->timestamp_s = x;
    } else if (std::sscanf(line.c_str(), "Software latency : %lf", &x) == 1) {
      cur->software_ms = x;
    } else if (std::sscanf(line.c_str(), "System latency : %lf", &x) == 1) {
      cur->system_ms = x;
    } else if (std::sscanf(line.c_str(), "Rigid Body [ID=%d Error=%f Valid=%d]", &rb_id, &err,
                           &valid) == 3) {
      PrintedBody b;
      b.id = rb_id;
      b.valid = valid;
      cur->bodies.push_back(b);
      want_values = true;
    } else if (want_values && !cur->bodies.empty()) {
      PrintedBody& b = cur->bodies.back();
      if (std::sscanf(line.c_str(), " %lf %lf %lf %lf %lf %lf %lf", &b.v[0], &b.v[1], &b.v[2],
                      &b.v[3], &b.v[4], &b.v[5], &b.v[6]) == 7) {
        b.has_values = true;
        want_values = false;
      }
    }
  }
  return frames;
}

// SampleClient prints "%.2f": a decoded value agrees when it lies within half a unit of
// the last printed digit (plus float32 representation error, far below 1e-6 here).
constexpr double kPrinted2 = 0.005 + 1e-6;

TEST(SampleClientAgreement, CaptureReplayMatchesPrintedFrames) {
  COFLOW_REQUIRE_NATNET_DATA();
  const auto printed = parse_sample_client(test::natnet_dir() + "/SampleClient_output.txt");
  ASSERT_GT(printed.size(), 200u) << "SampleClient_output.txt not parsed";

  CaptureReplaySource replay({test::natnet_dir() + "/traffic.pcapng", {1510, 1511}});
  MocapFrame mf;
  std::size_t matched = 0;
  std::size_t frames = 0;
  while (replay.next_frame(std::chrono::milliseconds(0), mf) == SourceStatus::kFrame) {
    ++frames;
    const NatNetFrame& f = replay.last_natnet_frame();
    const auto it = printed.find(f.frame_number);
    if (it == printed.end()) continue;
    const PrintedFrame& p = it->second;
    ++matched;
    SCOPED_TRACE("frame " + std::to_string(f.frame_number));
    EXPECT_NEAR(f.timestamp_s, p.timestamp_s, kPrinted2);
    const FrameLatency lat = frame_latency(f, replay.decoder().clock_frequency_hz());
    ASSERT_TRUE(lat.valid);
    EXPECT_NEAR(lat.software_latency_s * 1e3, p.software_ms, kPrinted2);
    EXPECT_NEAR(lat.system_latency_s * 1e3, p.system_ms, kPrinted2);
    EXPECT_NEAR(mf.system_latency_s * 1e3, p.system_ms, kPrinted2);
    ASSERT_EQ(f.rigid_body_count, p.bodies.size());
    for (std::size_t i = 0; i < p.bodies.size(); ++i) {
      const NatNetRigidBody& b = f.rigid_bodies[i];
      const PrintedBody& pb = p.bodies[i];
      ASSERT_TRUE(pb.has_values);
      EXPECT_EQ(b.id, pb.id);
      EXPECT_EQ(b.tracking_valid() ? 1 : 0, pb.valid);
      const double got[7] = {b.x, b.y, b.z, b.qx, b.qy, b.qz, b.qw};
      for (int k = 0; k < 7; ++k) EXPECT_NEAR(got[k], pb.v[k], kPrinted2) << "field " << k;
    }
  }
  // Every frame SampleClient printed is in the capture, which holds ~500 frames.
  EXPECT_EQ(matched, printed.size());
  EXPECT_GT(frames, 500u);
  EXPECT_EQ(replay.counters().rejected, 0u);
}

TEST(SampleClientAgreement, CaptureHoldsServerInfoAndConsecutiveFrames) {
  COFLOW_REQUIRE_NATNET_DATA();
  CaptureReplaySource replay({test::natnet_dir() + "/traffic.pcapng", {1510, 1511}});
  EXPECT_EQ(replay.capture_error(), CaptureError::kOk);
  MocapFrame mf;
  std::int64_t last = -1;
  std::size_t n = 0;
  std::int64_t last_receive_ns = 0;
  while (replay.next_frame(std::chrono::milliseconds(0), mf) == SourceStatus::kFrame) {
    if (last >= 0) {
      EXPECT_EQ(mf.frame_number, last + 1);  // no frame lost or duplicated
      EXPECT_GT(mf.receive_time_ns, last_receive_ns);
    }
    // Exposure is stamped before receipt by the system latency (~5 ms here).
    EXPECT_LT(mf.exposure_time_ns, mf.receive_time_ns);
    EXPECT_GT(mf.exposure_time_ns, mf.receive_time_ns - 20'000'000);
    last = mf.frame_number;
    last_receive_ns = mf.receive_time_ns;
    ++n;
  }
  EXPECT_EQ(n, 518u);
  EXPECT_TRUE(replay.decoder().has_server_info());
  EXPECT_EQ(replay.decoder().clock_frequency_hz(), 3312787u);
}

TEST(SampleClientAgreement, RawPacketEqualsItsCaptureCopy) {
  COFLOW_REQUIRE_NATNET_DATA();
  const auto raw = test::natnet_file("mocapframe_packet_v3.bin");
  NatNetDecoder d;
  ASSERT_EQ(d.decode(raw.data(), raw.size()), ParseError::kOk);
  const NatNetFrame from_raw = d.frame();
  CaptureReplaySource replay({test::natnet_dir() + "/traffic.pcapng", {}});
  MocapFrame mf;
  ASSERT_EQ(replay.next_frame(std::chrono::milliseconds(0), mf), SourceStatus::kFrame);
  const NatNetFrame& f = replay.last_natnet_frame();
  EXPECT_EQ(f.frame_number, from_raw.frame_number);
  EXPECT_EQ(f.mid_exposure_ticks, from_raw.mid_exposure_ticks);
  EXPECT_EQ(f.transmit_ticks, from_raw.transmit_ticks);
  EXPECT_EQ(f.rigid_bodies[0].x, from_raw.rigid_bodies[0].x);
  EXPECT_EQ(f.rigid_bodies[0].qw, from_raw.rigid_bodies[0].qw);
}

}  // namespace
}  // namespace coflow::mocap
