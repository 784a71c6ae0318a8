// Decoding the real NatNet 3.0 packets recorded from Motive 2.1.
#include "coflow/mocap/natnet_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "coflow/mocap/pose_pipeline.hpp"
#include "coflow/mocap/timing.hpp"
#include "testdata.hpp"

namespace coflow::mocap {
namespace {

using test::natnet_file;

ParseError decode_file(NatNetDecoder& d, const std::string& name) {
  const auto bytes = natnet_file(name);
  return d.decode(bytes.data(), bytes.size());
}

TEST(NatNetDecoder, EveryRecordedPacketDecodes) {
  COFLOW_REQUIRE_NATNET_DATA();
  const std::pair<const char*, MessageId> files[] = {
      {"connect_packet_v3.bin", MessageId::kConnect},
      {"discovery_packet_v3.bin", MessageId::kDiscovery},
      {"echorequest_packet_v3.bin", MessageId::kEchoRequest},
      {"echoresponse_packet_v3.bin", MessageId::kEchoResponse},
      {"mocapframe_packet_occluded_v3.bin", MessageId::kFrameOfData},
      {"mocapframe_packet_v3.bin", MessageId::kFrameOfData},
      {"modeldef_packet_v3.bin", MessageId::kModelDef},
      {"requestmodeldef_packet_v3.bin", MessageId::kRequestModelDef},
      {"serverinfo_packet_v3.bin", MessageId::kServerInfo},
  };
  for (const auto& [name, id] : files) {
    NatNetDecoder d;
    EXPECT_EQ(decode_file(d, name), ParseError::kOk) << name;
    EXPECT_EQ(d.message(), id) << name;
    EXPECT_EQ(d.stats().rejected, 0u) << name;
  }
}

TEST(NatNetDecoder, ServerInfoGivesVersionClockAndMulticastGroup) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "serverinfo_packet_v3.bin"), ParseError::kOk);
  const NatNetServerInfo& s = d.server_info();
  EXPECT_STREQ(s.sender.name.data(), "Motive");  // garbage after the NUL is not kept
  EXPECT_EQ(s.sender.app_version[0], 2);
  EXPECT_EQ(s.sender.app_version[1], 1);
  EXPECT_EQ(s.sender.natnet_version[0], 3);
  EXPECT_EQ(s.sender.natnet_version[1], 0);
  EXPECT_TRUE(s.has_clock);
  EXPECT_EQ(s.clock_frequency_hz, 3312787u);
  EXPECT_EQ(s.data_port, 1511);
  EXPECT_TRUE(s.is_multicast);
  EXPECT_EQ(s.multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));
  EXPECT_TRUE(d.version_known());
  EXPECT_EQ(d.version().major, 3);
  EXPECT_EQ(d.clock_frequency_hz(), 3312787u);
}

TEST(NatNetDecoder, FrameMatchesSampleClientFirstFrame) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "serverinfo_packet_v3.bin"), ParseError::kOk);
  ASSERT_EQ(decode_file(d, "mocapframe_packet_v3.bin"), ParseError::kOk);
  const NatNetFrame& f = d.frame();
  // SampleClient_output.txt, first frame: FrameID 162734, 5 other markers, rigid body 2
  // at (0.17, 1.45, -0.73) q (-0.05, 0.51, 0.04, -0.86), valid, 6 labeled markers,
  // software latency 0.88 ms, system latency 5.50 ms, timestamp 1356.12.
  EXPECT_EQ(f.frame_number, 162734);
  EXPECT_EQ(f.marker_set_count, 0);
  EXPECT_EQ(f.other_marker_count, 5);
  ASSERT_EQ(f.rigid_body_count, 1u);
  const NatNetRigidBody& b = f.rigid_bodies[0];
  EXPECT_EQ(b.id, 2);
  // Printed with two decimals: agreement within half a unit of the last digit.
  EXPECT_NEAR(b.x, 0.17, 0.005);
  EXPECT_NEAR(b.y, 1.45, 0.005);
  EXPECT_NEAR(b.z, -0.73, 0.005);
  EXPECT_NEAR(b.qx, -0.05, 0.005);
  EXPECT_NEAR(b.qy, 0.51, 0.005);
  EXPECT_NEAR(b.qz, 0.04, 0.005);
  EXPECT_NEAR(b.qw, -0.86, 0.005);
  EXPECT_TRUE(b.tracking_valid());
  EXPECT_EQ(f.skeleton_count, 0);
  EXPECT_EQ(f.labeled_marker_count, 6);
  ASSERT_EQ(f.labeled_markers_stored, 6u);
  EXPECT_EQ(f.labeled_markers[0].id >> 16, 2);     // ModelID=2
  EXPECT_EQ(f.labeled_markers[0].id & 0xFFFF, 1);  // MarkerID=1
  EXPECT_EQ(f.labeled_markers[5].id & 0xFFFF, 50007);
  EXPECT_EQ(f.force_plate_count, 0);
  EXPECT_EQ(f.device_count, 0);
  EXPECT_NEAR(f.timestamp_s, 1356.12, 0.005);
  const FrameLatency lat = frame_latency(f, d.clock_frequency_hz());
  ASSERT_TRUE(lat.valid);
  EXPECT_NEAR(lat.software_latency_s * 1e3, 0.88, 0.005);
  EXPECT_NEAR(lat.system_latency_s * 1e3, 5.50, 0.005);
}

// The "occluded" recording has one occluded *marker*; its rigid body is still tracked
// (params bit 0 set on the wire). Clearing that bit, as Motive does when a body drops
// out, must give an invalid pose rather than an error.
TEST(NatNetDecoder, OccludedFrameFlagsTheMarkerAndDropoutGivesInvalidBody) {
  COFLOW_REQUIRE_NATNET_DATA();
  auto bytes = natnet_file("mocapframe_packet_occluded_v3.bin");
  NatNetDecoder d;
  d.set_version({3, 0});
  ASSERT_EQ(d.decode(bytes.data(), bytes.size()), ParseError::kOk);
  const NatNetFrame& f = d.frame();
  EXPECT_EQ(f.frame_number, 269007);
  EXPECT_EQ(f.marker_set_count, 2);  // "FakeTree" (5 markers) and "all"
  ASSERT_EQ(f.rigid_body_count, 1u);
  EXPECT_EQ(f.rigid_bodies[0].id, 7);
  EXPECT_TRUE(f.rigid_bodies[0].tracking_valid());
  ASSERT_EQ(f.labeled_marker_count, 4);  // one of the 5 is missing from the list
  EXPECT_EQ(f.labeled_markers[0].id >> 16, 7);
  EXPECT_EQ(f.labeled_markers[0].id & 0xFFFF, 2);
  EXPECT_EQ(f.labeled_markers[0].params & 0x01, 1);  // occluded
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(f.labeled_markers[i].params & 0x01, 0);

  // Rigid-body params: payload offset 4 (frame) + marker sets (4 + "FakeTree\0" + 4 +
  // 60 + "all\0" + 4 + 60) + other markers (4) + count (4) + 36 bytes into the body.
  const std::size_t params_at = 4 + 4 + 4 + (9 + 4 + 60) + (4 + 4 + 60) + 4 + 4 + 36;
  ASSERT_EQ(bytes[params_at], 1);
  bytes[params_at] = 0;
  ASSERT_EQ(d.decode(bytes.data(), bytes.size()), ParseError::kOk);
  EXPECT_FALSE(d.frame().rigid_bodies[0].tracking_valid());
  MocapFrame mf;
  to_mocap_frame(d.frame(), 0, 0, nullptr, mf);
  PosePipeline pipe({UpAxis::kY, 1.0}, RigidBodyMap({{7, 1}}));
  PoseArray out;
  ASSERT_EQ(pipe.process(mf, out), 1u);
  EXPECT_FALSE(out[0].valid);
  EXPECT_EQ(pipe.stats().invalid_poses, 1u);
}

TEST(NatNetDecoder, VersionDetectedWithoutServerInfo) {
  COFLOW_REQUIRE_NATNET_DATA();
  // A recorded 3.0 frame must not be mistaken for the 4.1 layout.
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "mocapframe_packet_v3.bin"), ParseError::kOk);
  EXPECT_EQ(d.frame().frame_number, 162734);
  EXPECT_EQ(d.frame().rigid_body_count, 1u);
  EXPECT_FALSE(d.frame().has_precision_timestamp);
}

TEST(NatNetDecoder, ModelDefinitionsOfRaceQuad) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "serverinfo_packet_v3.bin"), ParseError::kOk);
  ASSERT_EQ(decode_file(d, "modeldef_packet_v3.bin"), ParseError::kOk);
  const NatNetModelDefinitions& m = d.model_definitions();
  ASSERT_EQ(m.rigid_bodies.size(), 1u);
  EXPECT_EQ(m.rigid_bodies[0].name, "RaceQuad");
  EXPECT_EQ(m.rigid_bodies[0].id, 2);
  EXPECT_EQ(m.rigid_bodies[0].parent_id, -1);
  ASSERT_EQ(m.rigid_bodies[0].marker_offsets.size(), 5u);
  // SampleClient: Marker #0 Position: 0.16, 0.04, -0.03
  EXPECT_NEAR(m.rigid_bodies[0].marker_offsets[0][0], 0.16, 0.005);
  EXPECT_NEAR(m.rigid_bodies[0].marker_offsets[0][1], 0.04, 0.005);
  EXPECT_NEAR(m.rigid_bodies[0].marker_offsets[0][2], -0.03, 0.005);
  ASSERT_EQ(m.marker_sets.size(), 2u);
  EXPECT_EQ(m.marker_sets[0].name, "RaceQuad");
  EXPECT_EQ(m.marker_sets[0].marker_names.size(), 5u);
  EXPECT_EQ(m.marker_sets[0].marker_names[4], "Marker5");
  EXPECT_EQ(m.marker_sets[1].name, "all");
  EXPECT_EQ(m.marker_sets[1].marker_names[0], "RaceQuad_1");
}

TEST(NatNetDecoder, ModelDefinitionsWithoutServerInfo) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "modeldef_packet_v3.bin"), ParseError::kOk);
  ASSERT_EQ(d.model_definitions().rigid_bodies.size(), 1u);
  EXPECT_EQ(d.model_definitions().rigid_bodies[0].name, "RaceQuad");
  EXPECT_EQ(d.model_definitions().marker_sets.size(), 2u);
}

TEST(NatNetDecoder, EchoResponseCarriesRequestStampAndServerClock) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder req;
  NatNetDecoder resp;
  ASSERT_EQ(decode_file(req, "echorequest_packet_v3.bin"), ParseError::kOk);
  ASSERT_EQ(decode_file(resp, "echoresponse_packet_v3.bin"), ParseError::kOk);
  EXPECT_EQ(resp.echo().request_stamp, req.echo().request_stamp);
  EXPECT_TRUE(resp.echo().is_response);
  EXPECT_GT(resp.echo().server_ticks, 0u);
}

TEST(NatNetDecoder, ConnectSenderIsNatNetLib) {
  COFLOW_REQUIRE_NATNET_DATA();
  NatNetDecoder d;
  ASSERT_EQ(decode_file(d, "connect_packet_v3.bin"), ParseError::kOk);
  EXPECT_STREQ(d.sender().name.data(), "NatNetLib");
  EXPECT_EQ(d.sender().natnet_version[0], 3);
}

// GIVEN the recorded frame WHEN it is cut at every length THEN each cut is rejected with
// a counted error, and nothing is read past the end (checked under ASan).
TEST(NatNetDecoder, EveryTruncationIsRejected) {
  COFLOW_REQUIRE_NATNET_DATA();
  const auto full = natnet_file("mocapframe_packet_v3.bin");
  NatNetDecoder d;
  d.set_version({3, 0});
  std::uint64_t expected_rejections = 0;
  for (std::size_t len = 0; len < full.size(); ++len) {
    // Copy into an exact-size buffer so that ASan sees any overread.
    std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<long>(len));
    if (len >= 4) {
      // Keep the header consistent with the cut, so the payload parser is what rejects.
      const std::size_t payload = len - 4;
      cut[2] = static_cast<std::uint8_t>(payload & 0xFF);
      cut[3] = static_cast<std::uint8_t>(payload >> 8);
    }
    const ParseError e = d.decode(cut.data(), cut.size());
    // The end-of-data tag is optional, so a frame cut exactly before it is complete.
    if (len == full.size() - 4) {
      EXPECT_EQ(e, ParseError::kOk);
      continue;
    }
    EXPECT_NE(e, ParseError::kOk) << "length " << len;
    ++expected_rejections;
  }
  EXPECT_EQ(d.stats().rejected, expected_rejections);
  EXPECT_EQ(d.stats().errors(ParseError::kTooShort), 4u);
}

TEST(NatNetDecoder, HostileCountsAreRejected) {
  COFLOW_REQUIRE_NATNET_DATA();
  auto bytes = natnet_file("mocapframe_packet_v3.bin");
  // Rigid body count sits after frame number (4), marker sets (4), other markers
  // (4 + 5 * 12) in the payload.
  const std::size_t rb_count_at = 4 + 4 + 4 + 4 + 60;
  ASSERT_EQ(bytes[rb_count_at], 1);
  NatNetDecoder d;
  d.set_version({3, 0});
  auto put = [&](std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i)
      bytes[rb_count_at + static_cast<std::size_t>(i)] = (u >> (8 * i)) & 0xFF;
  };
  put(-1);
  EXPECT_EQ(d.decode(bytes.data(), bytes.size()), ParseError::kNegativeCount);
  put(0x7FFFFFFF);
  EXPECT_EQ(d.decode(bytes.data(), bytes.size()), ParseError::kCountTooLarge);
  put(6);  // fits in the bytes left but reads the labeled markers as bodies: must not crash
  EXPECT_NE(d.decode(bytes.data(), bytes.size()), ParseError::kOk);
  put(1);
  EXPECT_EQ(d.decode(bytes.data(), bytes.size()), ParseError::kOk);
  // Header claiming more payload than the datagram holds.
  auto longer = bytes;
  longer[2] = 0xFF;
  longer[3] = 0xFF;
  EXPECT_EQ(d.decode(longer.data(), longer.size()), ParseError::kLengthMismatch);
  EXPECT_EQ(d.stats().errors(ParseError::kNegativeCount), 1u);
  EXPECT_GE(d.stats().errors(ParseError::kCountTooLarge), 1u);
  EXPECT_EQ(d.stats().errors(ParseError::kLengthMismatch), 1u);
  EXPECT_EQ(d.stats().rejected, 4u);
}

TEST(NatNetDecoder, UnknownMessageIdIsCounted) {
  const std::uint8_t pkt[] = {0x63, 0x00, 0x00, 0x00};  // id 99, empty
  NatNetDecoder d;
  EXPECT_EQ(d.decode(pkt, sizeof pkt), ParseError::kUnknownMessage);
  EXPECT_EQ(d.stats().errors(ParseError::kUnknownMessage), 1u);
}

}  // namespace
}  // namespace coflow::mocap
