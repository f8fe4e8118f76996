// Cost of the delay line per physics tick: the runner's SendDue/Send (100 Hz) and Step (every
// tick) at 1 kHz with a 2 s delay, so ~200 packets are in flight. Items are ticks.
#include <benchmark/benchmark.h>

#include "teleassist/delay/delay_line.hpp"

namespace teleassist::delay {
namespace {

/// About an uplink packet (pose, gripper, mode, time).
struct SmallPacket {
  double send_time;
  double pose[7];
  double gripper;
  int mode;
};
/// About a downlink packet (arm pose and twist, joint state of 7 joints, two object poses).
struct LargePacket {
  double values[48];
};

template <class Packet>
void BM_SendAndStepPerTick(benchmark::State& state) {
  ChannelOptions options;
  options.delay_s = 2.0;
  options.jitter_s = static_cast<double>(state.range(1)) * 1e-3;
  options.in_order = state.range(0) != 0;
  options.loss = 0.01;
  DelayLine<Packet> line;
  line.Reset(options, 1);
  Received<Packet> received;
  Packet packet{};
  double t = 0.0;
  long k = 0;
  for (auto _ : state) {
    if (line.SendDue(t)) line.Send(t, packet);
    line.Step(t, &received);
    benchmark::DoNotOptimize(received);
    t = static_cast<double>(++k) * 1e-3;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["in_flight"] = static_cast<double>(line.stats().in_flight);
}

// args: in_order (1/0), jitter (ms)
BENCHMARK_TEMPLATE(BM_SendAndStepPerTick, SmallPacket)->Args({1, 0})->Args({1, 50})->Args({0, 50});
BENCHMARK_TEMPLATE(BM_SendAndStepPerTick, LargePacket)->Args({1, 0})->Args({0, 50});

}  // namespace
}  // namespace teleassist::delay

BENCHMARK_MAIN();
