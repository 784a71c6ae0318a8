// Planner benchmarks (Google Benchmark, off the test path): one control step and one
// VCC replan with 1, 10 and 100 known obstacles. Targets (issue 3): step < 2 us and
// replan < 1 ms with 10 obstacles.

#include <benchmark/benchmark.h>

#include "coflow/planner/planner.hpp"

namespace {

using coflow::planner::Planner;
using coflow::planner::PlannerConfig;

PlannerConfig config() {
  PlannerConfig c;
  c.start_m = {0.0, 0.0};
  c.goal_m = {1.0e5, 0.0};  // far: the planner cruises for the whole benchmark
  c.v_max_mps = 0.8;
  c.kappa_max_per_m = 2.5;
  return c;
}

// n - 1 obstacles well off the path (they cost evaluation time but do not steer), plus
// one 2.3 m ahead and 0.1 m off the line like the contract scenario (inflated 1.3 m).
Planner planner_with(int n, int& ahead_index) {
  Planner p(config());
  for (int i = 0; i < n - 1; ++i) {
    const double x = 5.0 + 3.0 * (i / 2);
    const double y = (i % 2 == 0 ? 1.0 : -1.0) * (6.0 + 0.5 * (i % 7));
    p.add_obstacle(100 + i, {x, y}, 1.0);
  }
  p.add_obstacle(1, {2.3 + 0.7, 0.1}, 1.3);
  ahead_index = n - 1;
  return p;
}

void BM_Step(benchmark::State& state) {
  int ahead = 0;
  Planner p = planner_with(static_cast<int>(state.range(0)), ahead);
  for (int k = 0; k < 2000; ++k) p.step(0.01);  // past the obstacle, cruising
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.step(0.01));
  }
  state.counters["obstacles"] = static_cast<double>(p.field().size());
}
BENCHMARK(BM_Step)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

// The replan as it happens online: cruising, an obstacle is reported 2.3 m ahead (its
// physical surface at the 2 m sensing range, the inflated one 1.0 m away) and
// add_obstacle() runs Alg. 1 (streamline roll-outs, then the filtered roll-out of the
// chosen transition). Each iteration works on a copy of the cruising planner (a ~25 kB
// copy, about 1 us, included).
void BM_VccReplan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Planner base(config());
  for (int i = 0; i < n - 1; ++i) {
    const double x = 5.0 + 3.0 * (i / 2);
    const double y = (i % 2 == 0 ? 1.0 : -1.0) * (6.0 + 0.5 * (i % 7));
    base.add_obstacle(100 + i, {x, y}, 1.0);
  }
  for (int k = 0; k < 600; ++k) base.step(0.01);  // at cruise speed
  const Eigen::Vector2d ahead = base.desired_position_m() + Eigen::Vector2d(2.3, 0.1);
  int shifted = 0;
  int candidates = 0;
  for (auto _ : state) {
    Planner p = base;
    benchmark::DoNotOptimize(p.add_obstacle(1, ahead, 1.3));
    shifted = p.streamline_changes();
    candidates = p.last_decision().candidates;
  }
  state.counters["shifted"] = shifted;
  state.counters["rollouts"] = candidates;
  state.counters["obstacles"] = n;
}
BENCHMARK(BM_VccReplan)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
