// Decode and publish of one NatNet frame with 10 rigid bodies (target < 10 us): parse,
// convert to the Z-up world, and write the 10 poses on the DDS pose topic. Baselines in
// the same run: the decode alone, and one DDS write alone.
//
// Where the readers are matters, so each DDS case runs three ways:
//   NoReader     - nothing matched: the writer's own cost;
//   LocalReader  - a reader in the same participant (intra-process delivery, drained
//                  outside the timed region);
//   RemoteReader - a reader in another process (this executable re-run with --peer),
//                  which is how the bridge runs: agents and the planner are processes.
// CPU time is the whole process's (MeasureProcessCPUTime): it includes Fast DDS's own
// threads (event thread, receive threads, an asynchronous writer's thread).
//
// --profile_file=F --profile=P pick another participant profile (experiments); the
// default is the shipped deploy/profiles/loopback.xml.
#include <benchmark/benchmark.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/mocap/mocap_frame.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "coflow/mocap/node/adapter.hpp"
#include "coflow/runtime/clock.hpp"
#include "peer_process.hpp"
#include "ten_bodies.hpp"

extern char** environ;

namespace {

using namespace coflow::mocap;
namespace cdds = coflow::dds;
using PoseTopic = decltype(cdds::kMocapPoseTopic);

std::string g_profile_file;
std::string g_profile = cdds::kDefaultProfile;
std::string g_self;

cdds::ParticipantOptions options(int domain, const char* prefix) {
  cdds::ParticipantOptions o;
  o.domain_id = domain;
  o.topic_prefix = prefix;
  o.profile = g_profile;
  o.profile_file = g_profile_file;
  return o;
}

int bench_domain() { return static_cast<int>(getpid() % 230); }

// --peer: a reader of the pose topic that takes what arrives (as an agent would) until
// its stdin closes.
int run_peer(int domain) {
  cdds::Waiter waiter;
  cdds::Participant p(options(domain, "bench/remote/"));
  cdds::Reader<PoseTopic> reader(p, cdds::kMocapPoseTopic.of(1), &waiter);
  coflow::msg::MocapPose got;
  std::uint64_t taken = 0;
  for (;;) {
    const auto seen = waiter.generation();
    while (reader.take(got)) ++taken;
    pollfd fd{STDIN_FILENO, POLLIN, 0};
    if (poll(&fd, 1, 0) > 0) {
      char c;
      if (read(STDIN_FILENO, &c, 1) <= 0) {
        // What the other process wrote and this one took tell whether samples were
        // replaced in the writer's history before they were sent (asynchronous mode).
        std::fprintf(stderr,
                     "bench_bridge peer: %llu samples arrived (listener calls), %llu taken\n",
                     static_cast<unsigned long long>(waiter.generation()),
                     static_cast<unsigned long long>(taken));
        return 0;
      }
    }
    waiter.wait_for(seen, std::chrono::milliseconds(50));
  }
}

// The other process, started on first use and stopped (stdin closed) at exit.
struct Peer {
  Peer() : process(g_self, bench_domain(), g_profile_file, g_profile) {}
  ~Peer() {
    std::fprintf(stderr, "bench_bridge: wrote %llu samples to the remote reader\n",
                 static_cast<unsigned long long>(written));
  }
  coflow::bench::PeerProcess process;
  std::uint64_t written{0};
};

enum class Where { kNone, kLocal, kRemote };

struct Dds {
  explicit Dds(Where w)
      : p(options(bench_domain(), w == Where::kRemote  ? "bench/remote/"
                                  : w == Where::kLocal ? "bench/local/"
                                                       : "bench/none/")),
        writer(p, cdds::kMocapPoseTopic.of(1)) {
    if (w == Where::kLocal)
      reader = std::make_unique<cdds::Reader<PoseTopic>>(p, cdds::kMocapPoseTopic.of(1), &waiter);
    if (w == Where::kRemote) peer = std::make_unique<Peer>();
    if (w != Where::kNone && !writer.wait_matched(1, std::chrono::seconds(10), waiter)) {
      throw std::runtime_error("bench_bridge: the reader did not match");
    }
  }
  void drain() {
    if (!reader) return;
    coflow::msg::MocapPose got;
    while (reader->take(got)) {
    }
  }
  cdds::Waiter waiter;
  cdds::Participant p;
  cdds::Writer<PoseTopic> writer;
  std::unique_ptr<cdds::Reader<PoseTopic>> reader;
  std::unique_ptr<Peer> peer;
};

// One participant per case, alive until main() releases them: left to static
// destruction, they would outlive Fast DDS's own singletons and crash at exit.
std::unique_ptr<Dds> g_dds[3];

Dds& dds(Where w) {
  auto& slot = g_dds[static_cast<int>(w)];
  if (!slot) slot = std::make_unique<Dds>(w);
  return *slot;
}

void BM_DecodeOnly10Bodies(benchmark::State& state) {
  TenBodyFrame f({4, 1}, 1000000000);
  for (auto _ : state) benchmark::DoNotOptimize(f.decode(2'000'000));
}
BENCHMARK(BM_DecodeOnly10Bodies);

void one_write(benchmark::State& state, Where w) {
  Dds& d = dds(w);
  coflow::msg::MocapPose m;
  m.body_id(1);
  m.orientation().w(1.0);
  m.valid(true);
  for (auto _ : state) {
    d.writer.write(m);
    if (d.peer) ++d.peer->written;
    if (w == Where::kLocal) {
      state.PauseTiming();
      d.drain();
      state.ResumeTiming();
    }
  }
}
void BM_OneDdsWrite_NoReader(benchmark::State& s) { one_write(s, Where::kNone); }
void BM_OneDdsWrite_LocalReader(benchmark::State& s) { one_write(s, Where::kLocal); }
void BM_OneDdsWrite_RemoteReader(benchmark::State& s) { one_write(s, Where::kRemote); }
BENCHMARK(BM_OneDdsWrite_NoReader)->MeasureProcessCPUTime();
BENCHMARK(BM_OneDdsWrite_LocalReader)->MeasureProcessCPUTime();
BENCHMARK(BM_OneDdsWrite_RemoteReader)->MeasureProcessCPUTime();

// The bridge's loop body: the frame's work, then its poses written (bridge_node.cpp).
std::size_t decode_and_write(TenBodyFrame& f, Dds& d, coflow::runtime::WallClock& clock) {
  const std::int64_t now = clock.now_ns();
  const std::size_t n = f.decode(now);
  for (std::size_t i = 0; i < n; ++i) d.writer.write(adapter::to_msg(f.poses[i], now));
  if (d.peer) d.peer->written += n;
  return n;
}

void decode_and_publish(benchmark::State& state, Where w) {
  Dds& d = dds(w);
  TenBodyFrame f({4, 1}, 1000000000);
  coflow::runtime::WallClock clock;
  for (auto _ : state) {
    if (decode_and_write(f, d, clock) == 0) state.SkipWithError("decode");
    if (w == Where::kLocal) {
      state.PauseTiming();
      d.drain();
      state.ResumeTiming();
    }
  }
}
void BM_DecodeAndPublish10Bodies_NoReader(benchmark::State& s) {
  decode_and_publish(s, Where::kNone);
}
void BM_DecodeAndPublish10Bodies_LocalReader(benchmark::State& s) {
  decode_and_publish(s, Where::kLocal);
}
void BM_DecodeAndPublish10Bodies_RemoteReader(benchmark::State& s) {
  decode_and_publish(s, Where::kRemote);
}
BENCHMARK(BM_DecodeAndPublish10Bodies_NoReader)->MeasureProcessCPUTime();
BENCHMARK(BM_DecodeAndPublish10Bodies_LocalReader)->MeasureProcessCPUTime();
BENCHMARK(BM_DecodeAndPublish10Bodies_RemoteReader)->MeasureProcessCPUTime();

// As the bridge runs: one frame per millisecond (a fast Motive rate), paced on absolute
// deadlines so that every frame is written into an idle writer (with no pacing an
// asynchronous writer replaces unsent samples and seems cheaper than it is). Time is
// the decode-and-write wall time of a frame (manual time); cpu_us_per_frame is the
// whole process's CPU over the run divided by the frames, the sending thread included.
void BM_DecodeAndPublish10Bodies_RemoteReader_1kHz(benchmark::State& state) {
  Dds& d = dds(Where::kRemote);
  TenBodyFrame f({4, 1}, 1000000000);
  coflow::runtime::WallClock clock;
  using SteadyClock = std::chrono::steady_clock;
  auto next = SteadyClock::now();
  std::uint64_t frames = 0;
  std::clock_t cpu0 = std::clock();
  for (auto _ : state) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    const auto t0 = SteadyClock::now();
    if (decode_and_write(f, d, clock) == 0) state.SkipWithError("decode");
    state.SetIterationTime(std::chrono::duration<double>(SteadyClock::now() - t0).count());
    ++frames;
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  state.counters["cpu_us_per_frame"] = frames > 0 ? 1e6 * cpu_s / static_cast<double>(frames) : 0.0;
}
BENCHMARK(BM_DecodeAndPublish10Bodies_RemoteReader_1kHz)->UseManualTime()->Iterations(3000);

}  // namespace

int main(int argc, char** argv) {
  g_self = coflow::bench::self_exe();
  return coflow::bench::main_with_peer(argc, argv, g_profile_file, g_profile, run_peer, [] {
    for (auto& d : g_dds) d.reset();
  });
}
