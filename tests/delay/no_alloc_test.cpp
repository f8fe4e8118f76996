// Send() and Step() of the delay line run without touching the heap once Reset() has
// preallocated. This executable replaces malloc & co. by forwarders to glibc's implementations that
// count calls while a flag is set (as tests/control/no_alloc_test.cpp).

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <vector>

#include "teleassist/delay/delay_line.hpp"
#include "test_packet.hpp"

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

namespace teleassist::delay {
namespace {

template <typename F>
long CountAllocations(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

TEST(DelayNoAllocTest, TheCounterSeesNew) {
  // the test would pass vacuously if the counter missed allocations
  EXPECT_GE(CountAllocations([] { std::vector<double> v(100, 1.0); }), 1);
}

TEST(DelayNoAllocTest, SendAndStepDoNotAllocate) {
  // in order and out of order, with jitter, bursts and a 2 s delay, over a 5 s loop at 1 kHz
  for (const bool in_order : {true, false}) {
    SCOPED_TRACE(in_order);
    ChannelOptions options;
    options.delay_s = 2.0;
    options.jitter_s = 0.3;
    options.loss = 0.1;
    options.burst_length = 3.0;
    options.in_order = in_order;
    DelayLine<testing::TestPacket> line;
    line.Reset(options, 5);
    Received<testing::TestPacket> received;
    long statuses_not_ok = 0;
    const long allocations = CountAllocations([&] {
      double t = 0.0;
      for (int k = 0; k <= 5000; ++k, t += 1e-3) {
        if (line.SendDue(t))
          statuses_not_ok += line.Send(t, testing::MakePacket(k)) != core::Status::kOk;
        statuses_not_ok += line.Step(t, &received) != core::Status::kOk;
      }
    });
    EXPECT_EQ(allocations, 0);
    EXPECT_EQ(statuses_not_ok, 0);
    EXPECT_GT(line.stats().delivered, 0);
    EXPECT_GT(line.stats().reordered + (in_order ? 1 : 0), 0);
  }
}

}  // namespace
}  // namespace teleassist::delay
