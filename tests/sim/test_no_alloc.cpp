// GIVEN a constructed simulator WHEN it steps, is commanded and polled THEN nothing is
// allocated on the heap (counted by replacing the global operator new in this binary).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim_test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace coflow::sim {
namespace {

TEST(SimNoAllocation, StepCommandAndPollAllocateNothing) {
  scenario::Scenario s = test::default_scenario();
  s.obstacles = {{{1.0, 0.2}, 0.3}, {{0.5, -3.5}, 0.3}};
  SimConfig c;
  c.wind.gust_std_mps = 0.5;
  c.mocap.drop_probability = 0.1;
  c.mocap.occlusion_probability = 0.1;
  c.mocap.latency_jitter_std_s = 0.001;
  Simulator sim(s, c);
  MocapFrame frame;
  ObstacleDetection det;
  ArmCommand arm;
  arm.value = sim.hover(1).joint_rad;
  const long before = g_allocations.load();
  for (int tick = 0; tick < 200; ++tick) {
    for (int id = 1; id <= 2; ++id)
      sim.apply_command(id, sim.hover(id).rotor_speed_rad_s * (1.0 + 0.01 * id), arm);
    ASSERT_EQ(sim.advance(0.005), AdvanceResult::kOk);
    while (sim.poll_mocap(frame)) {
    }
    while (sim.poll_obstacles(det)) {
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sim.internal_force_norm_n(), 0.0);  // the loop did real work
}

}  // namespace
}  // namespace coflow::sim
