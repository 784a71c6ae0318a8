// CSV replay, the NatNet UDP sender -> client loopback, and `coflow mocap decode`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coflow/mocap/csv_replay_source.hpp"
#include "coflow/mocap/frame_convention.hpp"
#include "coflow/mocap/mocap_decode.hpp"
#include "coflow/mocap/natnet_emitter.hpp"
#include "coflow/mocap/natnet_udp_client.hpp"
#include "coflow/mocap/natnet_udp_sender.hpp"
#include "coflow/mocap/pose_pipeline.hpp"
#include "testdata.hpp"

namespace coflow::mocap {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir =
      std::filesystem::path(::testing::TempDir()) / ("coflow_mocap_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CsvReplay, EurocRowsMergeIntoFramesByTimestamp) {
  const std::string a = temp_path("body1.csv");
  const std::string b = temp_path("body2.csv");
  write_text(a,
             "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],"
             "q_RS_y [],q_RS_z []\n"
             "1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,"
             "-0.553641\n"
             "1403715273272143104,0.878770,2.142564,0.947106,0.060320,-0.828658,-0.058740,"
             "-0.553403\n"
             "this,is,not,a,row\n");
  write_text(b,
             "timestamp,x,y,z,qw,qx,qy,qz\n"
             "1403715273262142976,1,2,3,1,0,0,0\n");
  CsvReplaySource src({{{1, a}, {2, b}}, QuaternionOrder::kWxyz});
  MocapFrame f;
  ASSERT_EQ(src.next_frame(std::chrono::milliseconds(0), f), SourceStatus::kFrame);
  EXPECT_EQ(f.frame_number, 0);
  EXPECT_EQ(f.exposure_time_ns, 1403715273262142976);
  ASSERT_EQ(f.body_count, 2u);
  EXPECT_EQ(f.bodies[0].body_id, 1);
  EXPECT_DOUBLE_EQ(f.bodies[0].position.x(), 0.878612);
  EXPECT_DOUBLE_EQ(f.bodies[0].orientation.w(), 0.060514);
  EXPECT_DOUBLE_EQ(f.bodies[0].orientation.x(), -0.828459);
  EXPECT_EQ(f.bodies[1].body_id, 2);
  EXPECT_EQ(f.system_latency_s, 0.0);  // the recorded time is the exposure
  ASSERT_EQ(src.next_frame(std::chrono::milliseconds(0), f), SourceStatus::kFrame);
  EXPECT_EQ(f.body_count, 1u);
  EXPECT_EQ(f.exposure_time_ns, 1403715273272143104);
  EXPECT_EQ(src.next_frame(std::chrono::milliseconds(0), f), SourceStatus::kEndOfStream);
  EXPECT_EQ(src.counters().rejected, 1u);  // the malformed row; headers are not errors
  // Z-up metres (EuRoC): identity conversion.
  PosePipeline pipe({UpAxis::kZ, 1.0}, RigidBodyMap({{1, 10}}));
  PoseArray out;
  CsvReplaySource again({{{1, a}}, QuaternionOrder::kWxyz});
  ASSERT_EQ(again.next_frame(std::chrono::milliseconds(0), f), SourceStatus::kFrame);
  ASSERT_EQ(pipe.process(f, out), 1u);
  EXPECT_EQ(out[0].agent_id, 10);
  EXPECT_NEAR(out[0].position_m.z(), 0.947262, 1e-12);
  EXPECT_TRUE(out[0].valid);
}

TEST(CsvReplay, MissingFileThrowsWithItsName) {
  try {
    CsvReplaySource src({{{1, "/nonexistent/x.csv"}}, QuaternionOrder::kWxyz});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.csv"), std::string::npos);
  }
}

// GIVEN a NatNet sender (the simulator side) and a client on 127.0.0.1 with ephemeral
// ports WHEN the client connects and frames are streamed THEN the client learns the
// server's version and clock from server info, receives model definitions and echo
// round trips, and decodes every frame. Waits are bounded poll()s, never sleeps.
TEST(NatNetLoopback, SenderToClientOnLocalhost) {
  NatNetSenderConfig scfg;
  scfg.command_port = 0;
  scfg.data_port = 0;  // set once the client has bound
  scfg.version = {4, 1};
  scfg.clock_frequency_hz = 10'000'000;
  NatNetUdpSender sender(scfg);
  NatNetModelDefinitions defs;
  defs.rigid_bodies.push_back({"quad1", 1, -1, {0, 0, 0}, {}, {}, {}});
  sender.set_model_definitions(defs);

  NatNetClientConfig ccfg;
  ccfg.command_port = sender.command_port();
  ccfg.data_port = 0;
  ccfg.echo_period = std::chrono::milliseconds(1);  // an echo on (almost) every call
  NatNetUdpClient client(ccfg);
  sender.set_data_destination("127.0.0.1", client.bound_data_port());
  client.connect();

  // Connect + model request: both answered within a bounded wait.
  std::size_t answered = 0;
  for (int i = 0; i < 20 && answered < 2; ++i) {
    answered += sender.service_commands(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(answered, 2u);

  const FrameConverter conv({UpAxis::kY, 1.0});
  const int kFrames = 50;
  int received = 0;
  for (int k = 0; k < kFrames; ++k) {
    EmitterPose poses[2];
    for (std::size_t i = 0; i < 2; ++i) {
      poses[i].body_id = static_cast<std::int32_t>(i + 1);
      poses[i].position_m = Eigen::Vector3d(0.5 * static_cast<double>(i), 0.01 * k, 1.0);
      poses[i].orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()));
      poses[i].tracked = !(k == 10 && i == 1);  // one dropout
    }
    EmitterTiming timing;
    timing.transmit_ticks = sender.ticks_now();
    timing.exposure_to_transmit_ticks = 50'000;  // 5 ms at 10 MHz
    timing.processing_ticks = 8'000;             // 0.8 ms
    timing.timestamp_s = k / 120.0;
    NatNetFrame f;
    ASSERT_EQ(fill_natnet_frame(poses, 2, conv, 1000 + k, timing, f), 2u);
    ASSERT_TRUE(sender.send_frame(f));
    sender.service_commands();  // echo requests
    MocapFrame mf;
    ASSERT_EQ(client.next_frame(std::chrono::milliseconds(2000), mf), SourceStatus::kFrame)
        << "frame " << k;
    ++received;
    EXPECT_EQ(mf.frame_number, 1000 + k);
    ASSERT_EQ(mf.body_count, 2u);
    EXPECT_NEAR(mf.system_latency_s, 0.005, 1e-9);
    EXPECT_EQ(mf.bodies[1].valid, k != 10);
    PosePipeline pipe({UpAxis::kY, 1.0}, RigidBodyMap({{1, 1}, {2, 2}}));
    PoseArray out;
    ASSERT_EQ(pipe.process(mf, out), 2u);
    // float32 on the wire: ~1e-7 relative, so 1e-6 m at these magnitudes.
    EXPECT_NEAR(out[1].position_m.x(), 0.5, 1e-6);
    EXPECT_NEAR(out[1].position_m.y(), 0.01 * k, 1e-6);
    EXPECT_NEAR(out[1].position_m.z(), 1.0, 1e-6);
    EXPECT_NEAR(out[1].orientation.angularDistance(
                    Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()))),
                0.0, 1e-6);
  }
  EXPECT_EQ(received, kFrames);
  EXPECT_TRUE(client.decoder().has_server_info());
  EXPECT_EQ(client.decoder().version().major, 4);
  EXPECT_EQ(client.decoder().version().minor, 1);
  EXPECT_EQ(client.decoder().clock_frequency_hz(), 10'000'000u);
  EXPECT_TRUE(client.has_model_definitions());
  EXPECT_EQ(client.model_definitions().rigid_bodies.at(0).name, "quad1");
  EXPECT_TRUE(client.clock_sync().synced());
  EXPECT_EQ(client.counters().rejected, 0u);
  // Nothing more is sent: a bounded wait times out.
  MocapFrame mf;
  EXPECT_EQ(client.next_frame(std::chrono::milliseconds(20), mf), SourceStatus::kTimeout);
}

// The same over multicast on the loopback interface (it never leaves the host: TTL 1,
// 127.0.0.1). The sender picks lo by IP_MULTICAST_IF and the client joins on 127.0.0.1, so
// no multicast route is needed: this works in a network namespace with only lo up (where
// the tests run, deploy/test.sh) as on a host. Every step is a failure, never a skip; each
// wait returns as soon as the frame is there.
TEST(NatNetLoopback, MulticastOnLoopback) {
  NatNetSenderConfig scfg;
  scfg.command_port = 0;
  scfg.multicast = true;
  scfg.data_address = "239.255.42.99";
  scfg.data_port = 0;
  NatNetClientConfig ccfg;
  ccfg.multicast = true;
  ccfg.data_port = 0;
  ccfg.echo_period = std::chrono::milliseconds(0);
  NatNetUdpSender sender(scfg);
  ccfg.command_port = sender.command_port();
  NatNetUdpClient client(ccfg);
  sender.set_data_destination("239.255.42.99", client.bound_data_port());
  for (int k = 0; k < 3; ++k) {
    NatNetFrame f;
    f.frame_number = 5 + k;
    f.rigid_body_count = 1;
    f.rigid_bodies[0].id = 3;
    f.rigid_bodies[0].qw = 1.0f;
    f.rigid_bodies[0].params = 1;
    ASSERT_TRUE(sender.send_frame(f)) << "multicast send refused on loopback, frame " << k;
    MocapFrame mf;
    ASSERT_EQ(client.next_frame(std::chrono::milliseconds(5000), mf), SourceStatus::kFrame)
        << "multicast frame " << k << " not delivered on loopback within 5 s";
    EXPECT_EQ(mf.frame_number, 5 + k);
    ASSERT_EQ(mf.body_count, 1u);
    EXPECT_EQ(mf.bodies[0].body_id, 3);
  }
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

TEST(MocapDecode, RawFramePrintsZUpRow) {
  COFLOW_REQUIRE_NATNET_DATA();
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(run_mocap_decode(test::natnet_dir() + "/mocapframe_packet_v3.bin", 'y', out, err), 0)
      << err.str();
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0], "frame,timestamp_s,body_id,x,y,z,qx,qy,qz,qw,valid,latency_ms");
  double x, y, z, qx, qy, qz, qw, ts;
  int frame, id, valid;
  char lat[16];
  ASSERT_EQ(std::sscanf(l[1].c_str(), "%d,%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%15s", &frame, &ts,
                        &id, &x, &y, &z, &qx, &qy, &qz, &qw, &valid, lat),
            12);
  EXPECT_EQ(frame, 162734);
  EXPECT_EQ(id, 2);
  // Motive Y-up (0.17, 1.45, -0.73) -> coflow Z-up (x, -z, y) = (0.17, 0.73, 1.45).
  EXPECT_NEAR(x, 0.17, 0.005);
  EXPECT_NEAR(y, 0.73, 0.005);
  EXPECT_NEAR(z, 1.45, 0.005);
  EXPECT_NEAR(std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw), 1.0, 1e-5);
  EXPECT_GE(qw, 0.0);
  EXPECT_EQ(valid, 1);
  EXPECT_STREQ(lat, "nan");  // no server info in a lone frame packet: clock unknown
  EXPECT_TRUE(err.str().empty());
}

TEST(MocapDecode, ServerInfoThenFrameGivesLatency) {
  COFLOW_REQUIRE_NATNET_DATA();
  auto both = test::natnet_file("serverinfo_packet_v3.bin");
  const auto frame = test::natnet_file("mocapframe_packet_v3.bin");
  both.insert(both.end(), frame.begin(), frame.end());
  const std::string path = temp_path("info_and_frame.bin");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(both.data()), static_cast<long>(both.size()));
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(run_mocap_decode(path, 'y', out, err), 0) << err.str();
  const auto l = lines_of(out.str());
  ASSERT_EQ(l.size(), 2u);
  const double latency_ms = std::stod(l[1].substr(l[1].rfind(',') + 1));
  EXPECT_NEAR(latency_ms, 5.50, 0.005);  // SampleClient: System latency : 5.50 ms
}

TEST(MocapDecode, CaptureGivesOneRowPerFrameAndZUpAxisIsIdentity) {
  COFLOW_REQUIRE_NATNET_DATA();
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(run_mocap_decode(test::natnet_dir() + "/traffic.pcapng", 'y', out, err), 0)
      << err.str();
  EXPECT_EQ(lines_of(out.str()).size(), 1u + 518u);
  std::ostringstream outz;
  ASSERT_EQ(run_mocap_decode(test::natnet_dir() + "/mocapframe_packet_v3.bin", 'z', outz, err), 0);
  const auto l = lines_of(outz.str());
  ASSERT_EQ(l.size(), 2u);
  // With --up-axis z the stream is taken as Z-up already: positions pass unchanged.
  double v[3];
  ASSERT_EQ(std::sscanf(l[1].c_str(), "%*d,%*f,%*d,%lf,%lf,%lf", &v[0], &v[1], &v[2]), 3);
  EXPECT_NEAR(v[0], 0.17, 0.005);
  EXPECT_NEAR(v[1], 1.45, 0.005);
  EXPECT_NEAR(v[2], -0.73, 0.005);
}

TEST(MocapDecode, BadInputExitsTwoWithOneLine) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(run_mocap_decode("/nonexistent/file.bin", 'y', out, err), 2);
  EXPECT_EQ(lines_of(err.str()).size(), 1u);
  const std::string junk = temp_path("junk.bin");
  write_text(junk, "x");
  std::ostringstream err2;
  EXPECT_EQ(run_mocap_decode(junk, 'y', out, err2), 2);
  EXPECT_EQ(lines_of(err2.str()).size(), 1u);
  EXPECT_TRUE(out.str().empty());  // not even the header for a bad file
  EXPECT_NE(err2.str().find(junk), std::string::npos);
  std::ostringstream err3;
  EXPECT_EQ(run_mocap_decode(junk, 'x', out, err3), 2);
  EXPECT_EQ(lines_of(err3.str()).size(), 1u);
  if (test::have_natnet_data()) {
    // A frame whose rigid-body count is inflated.
    auto bytes = test::natnet_file("mocapframe_packet_v3.bin");
    bytes[4 + 4 + 4 + 4 + 60] = 0x7F;
    const std::string bad = temp_path("bad_frame.bin");
    std::ofstream(bad, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
    std::ostringstream err4;
    EXPECT_EQ(run_mocap_decode(bad, 'y', out, err4), 2);
    EXPECT_EQ(lines_of(err4.str()).size(), 1u);
  } else if (test::natnet_data_required()) {
    ADD_FAILURE() << "recorded NatNet data not found in " << test::natnet_dir()
                  << " and CI is set: the inflated frame was not tried";
  }
}

// GIVEN a capture in which one frame was corrupted WHEN it is decoded THEN every other
// frame is printed, one line at the end says how many packets were dropped, and the exit
// status is 2 (the file was not whole).
TEST(MocapDecode, ACorruptedFrameInACaptureIsCountedAndExitsTwo) {
  COFLOW_REQUIRE_NATNET_DATA();
  std::ostringstream whole_out, whole_err;
  ASSERT_EQ(run_mocap_decode(test::natnet_dir() + "/traffic.pcapng", 'y', whole_out, whole_err), 0);
  const std::size_t whole_rows = lines_of(whole_out.str()).size();
  auto bytes = test::natnet_file("traffic.pcapng");
  // Inflate the rigid-body count of the first frame of data after the middle of the file
  // (message id 7, little-endian, then the payload length, frame number and body count).
  std::size_t at = bytes.size() / 2;
  for (; at + 16 < bytes.size(); ++at) {
    if (bytes[at] == 7 && bytes[at + 1] == 0 && bytes[at + 2] > 0x40) break;
  }
  ASSERT_LT(at + 16, bytes.size());
  for (std::size_t k = at + 8; k < at + 12; ++k) bytes[k] = 0xFF;  // a negative count
  const std::string bad = temp_path("corrupt.pcapng");
  std::ofstream(bad, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
  std::ostringstream out, err;
  EXPECT_EQ(run_mocap_decode(bad, 'y', out, err), 2);
  const auto errs = lines_of(err.str());
  ASSERT_EQ(errs.size(), 1u) << err.str();
  EXPECT_NE(errs[0].find("1 of "), std::string::npos) << errs[0];
  EXPECT_NE(errs[0].find("dropped"), std::string::npos) << errs[0];
  // The frame that did not decode is the only one missing (its bodies' rows).
  const std::size_t rows = lines_of(out.str()).size();
  EXPECT_LT(rows, whole_rows);
  EXPECT_GE(rows + 4, whole_rows);
}

}  // namespace
}  // namespace coflow::mocap
