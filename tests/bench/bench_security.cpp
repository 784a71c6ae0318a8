// What DDS Security costs on one hop: a pose-sized sample round trip between two
// processes (this executable re-run with --peer), plain and secure in one run.
//
// The ping is a coflow/mocap/pose sample (MocapPose, ~100 bytes, sensor QoS) written by
// this process as the simulator; the peer, as the planner, answers each with a
// coflow/planner/setpoint sample (CentroidSetpoint, ~130 bytes, command QoS) carrying the
// pose's frame number: the pose -> planner -> setpoint path of a real run, with the
// permissions `coflow security init` gives those two identities. Secure: every RTPS
// message, discovery and liveliness encrypted (AES-GCM-GMAC), data and metadata too.
//
// Time is the mean round trip, CPU the whole of this process's CPU; p50_us / p99_us are
// the median and 99th percentile of the round trips of the run.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/security/folder.hpp"
#include "peer_process.hpp"

extern char** environ;

namespace {

namespace cdds = coflow::dds;
namespace msg = coflow::msg;
using PoseTopic = decltype(cdds::kMocapPoseTopic);
using SetpointTopic = decltype(cdds::kSetpointTopic);

constexpr const char* kDirEnv = "COFLOW_BENCH_SECURITY_DIR";

std::string g_profile_file;
std::string g_profile = cdds::kDefaultProfile;
std::string g_self;

int plain_domain(int base) { return base; }
int secure_domain(int base) { return (base + 1) % 230; }

cdds::ParticipantOptions options(int domain, bool secure, const char* identity) {
  cdds::ParticipantOptions o;
  o.domain_id = domain;
  o.topic_prefix = "bench/";
  o.profile = g_profile;
  o.profile_file = g_profile_file;
  if (secure) {
    const char* dir = std::getenv(kDirEnv);
    if (dir == nullptr) throw std::runtime_error("bench_security: no security folder");
    o.security_dir = dir;
    o.security_identity = identity;
  }
  return o;
}

// The echo (the planner's role): every pose taken is answered with a setpoint.
struct Echo {
  Echo(int domain, bool secure, cdds::Waiter& w)
      : p(options(domain, secure, "planner")),
        pose_r(p, cdds::kMocapPoseTopic.of(1), &w),
        setpoint_w(p, cdds::kSetpointTopic) {}
  void answer() {
    while (pose_r.take(pose)) {
      setpoint.step(pose.frame_number());
      setpoint_w.write(setpoint);
    }
  }
  cdds::Participant p;
  cdds::Reader<PoseTopic> pose_r;
  cdds::Writer<SetpointTopic> setpoint_w;
  msg::MocapPose pose;
  msg::CentroidSetpoint setpoint;
};

int run_peer(int base) {
  cdds::Waiter w;
  Echo plain(plain_domain(base), false, w);
  Echo secure(secure_domain(base), true, w);
  for (;;) {
    const auto seen = w.generation();
    plain.answer();
    secure.answer();
    if (coflow::bench::stdin_closed()) return 0;
    w.wait_for(seen, std::chrono::milliseconds(20));
  }
}

int bench_domain() { return static_cast<int>(getpid() % 229); }

// This process's side (the simulator's role) of one mode.
struct Side {
  Side(int domain, bool secure)
      : p(options(domain, secure, "sim")),
        pose_w(p, cdds::kMocapPoseTopic.of(1)),
        setpoint_r(p, cdds::kSetpointTopic, &w) {}
  cdds::Waiter w;
  cdds::Participant p;
  cdds::Writer<PoseTopic> pose_w;
  cdds::Reader<SetpointTopic> setpoint_r;
};

struct Bench {
  Bench() {
    // Keys made here, by the library behind `coflow security init`, for this run only.
    char tmpl[] = "/tmp/coflow_bench_sec_XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp");
    root = tmpl;
    coflow::security::InitOptions o;
    o.dir = root + "/keys";
    o.agents = 1;
    coflow::security::init(o);
    setenv(kDirEnv, o.dir.c_str(), 1);  // the peer inherits it
    plain = std::make_unique<Side>(plain_domain(bench_domain()), false);
    secure = std::make_unique<Side>(secure_domain(bench_domain()), true);
    peer = std::make_unique<coflow::bench::PeerProcess>(g_self, bench_domain(), g_profile_file,
                                                        g_profile);
    const auto t = std::chrono::seconds(20);
    if (!plain->pose_w.wait_matched(1, t, plain->w) ||
        !secure->pose_w.wait_matched(1, t, secure->w)) {
      throw std::runtime_error("bench_security: the peer did not match");
    }
  }
  ~Bench() {
    peer.reset();
    plain.reset();
    secure.reset();
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
  std::string root;
  std::unique_ptr<Side> plain;
  std::unique_ptr<Side> secure;
  std::unique_ptr<coflow::bench::PeerProcess> peer;
};

std::unique_ptr<Bench> g_bench;
Bench& bench() {
  if (!g_bench) g_bench = std::make_unique<Bench>();
  return *g_bench;
}

// One round trip of `seq`; false when no answer came within `timeout` (best-effort
// poses may be lost: then it is sent again and counted).
bool round_trip(Side& s, std::uint64_t seq, std::chrono::milliseconds timeout) {
  msg::MocapPose pose;
  pose.body_id(1);
  pose.frame_number(seq);
  pose.orientation().w(1.0);
  pose.valid(true);
  msg::CentroidSetpoint answer;
  const auto until = std::chrono::steady_clock::now() + timeout;
  s.pose_w.write(pose);
  for (;;) {
    const auto seen = s.w.generation();
    while (s.setpoint_r.take(answer)) {
      if (answer.step() == seq) return true;
    }
    if (!s.w.wait_until(seen, until)) return false;
  }
}

void run(benchmark::State& state, Side& s) {
  std::uint64_t seq = 1000;
  // Warm up until answers come back (the setpoint writer's match may lag the pose's).
  while (!round_trip(s, ++seq, std::chrono::milliseconds(200))) {
  }
  std::vector<double> us;
  us.reserve(1 << 16);
  std::uint64_t lost = 0;
  for (auto _ : state) {
    for (;;) {
      const auto t0 = std::chrono::steady_clock::now();
      if (round_trip(s, ++seq, std::chrono::milliseconds(100))) {
        us.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                .count());
        break;
      }
      ++lost;
    }
  }
  std::sort(us.begin(), us.end());
  auto pct = [&](double q) {
    return us.empty() ? 0.0 : us[std::min(us.size() - 1, static_cast<std::size_t>(q * us.size()))];
  };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["lost"] = static_cast<double>(lost);
}

void BM_PoseRoundTrip_Plain(benchmark::State& st) { run(st, *bench().plain); }
void BM_PoseRoundTrip_Secure(benchmark::State& st) { run(st, *bench().secure); }
BENCHMARK(BM_PoseRoundTrip_Plain)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_PoseRoundTrip_Secure)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  g_self = coflow::bench::self_exe();
  return coflow::bench::main_with_peer(argc, argv, g_profile_file, g_profile, run_peer,
                                       [] { g_bench.reset(); });
}
