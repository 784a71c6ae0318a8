#include "coflow/runtime/loop_timing.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/csv_recorder.hpp"
#include "coflow/runtime/lockstep.hpp"

namespace {

using coflow::runtime::Arrival;
using coflow::runtime::LockstepBarrier;
using coflow::runtime::LoopSchedule;

constexpr std::int64_t kMs = 1000000;

TEST(LoopSchedule, OnTimeCyclesAdvanceByOnePeriodWithMeasuredJitter) {
  LoopSchedule s(0, 10 * kMs);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(s.deadline_ns(), k * 10 * kMs);
    s.cycle_started(k * 10 * kMs + 100000);  // 0.1 ms late
    EXPECT_EQ(s.started_ns(), k * 10 * kMs + 100000);
    EXPECT_EQ(s.lateness_ns(), 100000);
    s.cycle_finished(k * 10 * kMs + 2 * kMs);
  }
  EXPECT_EQ(s.stats().cycles, 5u);
  EXPECT_EQ(s.stats().overruns, 0u);
  EXPECT_NEAR(s.stats().jitter_max_s, 1e-4, 1e-12);
  EXPECT_NEAR(s.stats().period_mean_s, 0.01, 1e-12);
  EXPECT_NEAR(s.stats().busy_max_s, 0.0019, 1e-12);
}

TEST(LoopSchedule, OverrunSkipsMissedDeadlinesInsteadOfBursting) {
  LoopSchedule s(0, 10 * kMs);
  s.cycle_started(0);
  s.cycle_finished(35 * kMs);  // overran 3.5 periods
  EXPECT_EQ(s.stats().overruns, 1u);
  // Deadlines 10, 20 and 30 passed without a cycle (the count once said 2, and a stall of
  // less than a period, which drops one deadline, 0).
  EXPECT_EQ(s.stats().skipped, 3u);
  EXPECT_EQ(s.deadline_ns(), 40 * kMs);
}

// A simulated world keeps its time with the wall's through a stall (the simulator's wall
// ticks): every missed deadline is run, back to back, until the loop is on time again.
TEST(LoopSchedule, WithinItsCatchUpALateLoopRunsEveryMissedDeadline) {
  LoopSchedule s(0, 10 * kMs, 50 * kMs);
  s.cycle_started(0);
  s.cycle_finished(35 * kMs);            // stalled 3.5 periods
  EXPECT_EQ(s.deadline_ns(), 10 * kMs);  // kept, already passed: the next cycle starts at once
  std::int64_t now = 35 * kMs;
  int cycles = 0;
  while (s.deadline_ns() < now) {  // back to back, 0.5 ms each
    s.cycle_started(now);
    EXPECT_EQ(s.lateness_ns(), now - s.deadline_ns());  // 25, then 15.5, then 6 ms late
    now += kMs / 2;
    s.cycle_finished(now);
    ++cycles;
  }
  EXPECT_EQ(cycles, 3);  // deadlines 10, 20, 30 ms, none dropped
  EXPECT_EQ(s.deadline_ns(), 40 * kMs);
  EXPECT_EQ(s.stats().skipped, 0u);
  EXPECT_EQ(s.stats().caught_up, 3u);  // the stalled cycle and the two run late after it
}

TEST(LoopSchedule, BeyondItsCatchUpALateLoopDropsTheMissedDeadlines) {
  LoopSchedule s(0, 10 * kMs, 20 * kMs);
  s.cycle_started(0);
  s.cycle_finished(35 * kMs);  // 25 ms behind deadline 10: more than 20
  EXPECT_EQ(s.stats().caught_up, 0u);
  EXPECT_EQ(s.stats().skipped, 3u);
  EXPECT_EQ(s.deadline_ns(), 40 * kMs);
}

TEST(LoopSchedule, AStallShorterThanAPeriodStillDropsTheDeadlineItMissed) {
  LoopSchedule s(0, 10 * kMs);
  s.cycle_started(0);
  s.cycle_finished(15 * kMs);
  EXPECT_EQ(s.stats().skipped, 1u);  // deadline 10 got no cycle
  EXPECT_EQ(s.deadline_ns(), 20 * kMs);
}

TEST(LoopSchedule, RejectsNonPositivePeriodAndNegativeCatchUp) {
  EXPECT_THROW(LoopSchedule(0, 0), std::invalid_argument);
  EXPECT_THROW(LoopSchedule(0, kMs, -1), std::invalid_argument);
}

TEST(LockstepBarrier, CompletesOnlyWhenEveryIdAnsweredTheCurrentStep) {
  LockstepBarrier b({1, 2, 3});
  b.begin(7);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.arrive(1, 7), Arrival::kAccepted);
  EXPECT_EQ(b.arrive(1, 7), Arrival::kDuplicate);
  EXPECT_EQ(b.arrive(2, 6), Arrival::kStale);
  EXPECT_EQ(b.arrive(9, 7), Arrival::kUnknownId);
  EXPECT_EQ(b.arrive(2, 8), Arrival::kFuture);
  EXPECT_EQ(b.missing(), (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(b.arrive(2, 7), Arrival::kAccepted);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.arrive(3, 7), Arrival::kAccepted);
  EXPECT_TRUE(b.complete());
  b.begin(8);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.stale(), 1u);
  EXPECT_EQ(b.unknown(), 1u);
}

TEST(Clock, SimClockNeverGoesBackwards) {
  coflow::runtime::SimClock c;
  EXPECT_TRUE(c.set(5));
  EXPECT_FALSE(c.set(3));
  EXPECT_EQ(c.now_ns(), 5);
  EXPECT_TRUE(c.set(5));
  EXPECT_TRUE(c.set(9));
  EXPECT_EQ(c.now_ns(), 9);
}

TEST(Clock, WallClockIsMonotonic) {
  coflow::runtime::WallClock c;
  const auto a = c.now_ns();
  const auto b = c.now_ns();
  EXPECT_LE(a, b);
}

TEST(Clock, ModeParsing) {
  using coflow::runtime::ClockMode;
  EXPECT_EQ(coflow::runtime::parse_clock_mode("wall"), ClockMode::kWall);
  EXPECT_EQ(coflow::runtime::parse_clock_mode("lockstep"), ClockMode::kLockstep);
  EXPECT_THROW(coflow::runtime::parse_clock_mode("fast"), std::invalid_argument);
}

TEST(CsvRecorder, WritesHeaderAndRowsAndRejectsWrongWidth) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("coflow_csv_" + std::to_string(getpid()));
  const auto path = (dir / "sub" / "x.csv").string();
  {
    coflow::runtime::CsvRecorder r(path, {"t", "x"});
    r.row({0.5, 1.25});
    EXPECT_THROW(r.row({1.0}), std::invalid_argument);
    EXPECT_EQ(r.rows(), 1u);
  }
  std::ifstream in(path);
  std::string a, b;
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_EQ(a, "t,x");
  EXPECT_EQ(b, "0.5,1.25");
  std::filesystem::remove_all(dir);
}

}  // namespace
