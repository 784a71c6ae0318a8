#pragma once
// The one PX4 topic table: for every message the bridge exchanges with PX4's uXRCE-DDS
// client, its direction, uORB topic, registered type name, the message version per release
// (which becomes a "_v<N>" topic suffix from 1.16 on) and whether stock firmware of that
// release has it in its dds_topics.yaml. docs/hardware.md shows the same table (a test checks
// that both agree).
//
// Topic names, from PX4's uxrce_dds_client (utilities.hpp generate_topic_name):
//   rt/fmu/<in|out>/<topic>[_v<N>]   or, with a namespace (UXRCE_DDS_NS / -n), rt/<ns>/fmu/...
// QoS (same file, create_data_writer / create_data_reader): PX4's writers (fmu/out) are
// BEST_EFFORT, TRANSIENT_LOCAL, KEEP_LAST; its readers (fmu/in) BEST_EFFORT, VOLATILE,
// KEEP_LAST (depth twice the uORB queue). See qos.hpp for the bridge's side.
//
// Px4Topics<R> binds each row to its C++ type on release R once: the descriptor that
// coflow::dds's Writer and Reader take, on the bridge's side and on PX4's (the simulator's
// stand-in, tests), each with the QoS of its side.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "coflow/dds/foreign_topic.hpp"
#include "coflow/px4/io/wire.hpp"
#include "coflow/px4/release.hpp"

namespace coflow::px4::io {

enum class Px4Topic : std::uint8_t {
  kOffboardControlMode,
  kVehicleCommand,
  kActuatorMotors,
  kVehicleThrustSetpoint,
  kVehicleTorqueSetpoint,
  kVehicleOdometry,
  kVehicleStatus,
};

enum class Direction : std::uint8_t {
  kToPx4,    // rt/.../fmu/in/...: the bridge writes, PX4 reads
  kFromPx4,  // rt/.../fmu/out/...: PX4 writes, the bridge reads
};

struct Px4TopicRow {
  Px4Topic topic;
  Direction direction;
  std::string_view uorb_name;                    // topic name without prefix or version suffix
  std::string_view type_name;                    // registered DDS type name
  std::array<std::uint32_t, 3> message_version;  // per release 1.14, 1.15, 1.16
  std::array<bool, 3> in_stock_firmware;         // in that release's default dds_topics.yaml
  std::string_view layout;  // IDL folder of the layout per release, for people: "1.14/1.14/1.15"
};

// actuator_motors, vehicle_thrust_setpoint and vehicle_torque_setpoint entered PX4's default
// dds_topics.yaml with PR #22222 (after 1.14 branched): on 1.14 they must be added to the
// yaml and the firmware rebuilt. vehicle_status is MESSAGE_VERSION 1 in 1.16.
inline constexpr std::array<Px4TopicRow, 7> kPx4Topics{{
    {Px4Topic::kOffboardControlMode,
     Direction::kToPx4,
     "offboard_control_mode",
     kOffboardControlModeType,
     {0, 0, 0},
     {true, true, true},
     "1.14 1.15 1.15"},
    {Px4Topic::kVehicleCommand,
     Direction::kToPx4,
     "vehicle_command",
     kVehicleCommandType,
     {0, 0, 0},
     {true, true, true},
     "1.14 1.15 1.15"},
    {Px4Topic::kActuatorMotors,
     Direction::kToPx4,
     "actuator_motors",
     kActuatorMotorsType,
     {0, 0, 0},
     {false, true, true},
     "1.14 1.14 1.14"},
    {Px4Topic::kVehicleThrustSetpoint,
     Direction::kToPx4,
     "vehicle_thrust_setpoint",
     kVehicleThrustSetpointType,
     {0, 0, 0},
     {false, true, true},
     "1.14 1.14 1.14"},
    {Px4Topic::kVehicleTorqueSetpoint,
     Direction::kToPx4,
     "vehicle_torque_setpoint",
     kVehicleTorqueSetpointType,
     {0, 0, 0},
     {false, true, true},
     "1.14 1.14 1.14"},
    {Px4Topic::kVehicleOdometry,
     Direction::kFromPx4,
     "vehicle_odometry",
     kVehicleOdometryType,
     {0, 0, 0},
     {true, true, true},
     "1.14 1.14 1.14"},
    {Px4Topic::kVehicleStatus,
     Direction::kFromPx4,
     "vehicle_status",
     kVehicleStatusType,
     {0, 0, 1},
     {true, true, true},
     "1.14 1.15 1.16"},
}};

const Px4TopicRow& row(Px4Topic t);
constexpr std::size_t release_index(Release r) { return static_cast<std::size_t>(r); }

// The DDS topic name PX4 uses on release `r` for vehicle namespace `ns` ("" for none):
// "rt/[<ns>/]fmu/<in|out>/<uorb_name>[_v<N>]". Precondition: valid_namespace(ns).
std::string topic_name(Px4Topic t, Release r, std::string_view ns);

// The QoS of the writers and of the readers of a topic in direction `d` (qos.hpp): from PX4,
// PX4's writer and the bridge's reader; to PX4, the bridge's writer and PX4's reader.
eprosima::fastdds::dds::DataWriterQos writer_qos_of(Direction d);
eprosima::fastdds::dds::DataReaderQos reader_qos_of(Direction d);

// PX4 topic `Id` on release R as C++ type T with type support TS (wire.hpp).
template <Px4Topic Id, Release R, class T, class TS>
struct Px4WireTopic : dds::ForeignTopic<T, TS> {
  static constexpr Px4Topic kTopic = Id;
  // This topic of vehicle namespace `ns` ("" for none). Precondition: valid_namespace(ns).
  static Px4WireTopic in(std::string_view ns) {
    Px4WireTopic t;
    t.name = topic_name(Id, R, ns);
    t.writer_qos = writer_qos_of(row(Id).direction);
    t.reader_qos = reader_qos_of(row(Id).direction);
    return t;  // no check: the bridge checks after conversion, in the core's units
  }
};

// Every PX4 wire topic of release R, declared once for both sides of the wire:
//   dds::Reader<Px4Topics<R>::VehicleOdometry> r(p, Px4Topics<R>::VehicleOdometry::in(ns), &w);
template <Release R>
struct Px4Topics {
  using W = Wire<R>;
  using OffboardControlMode =
      Px4WireTopic<Px4Topic::kOffboardControlMode, R, typename W::OffboardControlMode,
                   typename W::OffboardControlModeType>;
  using VehicleCommand = Px4WireTopic<Px4Topic::kVehicleCommand, R, typename W::VehicleCommand,
                                      typename W::VehicleCommandType>;
  using ActuatorMotors = Px4WireTopic<Px4Topic::kActuatorMotors, R, typename W::ActuatorMotors,
                                      typename W::ActuatorMotorsType>;
  using VehicleThrustSetpoint =
      Px4WireTopic<Px4Topic::kVehicleThrustSetpoint, R, typename W::VehicleThrustSetpoint,
                   typename W::VehicleThrustSetpointType>;
  using VehicleTorqueSetpoint =
      Px4WireTopic<Px4Topic::kVehicleTorqueSetpoint, R, typename W::VehicleTorqueSetpoint,
                   typename W::VehicleTorqueSetpointType>;
  using VehicleOdometry = Px4WireTopic<Px4Topic::kVehicleOdometry, R, typename W::VehicleOdometry,
                                       typename W::VehicleOdometryType>;
  using VehicleStatus = Px4WireTopic<Px4Topic::kVehicleStatus, R, typename W::VehicleStatus,
                                     typename W::VehicleStatusType>;
};

}  // namespace coflow::px4::io
