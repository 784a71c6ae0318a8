// NatNet encoder -> decoder round trips, for each bitstream layout.
#include <gtest/gtest.h>

#include <random>

#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/mocap/timing.hpp"

namespace coflow::mocap {
namespace {

NatNetFrame random_frame(std::mt19937& rng, std::size_t bodies, std::size_t markers) {
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  NatNetFrame f;
  f.frame_number = static_cast<std::int32_t>(rng() & 0x7FFFFFFF);
  f.rigid_body_count = bodies;
  for (std::size_t i = 0; i < bodies; ++i) {
    NatNetRigidBody& b = f.rigid_bodies[i];
    b.id = static_cast<std::int32_t>(i * 3 + 1);
    b.x = u(rng);
    b.y = u(rng);
    b.z = u(rng);
    b.qx = u(rng);
    b.qy = u(rng);
    b.qz = u(rng);
    b.qw = u(rng);
    b.mean_error = u(rng);
    b.params = static_cast<std::int16_t>(i % 2);
  }
  f.labeled_markers_stored = markers;
  for (std::size_t i = 0; i < markers; ++i) {
    NatNetLabeledMarker& m = f.labeled_markers[i];
    m.id = static_cast<std::int32_t>((2 << 16) | (i + 1));
    m.x = u(rng);
    m.y = u(rng);
    m.z = u(rng);
    m.size = 0.014f;
    m.params = 2;
    m.residual = 0.0001f;
  }
  f.timecode = rng();
  f.timecode_subframe = rng();
  f.timestamp_s = 1356.125;
  f.mid_exposure_ticks = 1'000'000'000'000ull + (rng() % 1000);
  f.camera_data_received_ticks = f.mid_exposure_ticks + 4'000'000;
  f.transmit_ticks = f.camera_data_received_ticks + 900'000;
  f.precision_timestamp_s = 77;
  f.precision_timestamp_fraction = 99;
  f.params = 3;
  return f;
}

void expect_same(const NatNetFrame& a, const NatNetFrame& b, bool precision) {
  EXPECT_EQ(a.frame_number, b.frame_number);
  ASSERT_EQ(a.rigid_body_count, b.rigid_body_count);
  for (std::size_t i = 0; i < a.rigid_body_count; ++i) {
    const auto& x = a.rigid_bodies[i];
    const auto& y = b.rigid_bodies[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.x, y.x);  // bit-exact: floats are copied, not converted
    EXPECT_EQ(x.y, y.y);
    EXPECT_EQ(x.z, y.z);
    EXPECT_EQ(x.qx, y.qx);
    EXPECT_EQ(x.qy, y.qy);
    EXPECT_EQ(x.qz, y.qz);
    EXPECT_EQ(x.qw, y.qw);
    EXPECT_EQ(x.mean_error, y.mean_error);
    EXPECT_EQ(x.params, y.params);
  }
  ASSERT_EQ(a.labeled_markers_stored, b.labeled_markers_stored);
  EXPECT_EQ(static_cast<std::size_t>(b.labeled_marker_count), b.labeled_markers_stored);
  for (std::size_t i = 0; i < a.labeled_markers_stored; ++i) {
    EXPECT_EQ(a.labeled_markers[i].id, b.labeled_markers[i].id);
    EXPECT_EQ(a.labeled_markers[i].x, b.labeled_markers[i].x);
    EXPECT_EQ(a.labeled_markers[i].residual, b.labeled_markers[i].residual);
  }
  EXPECT_EQ(a.timecode, b.timecode);
  EXPECT_EQ(a.timecode_subframe, b.timecode_subframe);
  EXPECT_EQ(a.timestamp_s, b.timestamp_s);
  EXPECT_EQ(a.mid_exposure_ticks, b.mid_exposure_ticks);
  EXPECT_EQ(a.camera_data_received_ticks, b.camera_data_received_ticks);
  EXPECT_EQ(a.transmit_ticks, b.transmit_ticks);
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(b.has_precision_timestamp, precision);
  if (precision) {
    EXPECT_EQ(a.precision_timestamp_s, b.precision_timestamp_s);
    EXPECT_EQ(a.precision_timestamp_fraction, b.precision_timestamp_fraction);
  }
}

class EncoderRoundTrip : public ::testing::TestWithParam<NatNetVersion> {};

TEST_P(EncoderRoundTrip, FramesSurviveExactly) {
  const NatNetVersion v = GetParam();
  std::mt19937 rng(1234);
  std::vector<std::uint8_t> buf(kMaxNatNetPacketBytes);
  for (const std::size_t bodies :
       {std::size_t{0}, std::size_t{1}, std::size_t{10}, kMaxRigidBodies}) {
    const NatNetFrame f = random_frame(rng, bodies, bodies % 7);
    const std::size_t n = encode_frame(f, v, buf.data(), buf.size());
    ASSERT_GT(n, 0u);
    // Known version (as after server info).
    NatNetDecoder known;
    known.set_version(v);
    ASSERT_EQ(known.decode(buf.data(), n), ParseError::kOk) << int(v.major) << "." << int(v.minor);
    expect_same(f, known.frame(), v.at_least(4, 1));
    // Unknown version: layout detected.
    NatNetDecoder detect;
    ASSERT_EQ(detect.decode(buf.data(), n), ParseError::kOk);
    expect_same(f, detect.frame(), v.at_least(4, 1));
  }
}

INSTANTIATE_TEST_SUITE_P(Versions, EncoderRoundTrip,
                         ::testing::Values(NatNetVersion{3, 0}, NatNetVersion{3, 1},
                                           NatNetVersion{4, 0}, NatNetVersion{4, 1}));

TEST(Encoder, TooSmallBufferWritesNothing) {
  std::mt19937 rng(1);
  const NatNetFrame f = random_frame(rng, 10, 0);
  std::uint8_t small[64];
  EXPECT_EQ(encode_frame(f, {3, 0}, small, sizeof small), 0u);
}

TEST(Encoder, ServerInfoModelDefEchoRoundTrip) {
  std::vector<std::uint8_t> buf(4096);
  NatNetServerInfo info;
  info.sender = make_sender("coflow_sim", 1, 2, {4, 1});
  info.clock_frequency_hz = 10'000'000;
  info.data_port = 1511;
  info.is_multicast = true;
  info.multicast_group = {239, 255, 42, 99};
  std::size_t n = encode_server_info(info, buf.data(), buf.size());
  ASSERT_EQ(n, 283u);  // same size as Motive's (recorded serverinfo_packet_v3.bin)
  NatNetDecoder d;
  ASSERT_EQ(d.decode(buf.data(), n), ParseError::kOk);
  EXPECT_STREQ(d.server_info().sender.name.data(), "coflow_sim");
  EXPECT_EQ(d.version().major, 4);
  EXPECT_EQ(d.version().minor, 1);
  EXPECT_EQ(d.clock_frequency_hz(), 10'000'000u);
  EXPECT_EQ(d.server_info().multicast_group, info.multicast_group);

  for (const NatNetVersion v :
       {NatNetVersion{3, 0}, NatNetVersion{4, 0}, NatNetVersion{4, 1}, NatNetVersion{4, 2}}) {
    NatNetModelDefinitions m;
    m.marker_sets.push_back({"quad1", {"m1", "m2"}});
    NatNetRigidBodyDescription rb;
    rb.name = "quad1";
    rb.id = 3;
    rb.parent_id = -1;
    rb.marker_offsets = {{0.1f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}};
    rb.marker_active_labels = {0, 0};
    rb.marker_names = {"m1", "m2"};
    m.rigid_bodies.push_back(rb);
    n = encode_model_definitions(m, v, buf.data(), buf.size());
    ASSERT_GT(n, 0u);
    NatNetDecoder md;
    md.set_version(v);
    ASSERT_EQ(md.decode(buf.data(), n), ParseError::kOk);
    ASSERT_EQ(md.model_definitions().rigid_bodies.size(), 1u);
    EXPECT_EQ(md.model_definitions().rigid_bodies[0].name, "quad1");
    EXPECT_EQ(md.model_definitions().rigid_bodies[0].id, 3);
    EXPECT_EQ(md.model_definitions().rigid_bodies[0].marker_offsets.size(), 2u);
    EXPECT_EQ(md.model_definitions().rigid_bodies[0].marker_names.size(), v.major >= 4 ? 2u : 0u);
    EXPECT_EQ(md.model_definitions().marker_sets[0].marker_names[1], "m2");
  }

  n = encode_echo_response(42, 4242, buf.data(), buf.size());
  ASSERT_EQ(d.decode(buf.data(), n), ParseError::kOk);
  EXPECT_EQ(d.echo().request_stamp, 42u);
  EXPECT_EQ(d.echo().server_ticks, 4242u);
}

TEST(Timing, TicksToNanosecondsIsExactAndOverflowFree) {
  EXPECT_EQ(ticks_to_ns(3312787, 3312787), 1'000'000'000);
  EXPECT_EQ(ticks_to_ns(1, 1'000'000'000), 1);
  // 2^63 ticks at 10 MHz would overflow a naive ticks * 1e9.
  EXPECT_EQ(ticks_to_ns(10'000'000ull * 3'000'000ull, 10'000'000), 3'000'000'000'000'000);
  EXPECT_EQ(ticks_to_ns(5, 0), 0);
}

TEST(Timing, LatencyRejectsDisorderedStamps) {
  NatNetFrame f;
  f.mid_exposure_ticks = 100;
  f.camera_data_received_ticks = 50;  // before the exposure: corrupt
  f.transmit_ticks = 200;
  EXPECT_FALSE(frame_latency(f, 1000).valid);
  f.camera_data_received_ticks = 150;
  EXPECT_FALSE(frame_latency(f, 0).valid);
  const FrameLatency l = frame_latency(f, 1000);
  ASSERT_TRUE(l.valid);
  EXPECT_DOUBLE_EQ(l.system_latency_s, 0.1);
  EXPECT_DOUBLE_EQ(l.software_latency_s, 0.05);
}

// GIVEN a server clock that runs offset from the local one WHEN round trips with various
// delays are added THEN the smallest-delay round trip sets the offset, and a server stamp
// maps to local time to within half that round trip.
TEST(Timing, ClockSyncUsesTheFastestRoundTrip) {
  const std::uint64_t hz = 3312787;
  const std::int64_t true_offset_ns = 5'000'000'000;  // local = server + 5 s
  ClockSync sync;
  EXPECT_FALSE(sync.synced());
  const std::int64_t delays_ns[] = {900'000, 200'000, 2'000'000, 350'000};
  std::int64_t t = 10'000'000'000;
  for (const std::int64_t d : delays_ns) {
    // The server stamps the request at the midpoint of the round trip, on its clock.
    const std::int64_t server_ns = t + d / 2 - true_offset_ns;
    const auto ticks =
        static_cast<std::uint64_t>(static_cast<double>(server_ns) * 1e-9 * static_cast<double>(hz));
    sync.add_round_trip(t, t + d, ticks, hz);
    t += 1'000'000'000;
  }
  ASSERT_TRUE(sync.synced());
  EXPECT_EQ(sync.best_round_trip_ns(), 200'000);
  // Tick quantisation is 1 / 3.3 MHz = 302 ns.
  EXPECT_NEAR(static_cast<double>(sync.offset_ns()), static_cast<double>(true_offset_ns), 302.0);
}

}  // namespace
}  // namespace coflow::mocap
