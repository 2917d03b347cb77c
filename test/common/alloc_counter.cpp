#include "common/alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <vector>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

namespace splitmpc::test {

void startAllocationCount() {
  g_allocations = 0;
  g_counting = true;
}

long stopAllocationCount() {
  g_counting = false;
  return g_allocations.load();
}

bool counterSeesAllocations() {
  return allocationsDuring([] {
           std::vector<double> v(100);
           v[3] = 1.0;
           asm volatile("" : : "g"(v.data()) : "memory");
         }) > 0;
}

}  // namespace splitmpc::test

#if SPLITMPC_COUNT_ALLOCATIONS
namespace {
inline void countAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) noexcept {
  countAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  countAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  countAllocation();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  countAllocation();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countAllocation();
  return __libc_memalign(alignment, size);
}
}
#endif
