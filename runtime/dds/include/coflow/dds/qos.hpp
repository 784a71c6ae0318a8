#pragma once
// QoS per class, in this one place. Profiles in deploy/profiles/ configure only the
// participant (transports, discovery), so a profile never silently overrides these.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "coflow/dds/topics.hpp"

namespace coflow::dds {

// Deadline and liveliness are expressed in periods of the topic's nominal rate.
struct QosTiming {
  double writer_deadline_periods{2.0};  // offered: the writer promises this
  double reader_deadline_periods{3.0};  // requested: the reader complains after this
  double lease_periods{10.0};           // liveliness lease of command writers
  int history_depth{0};                 // > 0: keep this many per key instead of the class's
};

eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicInfo& topic,
                                                 const QosTiming& timing = {});
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicInfo& topic,
                                                 const QosTiming& timing = {});

}  // namespace coflow::dds
