#pragma once
namespace coflow::agent::test {
bool malloc_counter_available();  // false in sanitizer builds
void arm_malloc_counter();
long disarm_malloc_counter();  // allocations since arm_malloc_counter()
}  // namespace coflow::agent::test
