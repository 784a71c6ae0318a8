// One lockstep hop, measured: a sample written in this process, taken in another process
// (this executable re-run with --peer) whose loop waits on a coflow::dds::Waiter as the
// nodes do, and answered on a second topic of the same type and QoS class. Each
// iteration is one round trip (two hops); Time is its wall time, CPU the whole of this
// process's CPU (Fast DDS's threads included).
//
//   Clock    - the clock class (reliable, keep last 1, unkeyed: data sharing in 2.9)
//   Command  - the command class (reliable, keyed, deadline, manual liveliness) with
//              the ActuatorCommand type, which is what an agent answers a tick with
//   Sensor   - the sensor class (best effort, keyed, deadline) with MocapPose
//
// --profile_file=F --profile=P pick another participant profile (experiments).
#include <benchmark/benchmark.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "peer_process.hpp"

extern char** environ;

namespace {

namespace cdds = coflow::dds;
namespace msg = coflow::msg;

template <class T, class PubSub>
constexpr cdds::Topic<T, PubSub> bench_topic(std::string_view name, std::string_view type,
                                             cdds::QosClass q, double period_s) {
  return {{name, type, q, period_s, "bench"}};
}
constexpr auto kClockPing = bench_topic<msg::Clock, msg::ClockPubSubType>(
    "bench/clock/ping", "coflow::msg::Clock", cdds::QosClass::kClock, 0.0);
constexpr auto kClockPong = bench_topic<msg::Clock, msg::ClockPubSubType>(
    "bench/clock/pong", "coflow::msg::Clock", cdds::QosClass::kClock, 0.0);
constexpr auto kCommandPing = bench_topic<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>(
    "bench/command/ping", "coflow::msg::ActuatorCommand", cdds::QosClass::kCommand, 0.005);
constexpr auto kCommandPong = bench_topic<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>(
    "bench/command/pong", "coflow::msg::ActuatorCommand", cdds::QosClass::kCommand, 0.005);
constexpr auto kSensorPing = bench_topic<msg::MocapPose, msg::MocapPosePubSubType>(
    "bench/sensor/ping", "coflow::msg::MocapPose", cdds::QosClass::kSensor, 0.01);
constexpr auto kSensorPong = bench_topic<msg::MocapPose, msg::MocapPosePubSubType>(
    "bench/sensor/pong", "coflow::msg::MocapPose", cdds::QosClass::kSensor, 0.01);

std::string g_profile_file;
std::string g_profile = cdds::kDefaultProfile;
std::string g_self;

cdds::ParticipantOptions options(int domain) {
  cdds::ParticipantOptions o;
  o.domain_id = domain;
  o.topic_prefix = "";
  o.profile = g_profile;
  o.profile_file = g_profile_file;
  return o;
}
int bench_domain() { return static_cast<int>(getpid() % 230); }

// A sample's sequence number, whatever the type.
std::uint64_t seq_of(const msg::Clock& c) { return c.step(); }
std::uint64_t seq_of(const msg::ActuatorCommand& c) { return c.step(); }
std::uint64_t seq_of(const msg::MocapPose& p) { return p.frame_number(); }
void set_seq(msg::Clock& c, std::uint64_t s) { c.step(s); }
void set_seq(msg::ActuatorCommand& c, std::uint64_t s) {
  c.agent_id(1);
  c.step(s);
}
void set_seq(msg::MocapPose& p, std::uint64_t s) {
  p.body_id(1);
  p.frame_number(static_cast<decltype(p.frame_number())>(s));
  p.orientation().w(1.0);
  p.valid(true);
}

using coflow::bench::stdin_closed;

// The echo: every ping taken is answered at once on the pong topic.
int run_peer(int domain) {
  cdds::Waiter w;
  cdds::Participant p(options(domain));
  cdds::Reader<decltype(kClockPing)> clock_r(p, kClockPing, &w);
  cdds::Writer<decltype(kClockPong)> clock_w(p, kClockPong);
  cdds::Reader<decltype(kCommandPing)> command_r(p, kCommandPing, &w);
  cdds::Writer<decltype(kCommandPong)> command_w(p, kCommandPong);
  cdds::Reader<decltype(kSensorPing)> sensor_r(p, kSensorPing, &w);
  cdds::Writer<decltype(kSensorPong)> sensor_w(p, kSensorPong);
  msg::Clock c;
  msg::ActuatorCommand a;
  msg::MocapPose m;
  for (;;) {
    const auto seen = w.generation();
    while (clock_r.take(c)) clock_w.write(c);
    while (command_r.take(a)) command_w.write(a);
    while (sensor_r.take(m)) sensor_w.write(m);
    if (stdin_closed()) return 0;
    w.wait_for(seen, std::chrono::milliseconds(20));
  }
}

struct Peer {
  Peer() : process(g_self, bench_domain(), g_profile_file, g_profile) {}
  coflow::bench::PeerProcess process;
};

struct Side {
  Side()
      : p(options(bench_domain())),
        clock_w(p, kClockPing),
        clock_r(p, kClockPong, &w),
        command_w(p, kCommandPing),
        command_r(p, kCommandPong, &w),
        sensor_w(p, kSensorPing),
        sensor_r(p, kSensorPong, &w) {
    peer = std::make_unique<Peer>();
    const auto t = std::chrono::seconds(10);
    if (!clock_w.wait_matched(1, t, w) || !command_w.wait_matched(1, t, w) ||
        !sensor_w.wait_matched(1, t, w)) {
      throw std::runtime_error("bench_dds_hop: the peer did not match");
    }
    // The answers' writers are matched too once a first round trip has come back.
  }
  cdds::Waiter w;
  cdds::Participant p;
  cdds::Writer<decltype(kClockPing)> clock_w;
  cdds::Reader<decltype(kClockPong)> clock_r;
  cdds::Writer<decltype(kCommandPing)> command_w;
  cdds::Reader<decltype(kCommandPong)> command_r;
  cdds::Writer<decltype(kSensorPing)> sensor_w;
  cdds::Reader<decltype(kSensorPong)> sensor_r;
  std::unique_ptr<Peer> peer;
};

Side& side() {
  static Side s;
  return s;
}

// One round trip of sample `seq`; false if it did not come back within `timeout` (a
// best-effort sample may be lost: then the caller says it again).
template <class W, class R>
bool round_trip(Side& s, W& writer, R& reader, std::uint64_t seq,
                std::chrono::milliseconds timeout) {
  typename W::T out;
  set_seq(out, seq);
  typename R::T in;
  const auto until = std::chrono::steady_clock::now() + timeout;
  writer.write(out);
  for (;;) {
    const auto seen = s.w.generation();
    while (reader.take(in)) {
      if (seq_of(in) == seq) return true;
    }
    if (!s.w.wait_until(seen, until)) return false;
  }
}

template <class W, class R>
void run(benchmark::State& state, W& writer, R& reader) {
  Side& s = side();
  std::uint64_t seq = 1000;
  // Warm up until answers come back (the pong writer's match may lag the ping's).
  while (!round_trip(s, writer, reader, ++seq, std::chrono::milliseconds(200))) {
  }
  std::uint64_t lost = 0;
  for (auto _ : state) {
    while (!round_trip(s, writer, reader, ++seq, std::chrono::milliseconds(100))) ++lost;
  }
  state.counters["lost"] = static_cast<double>(lost);
}

void BM_RoundTrip_Clock(benchmark::State& st) { run(st, side().clock_w, side().clock_r); }
void BM_RoundTrip_Command(benchmark::State& st) { run(st, side().command_w, side().command_r); }
void BM_RoundTrip_Sensor(benchmark::State& st) { run(st, side().sensor_w, side().sensor_r); }
BENCHMARK(BM_RoundTrip_Clock)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RoundTrip_Command)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RoundTrip_Sensor)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  g_self = coflow::bench::self_exe();
  return coflow::bench::main_with_peer(argc, argv, g_profile_file, g_profile, run_peer);
}
