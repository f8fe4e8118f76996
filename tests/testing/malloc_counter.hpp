#pragma once
/// @file
/// Counting heap allocations, for the no-allocation tests of every Step(). An executable that links
/// teleassist::malloc_counter has malloc & co. replaced by forwarders to glibc's implementations
/// that count calls while counting is on, so Eigen's allocations (std::malloc), operator new and
/// std containers are all caught. Link it only into dedicated *_noalloc_test executables, never
/// with a sanitizer (whose allocator it would conflict with). Each such executable also runs
/// MallocCounterTest.SeesEigenAndNew, so that no test there passes because the counter is blind.

namespace teleassist::testing {

/// Counting on or off (the count is kept: several stretches add up).
void SetAllocationCounting(bool on);
void ResetAllocationCount();
/// Allocations counted since the last reset.
long CountedAllocations();

/// Heap allocations made by f().
template <typename F>
long CountAllocations(F&& f) {
  ResetAllocationCount();
  SetAllocationCounting(true);
  f();
  SetAllocationCounting(false);
  return CountedAllocations();
}

}  // namespace teleassist::testing
