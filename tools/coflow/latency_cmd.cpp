// `coflow latency`: how late this computer wakes a sleeping loop, on each CPU.
//
// A wall-clock flight's loops sleep between samples; each wake-up the kernel (or, in a
// virtual machine, the host that runs its virtual CPUs) delivers late delays that cycle.
// An agent woken 15 ms late flies its rotors on a 15 ms old command and the stiff grasp
// feels it (docs/results.md, "Internal force on the wall clock"). This measures that
// lateness with nothing of coflow running, as cyclictest does on a real-time kernel.
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <thread>
#include <vector>

#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/stats.hpp"
#include "commands.hpp"

namespace coflow::tools {

namespace {

// Sleeps `period_ns` again and again on `cpu` for `duration_ns`; each wake-up's lateness [s].
std::vector<double> measure(int cpu, std::int64_t period_ns, std::int64_t duration_ns) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);  // best effort: else any CPU
  const runtime::WallClock clock;  // CLOCK_MONOTONIC, as the loops' deadlines
  std::vector<double> late_s;
  const std::int64_t end_ns = clock.now_ns() + duration_ns;
  for (std::int64_t now = clock.now_ns(); now < end_ns; now = clock.now_ns()) {
    // Absolute deadlines, as the simulator's and the agents' loops sleep.
    const std::int64_t deadline_ns = now + period_ns;
    const timespec d{static_cast<time_t>(deadline_ns / 1000000000),
                     static_cast<long>(deadline_ns % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &d, nullptr) == EINTR) {
    }
    late_s.push_back(1e-9 * static_cast<double>(clock.now_ns() - deadline_ns));
  }
  return late_s;
}

}  // namespace

int latency(const LatencyArgs& args) {
  const int cpus = static_cast<int>(std::thread::hardware_concurrency());
  const auto period_ns = static_cast<std::int64_t>(args.period_ms * 1e6);
  const auto duration_ns = static_cast<std::int64_t>(args.duration_s * 1e9);
  std::vector<std::vector<double>> late(static_cast<std::size_t>(std::max(cpus, 1)));
  std::vector<std::thread> threads;
  threads.reserve(late.size());
  for (int c = 0; c < static_cast<int>(late.size()); ++c) {
    threads.emplace_back(
        [&, c] { late[static_cast<std::size_t>(c)] = measure(c, period_ns, duration_ns); });
  }
  for (auto& t : threads) t.join();
  std::size_t over_total = 0;
  for (std::size_t c = 0; c < late.size(); ++c) {
    const std::vector<double>& v = late[c];
    std::size_t over = 0;
    double max_s = 0.0;
    for (double s : v) {
      over += s > 1e-3 * args.threshold_ms ? 1 : 0;
      max_s = std::max(max_s, s);
    }
    over_total += over;
    std::printf(
        "cpu %zu: %zu wake-ups after %.1f ms sleeps, late p50 %.3f ms, p99 %.3f ms, max %.3f ms, "
        "%zu over %.1f ms\n",
        c, v.size(), args.period_ms, 1e3 * runtime::percentile(v, 0.5),
        1e3 * runtime::percentile(v, 0.99), 1e3 * max_s, over, args.threshold_ms);
  }
  std::printf("%zu wake-ups over %.1f ms in %.1f s on %zu CPUs\n", over_total, args.threshold_ms,
              args.duration_s, late.size());
  return 0;
}

}  // namespace coflow::tools
