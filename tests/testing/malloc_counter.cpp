#include "malloc_counter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  Count();
  return __libc_realloc(ptr, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out != nullptr ? 0 : ENOMEM;
}
}

namespace teleassist::testing {

void SetAllocationCounting(bool on) { g_counting = on; }
void ResetAllocationCount() { g_allocations = 0; }
long CountedAllocations() { return g_allocations.load(); }

namespace {

// the no-allocation tests would pass vacuously if the counter missed allocations
TEST(MallocCounterTest, SeesEigenAndNew) {
  EXPECT_GE(CountAllocations([] {
              Eigen::MatrixXd X(50, 50);
              X.setZero();
            }),
            1);
  EXPECT_GE(CountAllocations([] {
              int* volatile p = new int(3);
              delete p;
            }),
            1);
}

}  // namespace
}  // namespace teleassist::testing
