#pragma once
// Timing of a periodic loop on absolute deadlines: pure arithmetic on nanosecond
// timestamps (no clock read here), so it is testable without sleeping.

#include <cstdint>

namespace coflow::runtime {

struct LoopStats {
  std::uint64_t cycles{0};
  std::uint64_t overruns{0};   // cycles that started after the next deadline had passed
  std::uint64_t skipped{0};    // deadlines that got no cycle: dropped after an overrun
  std::uint64_t caught_up{0};  // deadlines kept and run late, back to back (catch_up_ns)
  double period_mean_s{0.0};   // [s] mean measured start-to-start period
  double jitter_max_s{0.0};    // [s] max |start - deadline|
  double jitter_mean_s{0.0};   // [s] mean |start - deadline|
  double busy_max_s{0.0};      // [s] longest work time in one cycle
};

class LoopSchedule {
 public:
  // period_ns > 0; the first deadline is `start_ns`. catch_up_ns >= 0: how far behind its
  // deadlines the loop may fall and still run every one of them (back to back until it is
  // on time again); further behind, it drops them. 0: always drop.
  LoopSchedule(std::int64_t start_ns, std::int64_t period_ns, std::int64_t catch_up_ns = 0);

  std::int64_t deadline_ns() const { return deadline_ns_; }
  // A cycle started at `now_ns` (after waiting for deadline_ns()).
  void cycle_started(std::int64_t now_ns);
  // The current cycle's start, and how long after its deadline that was (a stall of the
  // process or of the machine; < 0 if it started early).
  std::int64_t started_ns() const { return started_ns_; }
  std::int64_t lateness_ns() const { return lateness_ns_; }
  // The cycle's work ended at `now_ns`; advances to the next deadline. When the work
  // overran one or more whole periods, those deadlines are skipped (a controller's loop:
  // never a burst of catch-up cycles) and counted, unless the loop is no more than
  // catch_up_ns behind (a simulated world, whose time must keep up with the wall's): then
  // the next deadline stays, already passed, and the next cycle starts at once.
  void cycle_finished(std::int64_t now_ns);
  const LoopStats& stats() const { return stats_; }

 private:
  std::int64_t period_ns_;
  std::int64_t catch_up_ns_;
  std::int64_t deadline_ns_;
  std::int64_t started_ns_{0};
  std::int64_t lateness_ns_{0};
  std::int64_t last_start_ns_{-1};
  double period_sum_s_{0.0};
  double jitter_sum_s_{0.0};
  LoopStats stats_;
};

}  // namespace coflow::runtime
