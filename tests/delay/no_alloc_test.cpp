// Send() and Step() of the delay line run without touching the heap once Reset() has
// preallocated. Allocations are counted by tests/testing/malloc_counter.hpp.

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "malloc_counter.hpp"
#include "teleassist/delay/delay_line.hpp"
#include "test_packet.hpp"

namespace teleassist::delay {
namespace {

using ::teleassist::testing::CountAllocations;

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
