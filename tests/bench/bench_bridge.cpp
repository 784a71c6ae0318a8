// Decode and publish of one NatNet frame with 10 rigid bodies (target < 10 us): parse,
// convert to the Z-up world, and write the 10 poses on the DDS pose topic with a reader
// matched in the same process (loopback profile). Baselines in the same run: the decode
// alone, and one DDS write alone.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <vector>

#include "adapter.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/mocap_frame.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/runtime/clock.hpp"
#include "ten_bodies.hpp"

namespace {

using namespace coflow::mocap;
namespace cdds = coflow::dds;
using PoseTopic = decltype(cdds::kMocapPoseTopic);

struct Dds {
  Dds() : p(options()), writer(p, cdds::kMocapPoseTopic), reader(p, cdds::kMocapPoseTopic, &waiter) {
    writer.wait_matched(1, std::chrono::seconds(5), waiter);
  }
  static cdds::ParticipantOptions options() {
    cdds::ParticipantOptions o;
    o.domain_id = static_cast<int>(getpid() % 230);
    o.topic_prefix = "bench/";
    return o;
  }
  cdds::Waiter waiter;
  cdds::Participant p;
  cdds::Writer<PoseTopic> writer;
  cdds::Reader<PoseTopic> reader;
};

Dds& dds() {
  static Dds d;
  return d;
}

void BM_DecodeOnly10Bodies(benchmark::State& state) {
  const auto pkt = ten_body_packet({4, 1});
  NatNetDecoder dec;
  dec.set_version({4, 1});
  dec.set_clock_frequency(1000000000);
  PosePipeline pipe({UpAxis::kY, 1.0}, ten_agents());
  MocapFrame mf;
  PoseArray poses;
  for (auto _ : state) {
    dec.decode(pkt.data(), pkt.size());
    to_mocap_frame(dec.frame(), 1000000000, 2'000'000, nullptr, mf);
    benchmark::DoNotOptimize(pipe.process(mf, poses));
  }
}
BENCHMARK(BM_DecodeOnly10Bodies);

void BM_OneDdsWrite(benchmark::State& state) {
  Dds& d = dds();
  coflow::msg::MocapPose m;
  m.body_id(1);
  m.orientation().w(1.0);
  m.valid(true);
  coflow::msg::MocapPose got;
  for (auto _ : state) {
    d.writer.write(m);
    state.PauseTiming();
    while (d.reader.take(got)) {
    }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_OneDdsWrite);

void BM_DecodeAndPublish10Bodies(benchmark::State& state) {
  Dds& d = dds();
  const auto pkt = ten_body_packet({4, 1});
  NatNetDecoder dec;
  dec.set_version({4, 1});
  dec.set_clock_frequency(1000000000);
  PosePipeline pipe({UpAxis::kY, 1.0}, ten_agents());
  MocapFrame mf;
  PoseArray poses;
  coflow::runtime::WallClock clock;
  coflow::msg::MocapPose got;
  for (auto _ : state) {
    dec.decode(pkt.data(), pkt.size());
    const std::int64_t now = clock.now_ns();
    to_mocap_frame(dec.frame(), 1000000000, now, nullptr, mf);
    const std::size_t n = pipe.process(mf, poses);
    for (std::size_t i = 0; i < n; ++i) d.writer.write(adapter::to_msg(poses[i], now));
    state.PauseTiming();
    while (d.reader.take(got)) {
    }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_DecodeAndPublish10Bodies);

}  // namespace
