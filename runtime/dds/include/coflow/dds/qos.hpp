#pragma once
// QoS per class, in this one place. Profiles in deploy/profiles/ configure only the
// participant (transports, discovery), so a profile never silently overrides these.

#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "coflow/dds/topics.hpp"

namespace coflow::dds {

// How a run's periodic streams (the sensor, command and peer_state classes) are delivered:
//   durable       reliable, transient local, manual liveliness: every sample of every tick
//                 reaches its reader, even one that matched late (lockstep, where tick k
//                 waits for exactly its inputs; runtime/node ticks.hpp);
//   latest_value  best effort, volatile, keep last 1 per key: a lost sample is replaced by
//                 the next one and never retransmitted late (the wall clock and hardware,
//                 over links that lose and delay packets: a retransmission holds every newer
//                 sample behind it). Consumers judge each input by its age, not by DDS
//                 liveliness. Tools use it too: a best-effort volatile reader matches a
//                 writer of either kind and never slows it down with acknowledgements.
// Events, state and the clock are reliable either way.
enum class Delivery { kLatestValue, kDurable };
const char* to_string(Delivery d);

// Deadline and liveliness are expressed in periods of the topic's nominal rate.
struct QosTiming {
  double writer_deadline_periods{2.0};  // offered: the writer promises this
  double reader_deadline_periods{3.0};  // requested: the reader complains after this
  double lease_periods{10.0};           // liveliness lease of command writers
  int history_depth{0};                 // > 0: keep this many per key instead of the class's
  // Exclusive topics: the writer's initial ownership strength (Writer::set_strength changes it
  // later); given at creation, so that no reader ever matches it with another.
  std::int32_t ownership_strength{0};
};

eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicInfo& topic,
                                                 const QosTiming& timing = {},
                                                 Delivery delivery = Delivery::kDurable);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicInfo& topic,
                                                 const QosTiming& timing = {},
                                                 Delivery delivery = Delivery::kDurable);
// The class's streams are periodic samples whose delivery depends on the run (above).
bool is_stream(QosClass q);

}  // namespace coflow::dds
