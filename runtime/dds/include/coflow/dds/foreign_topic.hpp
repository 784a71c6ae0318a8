#pragma once
// A topic of another system's wire, for the endpoints of endpoints.hpp beside coflow's own
// (topics.hpp): PX4's uXRCE-DDS topics (hardware_bridge/px4/io topics.hpp). That system fixes
// what coflow's table says by class: the name, made at run time for a vehicle
// ("rt/uav_1/fmu/out/vehicle_odometry"); the type name, that under which TypeSupport registers
// (PX4's "px4_msgs::msg::dds_::VehicleOdometry_"); and the QoS of its writers and of its
// readers, whichever side creates them. A foreign type has no invalid_reason() of coflow's
// (validate.hpp): its samples are checked by `invalid_reason` when one is given, else by the
// caller after conversion.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

namespace coflow::dds {

template <class T, class TS>
struct ForeignTopic {
  using Type = T;
  using TypeSupport = TS;
  std::string name;  // DDS topic name; the participant's topic prefix goes in front
  eprosima::fastdds::dds::DataWriterQos writer_qos;  // of every writer of the topic
  eprosima::fastdds::dds::DataReaderQos reader_qos;  // of every reader of the topic
  // Why a sample is dropped (and counted, as invalid_reason()'s are); nullptr: none is.
  const char* (*invalid_reason)(const T&){nullptr};
};

}  // namespace coflow::dds
