#pragma once
namespace coflow::agent::test {
void arm_malloc_counter();
long disarm_malloc_counter();  // allocations since arm_malloc_counter()
}  // namespace coflow::agent::test
