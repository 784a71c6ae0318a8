// Sanitizer builds: malloc belongs to the sanitizer runtime, so nothing is counted.
#include "coflow/testing/malloc_counter.hpp"

namespace coflow::testing {
bool malloc_counter_available() { return false; }
void arm_malloc_counter() {}
long disarm_malloc_counter() { return 0; }
}  // namespace coflow::testing
