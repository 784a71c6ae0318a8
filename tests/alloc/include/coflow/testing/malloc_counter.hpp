#pragma once
// Counts heap allocations between arm and disarm by interposing malloc, which every
// allocation reaches (operator new and Eigen's dynamic storage alike): the check that a
// control or simulation step allocates nothing.
namespace coflow::testing {
bool malloc_counter_available();  // false in sanitizer builds (malloc is theirs)
void arm_malloc_counter();
long disarm_malloc_counter();  // allocations since arm_malloc_counter()
}  // namespace coflow::testing
