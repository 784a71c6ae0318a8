#include "coflow/dds/qos.hpp"

#include <cmath>

namespace coflow::dds {

namespace fdds = eprosima::fastdds::dds;

std::string_view to_string(QosClass q) {
  switch (q) {
    case QosClass::kClock:
      return "clock";
    case QosClass::kSensor:
      return "sensor";
    case QosClass::kCommand:
      return "command";
    case QosClass::kPeerState:
      return "peer_state";
    case QosClass::kState:
      return "state";
    case QosClass::kEvent:
      return "event";
    case QosClass::kLog:
      return "log";
  }
  return "?";
}

const char* to_string(Delivery d) { return d == Delivery::kDurable ? "durable" : "latest_value"; }

bool is_stream(QosClass q) {
  return q == QosClass::kSensor || q == QosClass::kCommand || q == QosClass::kPeerState;
}

namespace {

// Keys per topic: agent ids 1..16 (scenario::kMaxTeamSize), the payload's body 0, and the
// obstacles a planner can know (planner::kMaxObstacles = 128), with room to spare. Only a
// limit: Fast DDS allocates samples as they come, not up to it.
constexpr int kMaxInstances = 256;
// A planner's decisions over a flight: its obstacles (planner::kMaxObstacles), holds and
// releases; a standby that starts late replays them all (docs/failsafe.md).
constexpr int kLogDepth = 1024;

eprosima::fastrtps::Duration_t seconds(double s) {
  const double whole = std::floor(s);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(whole),
                                        static_cast<uint32_t>((s - whole) * 1e9));
}

template <class Qos>
void common(Qos& q, const TopicInfo& t, double deadline_periods, const QosTiming& timing,
            Delivery delivery) {
  // No data sharing. Fast DDS 2.9.1 would pick it (AUTO) only for the unkeyed bounded
  // types (clock, setpoint, mission, path); each such reader then gets a listener
  // thread of its own, woken per sample, while reliable heartbeats and acknowledgements
  // still go over UDP. Measured on this 2-core VM: more CPU per lockstep tick and a
  // slower clock round trip than plain UDP loopback (docs/benchmarks.md).
  q.data_sharing().off();
  // Latest value: every stream as a sensor's (best effort, volatile, newest only), with no
  // manual liveliness (whose assertions are traffic of their own and whose short leases
  // would flap on a lossy link: the age of the newest sample says the same).
  const QosClass cls =
      delivery == Delivery::kLatestValue && is_stream(t.qos) ? QosClass::kSensor : t.qos;
  switch (cls) {
    case QosClass::kClock:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      // Transient local: a tick written before a reader matched reaches it at the match
      // (lockstep never resends, runtime/node/include/coflow/node/ticks.hpp).
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case QosClass::kSensor:
      q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case QosClass::kCommand:
    case QosClass::kPeerState:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      // Transient local, like the clock: each of these is a lockstep tick's input, and one
      // written while a reader was still matching must reach it all the same.
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = t.qos == QosClass::kPeerState ? 2 : 1;
      if (t.period_s > 0.0) {
        // Manual liveliness catches a hung loop, which AUTOMATIC does not (fastdds-notes.md).
        q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
        q.liveliness().lease_duration = seconds(timing.lease_periods * t.period_s);
      }
      break;
    case QosClass::kState:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case QosClass::kEvent:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 8;
      break;
    case QosClass::kLog:
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = kLogDepth;
      break;
  }
  if (t.exclusive) q.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  if (timing.history_depth > 0 && cls == t.qos) q.history().depth = timing.history_depth;
  // Room for every key a team can have: Fast DDS's default is 10 instances, so the 11th
  // agent's onboard state, command and state were refused by the writer and the reader
  // (a team of 11 stalled at tick 0), and an 11th obstacle would have been refused too.
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = q.history().depth;
  q.resource_limits().max_samples = kMaxInstances * q.history().depth;
  if (t.period_s > 0.0 && (t.qos == QosClass::kSensor || t.qos == QosClass::kCommand ||
                           t.qos == QosClass::kPeerState)) {
    q.deadline().period = seconds(deadline_periods * t.period_s);
  }
}

}  // namespace

fdds::DataWriterQos writer_qos(const TopicInfo& topic, const QosTiming& timing, Delivery delivery) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  common(q, topic, timing.writer_deadline_periods, timing, delivery);
  // Keyed state must reach a late joiner even before its first heartbeat: push mode.
  q.reliable_writer_qos().times.heartbeatPeriod = seconds(0.1);
  // Heartbeats only every heartbeatPeriod, not piggybacked on data. Fast DDS 2.9.1
  // piggybacks one on every sample once the history is full, which keep-last-1 always
  // is, so every reliable sample drew an ACKNACK: a timer wake-up in the reader and a
  // receive-thread wake-up in the writer, per sample (docs/benchmarks.md). On loopback
  // a lost sample is then repaired within one heartbeat period (100 ms) instead of at
  // the next write; lockstep already repeats an unanswered tick after 100 ms.
  q.reliable_writer_qos().disable_heartbeat_piggyback = true;
  if (topic.exclusive)
    q.ownership_strength().value = static_cast<std::uint32_t>(timing.ownership_strength);
  return q;
}

fdds::DataReaderQos reader_qos(const TopicInfo& topic, const QosTiming& timing, Delivery delivery) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  common(q, topic, timing.reader_deadline_periods, timing, delivery);
  if (q.liveliness().kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) {
    // A reader asks for at least the writer's kind with a lease no shorter than offered.
    q.liveliness().lease_duration = seconds(timing.lease_periods * topic.period_s);
  }
  return q;
}

}  // namespace coflow::dds
