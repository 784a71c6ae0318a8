// In-process DDS tests: real Fast DDS participants on the loopback profile, each test on
// its own domain and topic names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "coflow/dds/endpoints.hpp"
#include "coflow/testing/support.hpp"

namespace {

using namespace std::chrono_literals;
using coflow::dds::Participant;
using coflow::dds::ParticipantOptions;
using coflow::dds::QosTiming;
using coflow::dds::Reader;
using coflow::dds::Waiter;
using coflow::dds::Writer;
namespace msg = coflow::msg;

ParticipantOptions options() {
  ParticipantOptions o;
  o.domain_id = coflow::testing::test_domain_id();
  o.topic_prefix = coflow::testing::unique_topic_prefix();
  return o;
}

// Waits (bounded) until `pred` holds, re-checking on every notification.
template <class Pred>
bool wait_until(Waiter& w, std::chrono::milliseconds timeout, Pred pred) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto seen = w.generation();
    if (pred()) return true;
    if (!w.wait_until(seen, until)) return pred();
  }
}

class Dds : public ::testing::Test {
 protected:
  coflow::testing::ShmJanitor janitor_;
};

TEST_F(Dds, DefaultProfileBindsUdpToLoopbackOnly) {
  Participant p(options());
  Waiter w;
  Writer<decltype(coflow::dds::kMocapPoseTopic)> writer(p, coflow::dds::kMocapPoseTopic.of(1));
  Reader<decltype(coflow::dds::kMocapPoseTopic)> reader(p, coflow::dds::kMocapPoseTopic.of(1), &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  const auto sockets = coflow::testing::udp_sockets_of(getpid());
  ASSERT_FALSE(sockets.empty()) << "the loopback profile has a UDPv4 transport";
  for (const auto& s : sockets) {
    EXPECT_EQ(s.local_address, "127.0.0.1") << "port " << s.local_port;
  }
}

msg::MocapPose pose(std::uint64_t frame) {
  msg::MocapPose m;
  m.body_id(1);
  m.frame_number(frame);
  m.position_m().x(static_cast<double>(frame));
  m.orientation().w(1.0);
  m.valid(true);
  return m;
}

template <class TopicT, class Make>
void round_trip(const TopicT& topic, Make make) {
  Participant p(options());
  Waiter w;
  Writer<TopicT> writer(p, topic);
  Reader<TopicT> reader(p, topic, &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  typename TopicT::Type got;
  bool received = false;
  // Best effort may drop a sample on a busy machine: resend until one arrives (bounded).
  for (int i = 0; i < 50 && !received; ++i) {
    ASSERT_TRUE(writer.write(make()));
    received = wait_until(w, 100ms, [&] { return reader.take(got); });
  }
  ASSERT_TRUE(received) << std::string(topic.info.name);
  EXPECT_EQ(got, make());
}

TEST_F(Dds, SensorClassDelivers) {
  round_trip(coflow::dds::kMocapPoseTopic.of(1), [] { return pose(42); });
}

TEST_F(Dds, ClockClassDelivers) {
  round_trip(coflow::dds::kClockTopic, [] {
    msg::Clock c;
    c.step(7);
    c.sample_time_ns(35000000);
    c.dt_s(0.005);
    c.lockstep(true);
    return c;
  });
}

TEST_F(Dds, CommandClassDelivers) {
  round_trip(coflow::dds::kCommandTopic.of(2), [] {
    msg::ActuatorCommand c;
    c.agent_id(2);
    c.step(3);
    c.rotor_count(4);
    c.rotor_speed_rad_s({700, 710, 720, 730, 0, 0});
    return c;
  });
}

// GIVEN agent 2's onboard-state topic WHEN a sample of agent 3 comes on it THEN it is dropped
// and counted, and agent 2's own samples pass; a per-instance topic without an id, or a
// team topic with one, is refused when its endpoint is made.
TEST_F(Dds, APerAgentTopicCarriesItsOwnAgentsSamplesOnly) {
  Participant p(options());
  Waiter w;
  Writer<decltype(coflow::dds::kOnboardTopic)> writer(p, coflow::dds::kOnboardTopic.of(2));
  Reader<decltype(coflow::dds::kOnboardTopic)> reader(p, coflow::dds::kOnboardTopic.of(2), &w);
  EXPECT_EQ(reader.name(), p.full_name(coflow::dds::kOnboardTopic.info, 2));
  const std::string tail = "coflow/agent/onboard/2";
  ASSERT_GE(reader.name().size(), tail.size());
  EXPECT_EQ(reader.name().substr(reader.name().size() - tail.size()), tail);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  msg::OnboardState other;
  other.agent_id(3);
  other.orientation().w(1.0);
  msg::OnboardState own = other;
  own.agent_id(2);
  msg::OnboardState got;
  // Agent 3's first (a new sample would replace it in the reader's history of one)...
  for (int i = 0; i < 50 && reader.stats().dropped_invalid.load() == 0; ++i) {
    writer.write(other);
    wait_until(w, 100ms, [&] { return reader.take(got) || reader.stats().dropped_invalid > 0; });
  }
  EXPECT_GE(reader.stats().dropped_invalid.load(), 1u);
  EXPECT_EQ(reader.stats().samples.load(), 0u) << "agent 3's sample reached agent 2's reader";
  // ... then agent 2's own.
  bool received = false;
  for (int i = 0; i < 50 && !received; ++i) {
    writer.write(own);
    received = wait_until(w, 100ms, [&] { return reader.take(got); });
  }
  ASSERT_TRUE(received);
  EXPECT_EQ(got.agent_id(), 2u);
  EXPECT_THROW(Writer<decltype(coflow::dds::kOnboardTopic)>(p, coflow::dds::kOnboardTopic),
               coflow::dds::DdsError);
  EXPECT_THROW(Writer<decltype(coflow::dds::kSetpointTopic)>(p, coflow::dds::kSetpointTopic.of(1)),
               coflow::dds::DdsError);
}

// Latest value (the wall clock, tools): every stream best effort, volatile and newest only,
// with no manual liveliness; durable (lockstep): as the class says. Events are reliable
// either way.
TEST(Qos, LatestValueStreamsAreBestEffortAndDurableOnesReliable) {
  namespace fdds = eprosima::fastdds::dds;
  using coflow::dds::Delivery;
  for (const auto& t : {coflow::dds::kOnboardTopic.info, coflow::dds::kCommandTopic.info,
                        coflow::dds::kAgentStateTopic.info, coflow::dds::kSetpointTopic.info}) {
    const auto w = coflow::dds::writer_qos(t, {}, Delivery::kLatestValue);
    const auto r = coflow::dds::reader_qos(t, {}, Delivery::kLatestValue);
    EXPECT_EQ(w.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS) << t.name;
    EXPECT_EQ(r.durability().kind, fdds::VOLATILE_DURABILITY_QOS) << t.name;
    EXPECT_EQ(r.history().depth, 1) << t.name;
    EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS) << t.name;
    const auto d = coflow::dds::writer_qos(t, {}, Delivery::kDurable);
    EXPECT_EQ(d.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << t.name;
    EXPECT_EQ(d.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << t.name;
  }
  for (const auto& t : {coflow::dds::kMissionTopic.info, coflow::dds::kClockTopic.info,
                        coflow::dds::kObstacleTopic.info}) {
    EXPECT_EQ(coflow::dds::writer_qos(t, {}, Delivery::kLatestValue).reliability().kind,
              fdds::RELIABLE_RELIABILITY_QOS)
        << t.name;
  }
}

TEST_F(Dds, StateClassReachesALateJoiner) {
  Participant p(options());
  Writer<decltype(coflow::dds::kObstacleTopic)> writer(p, coflow::dds::kObstacleTopic);
  msg::Obstacle o;
  o.id(5);
  o.center_m().x(3.0);
  o.radius_m(0.3);
  ASSERT_TRUE(writer.write(o));
  // The reader is created after the sample was written: transient local must deliver it.
  Waiter w;
  Reader<decltype(coflow::dds::kObstacleTopic)> reader(p, coflow::dds::kObstacleTopic, &w);
  msg::Obstacle got;
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.take(got); }));
  EXPECT_EQ(got, o);
}

// Lockstep never resends (coflow/node/ticks.hpp): a tick, a command or an agent state
// written before a reader in another participant matched must still reach it. The same
// sample misses a reader that asks for volatile durability (the old QoS of the clock and
// command classes), which is what made every node resend on a time-out.
template <class TopicT>
void reaches_a_reader_that_matched_late(const TopicT& topic, const typename TopicT::Type& first,
                                        const typename TopicT::Type& second) {
  Participant pw(options());
  Participant pr(options());
  Writer<TopicT> writer(pw, topic);
  ASSERT_TRUE(writer.write(first));  // nobody is listening yet
  Waiter w;
  Reader<TopicT> reader(pr, topic, &w);
  // A volatile reader beside it: the negative control.
  namespace fdds = eprosima::fastdds::dds;
  fdds::DataReaderQos vq = coflow::dds::reader_qos(topic.info);
  vq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  struct Wake : fdds::DataReaderListener {
    explicit Wake(Waiter& waiter) : w(waiter) {}
    void on_data_available(fdds::DataReader*) override { w.notify(); }
    Waiter& w;
  } wake(w);
  fdds::DataReader* volatile_r = pr.subscriber().create_datareader(&pr.topic(topic), vq, &wake);
  ASSERT_NE(volatile_r, nullptr);
  typename TopicT::Type got;
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.take(got); }))
      << "the late reader never got the sample";
  EXPECT_EQ(got, first);
  // Once both are matched, a second sample reaches both; the volatile one never saw the first.
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return writer.matched() >= 2; }));
  ASSERT_TRUE(writer.write(second));
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.take(got); }));
  EXPECT_EQ(got, second);
  typename TopicT::Type v;
  fdds::SampleInfo info;
  bool took_second = false, took_first = false;
  EXPECT_TRUE(wait_until(w, 5000ms, [&] {
    while (volatile_r->take_next_sample(&v, &info) == ReturnCode_t::RETCODE_OK) {
      took_first = took_first || v == first;
      took_second = took_second || v == second;
    }
    return took_second;
  }));
  EXPECT_FALSE(took_first) << "a volatile reader got the sample written before it matched";
  pr.subscriber().delete_datareader(volatile_r);
}

TEST_F(Dds, LockstepInputsReachAReaderThatMatchedAfterTheWrite) {
  msg::Clock c1, c2;
  c1.step(0);
  c1.dt_s(0.005);
  c2.step(1);
  c2.dt_s(0.005);
  reaches_a_reader_that_matched_late(coflow::dds::kClockTopic, c1, c2);
  msg::ActuatorCommand a1, a2;
  a1.agent_id(1);
  a1.step(0);
  a2.agent_id(1);
  a2.step(1);
  reaches_a_reader_that_matched_late(coflow::dds::kCommandTopic.of(1), a1, a2);
  msg::AgentState s1, s2;
  s1.agent_id(2);
  s2 = s1;
  s2.step(1);
  reaches_a_reader_that_matched_late(coflow::dds::kAgentStateTopic.of(2), s1, s2);
}

TEST_F(Dds, EventClassDelivers) {
  round_trip(coflow::dds::kMissionTopic, [] {
    msg::Mission m;
    m.command(msg::MISSION_GO);
    m.sequence_number(1);
    m.goal_m().x(6.0);
    return m;
  });
}

TEST_F(Dds, NonFiniteSampleIsDroppedAndCounted) {
  Participant p(options());
  Waiter w;
  Writer<decltype(coflow::dds::kMocapPoseTopic)> writer(p, coflow::dds::kMocapPoseTopic.of(1));
  Reader<decltype(coflow::dds::kMocapPoseTopic)> reader(p, coflow::dds::kMocapPoseTopic.of(1), &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  msg::MocapPose bad = pose(1);
  bad.position_m().y(std::nan(""));
  msg::MocapPose got = pose(7);  // what the caller had: a rejected sample must not touch it
  // Resend (best effort) until the reader has seen and dropped at least one.
  for (int i = 0; i < 50 && reader.stats().dropped_invalid.load() == 0; ++i) {
    writer.write(bad);
    wait_until(w, 100ms, [&] { return reader.take(got) || reader.stats().dropped_invalid > 0; });
  }
  EXPECT_GE(reader.stats().dropped_invalid.load(), 1u);
  EXPECT_EQ(reader.stats().samples.load(), 0u) << "a NaN pose reached the application";
  EXPECT_EQ(got.frame_number(), 7u);
  EXPECT_TRUE(std::isfinite(got.position_m().y()))
      << "the rejected sample was left in the caller's variable";
}

// GIVEN another system's topic (foreign_topic.hpp: its own name, its QoS, its own check; PX4's
// are in hardware_bridge/px4/io) WHEN written and read THEN the DDS name is the prefix and that
// name only, delivery follows the given QoS (reliable, transient local: a sample written before
// the match arrives), and the topic's check, not coflow's invalid_reason(), drops samples.
TEST_F(Dds, AForeignTopicKeepsItsNameQosAndCheck) {
  namespace fdds = eprosima::fastdds::dds;
  using Foreign = coflow::dds::ForeignTopic<msg::Clock, msg::ClockPubSubType>;
  Foreign topic;
  topic.name = "vendor/clock";
  topic.writer_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  topic.writer_qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  topic.writer_qos.history().depth = 8;
  topic.reader_qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  topic.reader_qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  topic.reader_qos.history().depth = 8;
  topic.invalid_reason = [](const msg::Clock& c) -> const char* {
    return c.step() % 2 == 1 ? "odd step" : nullptr;
  };
  const ParticipantOptions o = options();
  Participant p(o);
  Waiter w;
  Writer<Foreign> writer(p, topic, &w);
  msg::Clock c;
  c.dt_s(-1.0);  // coflow's check would drop this; the foreign topic's does not
  c.step(1);
  ASSERT_TRUE(writer.write(c));
  c.step(2);
  ASSERT_TRUE(writer.write(c));
  Reader<Foreign> reader(p, topic, &w);
  EXPECT_EQ(reader.name(), o.topic_prefix + "vendor/clock");
  msg::Clock got;
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.take(got); }));
  EXPECT_EQ(got.step(), 2u);
  EXPECT_EQ(got.dt_s(), -1.0);
  EXPECT_EQ(reader.stats().dropped_invalid.load(), 1u);
  EXPECT_EQ(reader.stats().incompatible_qos.load(), 0u);
  // The writer's waiter hears its match.
  EXPECT_TRUE(wait_until(w, 5000ms, [&] { return writer.matched() >= 1; }));
}

// GIVEN a 100 Hz sensor stream WHEN the writer stops THEN the reader's requested
// deadline (3 periods = 30 ms) is reported missed, within a bound far below the
// participant lease.
TEST_F(Dds, MissedDeadlineIsDetectedWithinItsBound) {
  Participant p(options());
  Waiter w;
  Writer<decltype(coflow::dds::kMocapPoseTopic)> writer(p, coflow::dds::kMocapPoseTopic.of(1));
  Reader<decltype(coflow::dds::kMocapPoseTopic)> reader(p, coflow::dds::kMocapPoseTopic.of(1), &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  msg::MocapPose got;
  for (std::uint64_t k = 0; k < 20; ++k) {  // a few periods of a live stream
    writer.write(pose(k));
    wait_until(w, 10ms, [&] { return reader.take(got); });
  }
  const auto before = reader.stats().deadline_missed.load();
  const auto stopped = std::chrono::steady_clock::now();
  ASSERT_TRUE(
      wait_until(w, 2000ms, [&] { return reader.stats().deadline_missed.load() > before; }));
  const auto detect_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - stopped)
                             .count();
  // The requested deadline is 30 ms; 500 ms leaves room for a loaded 2-core CI machine
  // and is still 4x below the 2 s participant lease that would otherwise be the only cue.
  EXPECT_LT(detect_ms, 500) << "deadline miss noticed after " << detect_ms << " ms";
  RecordProperty("deadline_detect_ms", static_cast<int>(detect_ms));
}

// GIVEN a command writer (manual-by-topic liveliness, lease 10 periods = 50 ms) WHEN it
// stops asserting THEN the reader sees its liveliness lost.
TEST_F(Dds, LostLivelinessIsDetectedWithinItsBound) {
  Participant p(options());
  Waiter w;
  Writer<decltype(coflow::dds::kCommandTopic)> writer(p, coflow::dds::kCommandTopic.of(1));
  Reader<decltype(coflow::dds::kCommandTopic)> reader(p, coflow::dds::kCommandTopic.of(1), &w);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  msg::ActuatorCommand c;
  c.agent_id(1);
  c.rotor_count(4);
  msg::ActuatorCommand got;
  for (std::uint64_t k = 0; k < 10; ++k) {
    c.step(k);
    writer.write(c);
    wait_until(w, 20ms, [&] { return reader.take(got); });
  }
  ASSERT_TRUE(wait_until(w, 1000ms, [&] { return reader.stats().alive_writers.load() == 1; }));
  const auto stopped = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_until(w, 3000ms, [&] { return reader.stats().liveliness_lost.load() >= 1; }));
  const auto detect_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - stopped)
                             .count();
  EXPECT_EQ(reader.stats().alive_writers.load(), 0);
  EXPECT_LT(detect_ms, 800) << "lease 50 ms; noticed after " << detect_ms << " ms";
  RecordProperty("liveliness_detect_ms", static_cast<int>(detect_ms));
}

// GIVEN a command writer heard by a reader WHEN its lease lapses, it writes again, and it
// is deleted THEN Reader::alive_writers follows: a sample taken before a loss does not
// keep a writer alive (only one taken after it outvotes Fast DDS's count). A 1 s lease
// (200 periods), so that a loaded machine cannot lapse it between a write and a check.
TEST_F(Dds, AliveWritersCountsNoWriterHeardOnlyBeforeItsLoss) {
  Participant p(options());
  Waiter w;
  QosTiming timing;
  timing.lease_periods = 200.0;
  auto writer = std::make_unique<Writer<decltype(coflow::dds::kCommandTopic)>>(
      p, coflow::dds::kCommandTopic.of(1), timing);
  Reader<decltype(coflow::dds::kCommandTopic)> reader(p, coflow::dds::kCommandTopic.of(1), &w,
                                                      timing);
  ASSERT_TRUE(wait_until(w, 5000ms, [&] { return reader.matched() >= 1; }));
  msg::ActuatorCommand c;
  c.agent_id(1);
  c.rotor_count(4);
  msg::ActuatorCommand got;
  auto write_and_take = [&] {
    c.step(c.step() + 1);
    writer->write(c);
    return wait_until(w, 1000ms,
                      [&] { return reader.take(got) && reader.stats().alive_writers.load() == 1; });
  };
  ASSERT_TRUE(write_and_take());
  EXPECT_EQ(reader.alive_writers(), 1);
  ASSERT_TRUE(wait_until(
      w, 5000ms, [&] { return reader.stats().alive_writers.load() == 0; }));  // lease lapsed
  EXPECT_EQ(reader.alive_writers(), 0) << "a sample from before the loss kept its writer alive";
  ASSERT_TRUE(write_and_take());
  EXPECT_EQ(reader.alive_writers(), 1);
  writer.reset();
  ASSERT_TRUE(wait_until(w, 3000ms, [&] { return reader.stats().alive_writers.load() == 0; }));
  EXPECT_EQ(reader.alive_writers(), 0) << "a deleted writer still counted";
}

TEST_F(Dds, MissingProfileFileIsAClearError) {
  ParticipantOptions o = options();
  o.profile_file = "/nonexistent/profiles.xml";
  try {
    Participant p(o);
    FAIL() << "created a participant without its profile";
  } catch (const coflow::dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos);
  }
}

TEST_F(Dds, UnknownProfileNameIsAClearError) {
  ParticipantOptions o = options();
  o.profile = "no_such_profile";
  EXPECT_THROW(Participant p(o), coflow::dds::DdsError);
}

}  // namespace
