// Counts heap allocations while armed, by interposing malloc (glibc exports
// __libc_malloc). Used to check that a control cycle allocates nothing.
#include "coflow/testing/malloc_counter.hpp"

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t size);  // NOLINT(bugprone-reserved-identifier)

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_count{0};
}  // namespace

extern "C" void* malloc(std::size_t size) {  // NOLINT: deliberate interposition
  if (g_armed.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}

namespace coflow::testing {
bool malloc_counter_available() { return true; }
void arm_malloc_counter() {
  g_count = 0;
  g_armed = true;
}
long disarm_malloc_counter() {
  g_armed = false;
  return g_count.load();
}
}  // namespace coflow::testing
