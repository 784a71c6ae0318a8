// The PX4 topic table: names per release and namespace, and docs/hardware.md agrees with it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "coflow/px4/io/topics.hpp"

namespace {

using namespace coflow::px4;
using namespace coflow::px4::io;

TEST(Px4Topics, EveryTopicHasARow) {
  for (Px4Topic t :
       {Px4Topic::kOffboardControlMode, Px4Topic::kVehicleCommand, Px4Topic::kActuatorMotors,
        Px4Topic::kVehicleThrustSetpoint, Px4Topic::kVehicleTorqueSetpoint,
        Px4Topic::kVehicleOdometry, Px4Topic::kVehicleStatus})
    EXPECT_EQ(row(t).topic, t);
}

TEST(Px4Topics, NamesFollowPx4sClient) {
  EXPECT_EQ(topic_name(Px4Topic::kVehicleStatus, Release::kV1_14, ""), "rt/fmu/out/vehicle_status");
  EXPECT_EQ(topic_name(Px4Topic::kVehicleStatus, Release::kV1_15, ""), "rt/fmu/out/vehicle_status");
  EXPECT_EQ(topic_name(Px4Topic::kVehicleStatus, Release::kV1_16, ""),
            "rt/fmu/out/vehicle_status_v1");
  EXPECT_EQ(topic_name(Px4Topic::kVehicleCommand, Release::kV1_16, "px4_1"),
            "rt/px4_1/fmu/in/vehicle_command");
  EXPECT_EQ(topic_name(Px4Topic::kActuatorMotors, Release::kV1_15, "uav2"),
            "rt/uav2/fmu/in/actuator_motors");
  EXPECT_EQ(topic_name(Px4Topic::kVehicleOdometry, Release::kV1_16, ""),
            "rt/fmu/out/vehicle_odometry");
}

TEST(Px4Topics, ReleasesAndNamespacesAreParsedStrictly) {
  EXPECT_EQ(parse_release("1.14"), Release::kV1_14);
  EXPECT_EQ(parse_release("v1.15"), Release::kV1_15);
  EXPECT_EQ(parse_release("1.16.2"), Release::kV1_16);
  for (const char* bad : {"", "1.13", "1.17", "1.16.", "1.16.x", "116", "v", "1.1"})
    EXPECT_FALSE(parse_release(bad).has_value()) << bad;
  EXPECT_TRUE(valid_namespace(""));
  EXPECT_TRUE(valid_namespace("px4_1"));
  for (const char* bad : {"1px4", "px4/1", "px 4", "_x", "x-y"})
    EXPECT_FALSE(valid_namespace(bad)) << bad;
  EXPECT_FALSE(valid_namespace(std::string(65, 'a')));
}

TEST(Px4Topics, DirectActuatorNeeds115) {
  EXPECT_FALSE(supports_direct_actuator(Release::kV1_14));
  EXPECT_TRUE(supports_direct_actuator(Release::kV1_15));
  EXPECT_FALSE(row(Px4Topic::kActuatorMotors).in_stock_firmware[release_index(Release::kV1_14)]);
}

// One topic of Px4Topics<R>: named as PX4 names it, its type support registering the row's type
// name, and the QoS of each side by the direction: PX4 writes fmu/out best effort, transient
// local, keep last 1, and the bridge reads it best effort, volatile, keep last 1 (a reliable
// reader would never match); the bridge writes fmu/in best effort, volatile, keep last 1 (a
// late PX4 never gets an old "arm") and PX4 reads it best effort, volatile, keep last 8.
template <class Topic>
void expect_wire(Release r) {
  namespace fdds = eprosima::fastdds::dds;
  const Px4TopicRow& info = row(Topic::kTopic);
  const Topic t = Topic::in("uav_1");
  EXPECT_EQ(t.name, topic_name(Topic::kTopic, r, "uav_1"));
  typename Topic::TypeSupport type;
  EXPECT_EQ(std::string(type.getName()), info.type_name);
  EXPECT_EQ(t.invalid_reason, nullptr) << "PX4's samples are checked after conversion";
  const bool to_px4 = info.direction == Direction::kToPx4;
  EXPECT_EQ(t.writer_qos.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS) << t.name;
  EXPECT_EQ(t.writer_qos.durability().kind,
            to_px4 ? fdds::VOLATILE_DURABILITY_QOS : fdds::TRANSIENT_LOCAL_DURABILITY_QOS)
      << t.name;
  EXPECT_EQ(t.writer_qos.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << t.name;
  EXPECT_EQ(t.writer_qos.history().depth, 1) << t.name;
  EXPECT_EQ(t.reader_qos.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS) << t.name;
  EXPECT_EQ(t.reader_qos.durability().kind, fdds::VOLATILE_DURABILITY_QOS) << t.name;
  EXPECT_EQ(t.reader_qos.history().kind, fdds::KEEP_LAST_HISTORY_QOS) << t.name;
  EXPECT_EQ(t.reader_qos.history().depth, to_px4 ? 8 : 1) << t.name;
}

template <Release R>
void expect_release() {
  using P = Px4Topics<R>;
  expect_wire<typename P::OffboardControlMode>(R);
  expect_wire<typename P::VehicleCommand>(R);
  expect_wire<typename P::ActuatorMotors>(R);
  expect_wire<typename P::VehicleThrustSetpoint>(R);
  expect_wire<typename P::VehicleTorqueSetpoint>(R);
  expect_wire<typename P::VehicleOdometry>(R);
  expect_wire<typename P::VehicleStatus>(R);
}

TEST(Px4Topics, EachTopicIsBoundToItsRowsNameTypeAndEachSidesQos) {
  expect_release<Release::kV1_14>();
  expect_release<Release::kV1_15>();
  expect_release<Release::kV1_16>();
}

// The row docs/hardware.md must carry for a topic: uORB name, direction, type, the topic name
// per release (marked "(not stock)" where the release's default dds_topics.yaml lacks it) and
// the IDL folder of each release's layout.
std::string doc_row(const Px4TopicRow& r) {
  std::ostringstream s;
  s << "| `" << r.uorb_name << "` | " << (r.direction == Direction::kToPx4 ? "to PX4" : "from PX4")
    << " | `" << r.type_name << "` |";
  for (Release rel : kAllReleases) {
    s << " `" << topic_name(r.topic, rel, "") << "`";
    if (!r.in_stock_firmware[release_index(rel)]) s << " (not stock)";
    s << " |";
  }
  s << " " << r.layout << " |";
  return s.str();
}

TEST(Px4Topics, DocsShowTheSameTable) {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/docs/hardware.md");
  ASSERT_TRUE(in) << "docs/hardware.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  for (const Px4TopicRow& r : kPx4Topics) {
    const std::string line = doc_row(r);
    EXPECT_NE(doc.find(line), std::string::npos) << "missing or different row:\n" << line;
  }
}

}  // namespace
