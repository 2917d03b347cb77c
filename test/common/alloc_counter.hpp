// Counting heap allocations in tests: every allocation of the process goes through malloc & co.
// (libstdc++'s operator new calls malloc), which alloc_counter.cpp replaces in each test executable
// that links the object library splitmpc_test_alloc_counter by counting wrappers around glibc's
// allocator, counting only between start and stop. Under AddressSanitizer (which owns malloc) there
// is no counting: SPLITMPC_COUNT_ALLOCATIONS is 0 and tests skip their checks.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define SPLITMPC_COUNT_ALLOCATIONS 0
#else
#define SPLITMPC_COUNT_ALLOCATIONS 1
#endif

namespace splitmpc::test {

void startAllocationCount();
/// Allocations since startAllocationCount(); stops counting.
long stopAllocationCount();

/// Positive control: true when the counter sees a vector's allocation (so that a count of zero
/// in a test means something). Call it in every executable that relies on the counter.
bool counterSeesAllocations();

/// Number of heap allocations made by f().
template <typename F>
long allocationsDuring(F&& f) {
  startAllocationCount();
  f();
  return stopAllocationCount();
}

}  // namespace splitmpc::test
