// The PX4 wire types on real Fast DDS (loopback profile, this test's own domain): a writer with
// PX4's QoS and the bridge's reader match and exchange samples under PX4's type name, the
// bridge's writers reach a reader with PX4's QoS, and a reliable reader -- the classic "no
// data" mistake -- is reported as incompatible instead of silently getting nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>

#include "coflow/dds/endpoints.hpp"
#include "coflow/px4/io/convert.hpp"
#include "coflow/px4/io/topics.hpp"
#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::px4;
using namespace coflow::px4::io;
using coflow::dds::Participant;
using coflow::dds::ParticipantOptions;
using coflow::dds::Reader;
using coflow::dds::Waiter;
using coflow::dds::Writer;

ParticipantOptions options() {
  ParticipantOptions o;
  o.domain_id = coflow::testing::test_domain_id();
  return o;  // no topic prefix: PX4's names exactly (the domain isolates the test)
}

template <class Pred>
bool wait_until(Waiter& w, std::chrono::milliseconds timeout, Pred pred) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto seen = w.generation();
    if (pred()) return true;
    if (!w.wait_until(seen, until)) return pred();
  }
}

// Best effort may drop a sample: write, wait (bounded) for it, write again; at most 25 times.
template <class Writer, class Reader, class T>
bool write_until_taken(Writer& writer, Reader& reader, const T& sample, T& got, Waiter& w) {
  for (int attempt = 0; attempt < 25; ++attempt) {
    const auto seen = w.generation();
    writer.write(sample);
    if (reader.take(got)) return true;
    w.wait_for(seen, 200ms);
    if (reader.take(got)) return true;
  }
  return false;
}

class Px4Dds : public ::testing::Test {
 protected:
  coflow::testing::ShmJanitor janitor_;
};

using W116 = Wire<Release::kV1_16>;
using P116 = Px4Topics<Release::kV1_16>;

// PX4's reader of an fmu/in topic keeping `depth` samples (twice its uORB queue).
coflow::dds::QosTiming px4_queue(int depth) {
  coflow::dds::QosTiming t;
  t.history_depth = depth;
  return t;
}

TEST_F(Px4Dds, BridgeReaderGetsPx4sTransientLocalBestEffortStatus) {
  Participant px4_side(options());
  Participant bridge(options());
  Waiter w;
  Writer<P116::VehicleStatus> writer(px4_side, P116::VehicleStatus::in("px4_1"), &w);
  Reader<P116::VehicleStatus> reader(bridge, P116::VehicleStatus::in("px4_1"), &w);
  EXPECT_EQ(reader.name(), "rt/px4_1/fmu/out/vehicle_status_v1");
  ASSERT_TRUE(
      wait_until(w, 5000ms, [&] { return reader.matched() >= 1 && writer.matched() >= 1; }));
  EXPECT_EQ(reader.stats().incompatible_qos.load(), 0U);
  EXPECT_FALSE(bridge.get().find_type(kVehicleStatusType).empty());

  Px4Status s;
  s.arming = ArmingState::kArmed;
  s.nav_state = nav::kOffboard;
  s.system_id = 9;
  W116::VehicleStatus m;
  from_core(s, m);
  W116::VehicleStatus got;
  ASSERT_TRUE(write_until_taken(writer, reader, m, got, w));
  Px4Status back;
  const char* why = nullptr;
  ASSERT_TRUE(to_core(got, back, &why));
  EXPECT_TRUE(back.armed());
  EXPECT_EQ(back.nav_state, nav::kOffboard);
  EXPECT_EQ(back.system_id, 9);
}

TEST_F(Px4Dds, BridgeWritersReachAReaderWithPx4sQos) {
  Participant px4_side(options());
  Participant bridge(options());
  using W = Wire<Release::kV1_15>;
  using P = Px4Topics<Release::kV1_15>;
  Waiter w;
  Writer<P::VehicleCommand> cmd_writer(bridge, P::VehicleCommand::in(""), &w);
  Writer<P::ActuatorMotors> motors_writer(bridge, P::ActuatorMotors::in(""), &w);
  Reader<P::VehicleCommand> cmd_reader(px4_side, P::VehicleCommand::in(""), &w, px4_queue(16));
  Reader<P::ActuatorMotors> motors_reader(px4_side, P::ActuatorMotors::in(""), &w, px4_queue(4));
  ASSERT_TRUE(wait_until(w, 5000ms, [&] {
    return cmd_reader.matched() >= 1 && motors_reader.matched() >= 1 && cmd_writer.matched() >= 1 &&
           motors_writer.matched() >= 1;
  }));

  W::VehicleCommand c;
  ASSERT_TRUE(from_core(arm_command(Px4Status{}, true), 42, c));
  W::VehicleCommand got_c;
  ASSERT_TRUE(write_until_taken(cmd_writer, cmd_reader, c, got_c, w));
  Px4Command back;
  to_core(got_c, back);
  EXPECT_EQ(back.command, cmd::kComponentArmDisarm);
  EXPECT_EQ(back.param1, 1.0F);

  MotorSetpoint sp;
  sp.control.fill(0.25F);
  W::ActuatorMotors m;
  from_core(sp, 43, m);
  W::ActuatorMotors got_m;
  ASSERT_TRUE(write_until_taken(motors_writer, motors_reader, m, got_m, w));
  EXPECT_EQ(got_m.control_()[3], 0.25F);
}

TEST_F(Px4Dds, AReliableReaderOfAPx4TopicIsReportedIncompatible) {
  Participant px4_side(options());
  Participant bridge(options());
  using P = Px4Topics<Release::kV1_14>;
  Waiter w;
  Writer<P::VehicleOdometry> writer(px4_side, P::VehicleOdometry::in(""), &w);
  P::VehicleOdometry reliable = P::VehicleOdometry::in("");
  reliable.reader_qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  Reader<P::VehicleOdometry> reader(bridge, reliable, &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.stats().incompatible_qos.load() > 0; }));
  EXPECT_EQ(reader.matched(), 0);
}

TEST_F(Px4Dds, TheAgentsShippedProfileTalksToCoflowOnLoopbackOnly) {
  ParticipantOptions agent_options = options();
  agent_options.profile_file = coflow::dds::deploy_dir() + "/profiles/px4_agent.xml";
  agent_options.profile = "px4_agent";
  Participant agent(agent_options);  // stands for MicroXRCEAgent's participant
  Participant bridge(options());
  using W = Wire<Release::kV1_15>;
  using P = Px4Topics<Release::kV1_15>;
  Waiter w;
  Writer<P::VehicleOdometry> writer(agent, P::VehicleOdometry::in(""), &w);
  Reader<P::VehicleOdometry> reader(bridge, P::VehicleOdometry::in(""), &w);
  ASSERT_TRUE(
      wait_until(w, 5000ms, [&] { return reader.matched() >= 1 && writer.matched() >= 1; }));
  W::VehicleOdometry m;
  m.pose_frame_(1);
  m.q_({1.0F, 0.0F, 0.0F, 0.0F});
  W::VehicleOdometry got;
  ASSERT_TRUE(write_until_taken(writer, reader, m, got, w));
  EXPECT_EQ(got.pose_frame_(), 1);
  const auto sockets = coflow::testing::udp_sockets_of(getpid());
  ASSERT_FALSE(sockets.empty());
  for (const auto& s : sockets) EXPECT_EQ(s.local_address, "127.0.0.1") << "port " << s.local_port;
}

}  // namespace
