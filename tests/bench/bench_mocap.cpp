// Decode (parse + convert) of one NatNet frame with 10 rigid bodies; target < 10 us.
// Also the parse alone, and the pose pipeline alone, to see where the time goes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "coflow/mocap/mocap_frame.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/mocap/pose_pipeline.hpp"
#include "ten_bodies.hpp"

namespace {

using namespace coflow::mocap;

void BM_DecodeAndConvert10Bodies(benchmark::State& state) {
  const NatNetVersion v{static_cast<std::uint8_t>(state.range(0)),
                        static_cast<std::uint8_t>(state.range(1))};
  TenBodyFrame f(v, 3312787);
  std::int64_t t = 0;
  for (auto _ : state) {
    if (f.decode(t++) == 0) state.SkipWithError("decode");
    benchmark::DoNotOptimize(f.poses[9].position_m);
  }
  state.SetLabel(std::to_string(f.packet.size()) + " B packet");
}
BENCHMARK(BM_DecodeAndConvert10Bodies)->Args({3, 0})->Args({4, 1});

// Per-frame wall time of decode + convert, each timed on its own (steady clock, which adds
// ~20-50 ns), reporting the worst and the 99th percentile over the run.
void BM_DecodeAndConvert10BodiesWorstCase(benchmark::State& state) {
  TenBodyFrame f({4, 1}, 3312787);
  std::vector<double> ns;
  ns.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(f.decode(0));
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity())
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  if (!ns.empty()) {
    std::sort(ns.begin(), ns.end());
    state.counters["max_ns"] = ns.back();
    state.counters["p99_ns"] = ns[ns.size() * 99 / 100];
    state.counters["p50_ns"] = ns[ns.size() / 2];
  }
}
BENCHMARK(BM_DecodeAndConvert10BodiesWorstCase);

void BM_DecodeOnly10Bodies(benchmark::State& state) {
  const auto pkt = ten_body_packet({3, 0});
  NatNetDecoder dec;
  dec.set_version({3, 0});
  for (auto _ : state) {
    benchmark::DoNotOptimize(dec.decode(pkt.data(), pkt.size()));
    benchmark::DoNotOptimize(dec.frame().rigid_bodies[9].x);
  }
}
BENCHMARK(BM_DecodeOnly10Bodies);

void BM_DecodeVersionDetect10Bodies(benchmark::State& state) {
  // No server info: 4.1 layout tried strictly, then 3.x (the slow path).
  const auto pkt = ten_body_packet({3, 0});
  NatNetDecoder dec;
  for (auto _ : state) benchmark::DoNotOptimize(dec.decode(pkt.data(), pkt.size()));
}
BENCHMARK(BM_DecodeVersionDetect10Bodies);

void BM_Encode10Bodies(benchmark::State& state) {
  NatNetDecoder dec;
  const auto pkt = ten_body_packet({4, 1});
  dec.set_version({4, 1});
  dec.decode(pkt.data(), pkt.size());
  std::vector<std::uint8_t> buf(kMaxNatNetPacketBytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_frame(dec.frame(), {4, 1}, buf.data(), buf.size()));
  }
}
BENCHMARK(BM_Encode10Bodies);

}  // namespace
