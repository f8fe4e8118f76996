// The delay line in simulated time on the trial's 1 ms tick grid: exact latency, bounded and spread
// jitter, loss and burst statistics against their distributions, ordering modes, hold-last, a
// delay longer than the trial, determinism, the send grid and the statistics counters.
#include "teleassist/delay/delay_line.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_packet.hpp"

namespace teleassist::delay {
namespace {

using testing::MakePacket;
using testing::TestPacket;

/// The trial's physics tick (s).
constexpr double kTick = 1e-3;
/// Statistical bounds are this many standard deviations wide: a false failure once in ~16000 runs
/// for a normal statistic (and the seeds are fixed, so a run either passes or fails every time).
constexpr double kSigmas = 4.0;

/// One sent packet as the test saw it.
struct Sent {
  long seq;
  double send_time;
};

/// Runs a 1 kHz loop from t = 0 for `duration` s: sends when due, steps every tick; calls
/// visit(t, received) after each Step. Times are accumulated like MuJoCo's d->time (t += dt), so
/// round-off is part of what is tested. Returns what was sent.
template <class Visit>
std::vector<Sent> RunLoop(DelayLine<TestPacket>* line, double duration, Visit visit) {
  std::vector<Sent> sent;
  Received<TestPacket> received;
  const long ticks = std::lround(duration / kTick);
  double t = 0.0;
  for (long k = 0; k <= ticks; ++k, t += kTick) {
    if (line->SendDue(t)) {
      const long seq = static_cast<long>(sent.size());
      EXPECT_EQ(line->Send(t, MakePacket(seq)), core::Status::kOk);
      sent.push_back({seq, t});
    }
    EXPECT_EQ(line->Step(t, &received), core::Status::kOk);
    visit(t, received);
  }
  return sent;
}

void ExpectConsistent(const ChannelStats& s) {
  EXPECT_EQ(s.sent, s.lost + s.delivered + s.reordered + s.in_flight)
      << "sent " << s.sent << " lost " << s.lost << " delivered " << s.delivered << " reordered "
      << s.reordered << " in flight " << s.in_flight;
}

TEST(DelayLineTest, ZeroJitterDeliversOnTheFirstTickAtOrAfterSendPlusDelay) {
  // on the tick grid (250 ms) and between ticks (250.4 ms): arrival is the first tick >= s + delay
  for (const double delay : {0.0, 0.25, 0.2504, 2.0}) {
    SCOPED_TRACE(delay);
    ChannelOptions options;
    options.delay_s = delay;
    DelayLine<TestPacket> line;
    line.Reset(options, 1);
    std::vector<double> arrival_tick;  // by seq
    long last_seq = -1;
    const std::vector<Sent> sent =
        RunLoop(&line, 4.0, [&](double t, const Received<TestPacket>& r) {
          if (r.fresh) {
            EXPECT_EQ(r.packet.seq, last_seq + 1);  // every packet, in order, none skipped
            last_seq = r.packet.seq;
            EXPECT_EQ(r.packet.payload[6], static_cast<double>(r.packet.seq));
            arrival_tick.push_back(t);
          }
        });
    ASSERT_GT(arrival_tick.size(), 100u);
    for (std::size_t k = 0; k < arrival_tick.size(); ++k) {
      const double due = sent[k].send_time + delay;
      EXPECT_GE(arrival_tick[k], due - kTimeTolerance);
      EXPECT_LT(arrival_tick[k] - kTick, due - kTimeTolerance);
    }
    // on the tick grid the age at arrival is the delay itself
    const std::vector<double> grid_delays = {0.0, 0.25, 2.0};
    if (std::find(grid_delays.begin(), grid_delays.end(), delay) != grid_delays.end()) {
      for (std::size_t k = 0; k < arrival_tick.size(); ++k) {
        EXPECT_NEAR(arrival_tick[k] - sent[k].send_time, delay, 1e-12);
      }
    }
  }
}

TEST(DelayLineTest, ScheduleWithoutJitterIsSendTimePlusDelayExactly) {
  ChannelOptions options;
  options.delay_s = 0.7;
  ChannelSchedule schedule;
  schedule.Reset(options, 3);
  for (int k = 0; k < 1000; ++k) {
    const double s = k * 0.01;
    double a = 0.0;
    ASSERT_TRUE(schedule.Schedule(s, &a));
    EXPECT_EQ(a, s + 0.7);
  }
}

TEST(DelayLineTest, JitterStaysWithinDelayPlusJitterAndSpreadsOverIt) {
  constexpr int kPackets = 10000;
  constexpr double kDelay = 0.3, kJitter = 0.15;
  for (const bool in_order : {false, true}) {
    SCOPED_TRACE(in_order ? "in order" : "out of order");
    ChannelOptions options;
    options.delay_s = kDelay;
    options.jitter_s = kJitter;
    options.in_order = in_order;
    ChannelSchedule schedule;
    schedule.Reset(options, 11);
    double lo = 1e9, hi = -1e9, sum = 0.0, last_arrival = -1.0;
    bool fifo = true;
    int bins[10] = {};
    for (int k = 0; k < kPackets; ++k) {
      const double s = k / options.send_rate_hz;
      double a = 0.0;
      ASSERT_TRUE(schedule.Schedule(s, &a));
      fifo = fifo && a >= last_arrival;
      last_arrival = a;
      const double latency = a - s;
      ASSERT_GE(latency, kDelay - 1e-12);
      ASSERT_LE(latency, kDelay + kJitter + 1e-12);
      lo = std::min(lo, latency);
      hi = std::max(hi, latency);
      sum += latency;
      ++bins[std::clamp(static_cast<int>((latency - kDelay) / kJitter * 10.0), 0, 9)];
    }
    // the latest arrival comes within 0.1 % of the bound (P(miss) = 0.999^10^4 ~ 5e-5)
    EXPECT_GT(hi, kDelay + (1.0 - 1e-3) * kJitter);
    if (in_order) {
      // FIFO: a packet waits for the ones before it, so latencies pile up towards the bound
      EXPECT_TRUE(fifo) << "an arrival overtook an earlier one";
    } else {
      EXPECT_LT(lo, kDelay + 1e-3 * kJitter);
      // uniform: mean delay + jitter/2 within 4σ (σ = jitter/√12/√n), every tenth occupied ~n/10
      const double sigma = kJitter / std::sqrt(12.0 * kPackets);
      EXPECT_NEAR(sum / kPackets, kDelay + kJitter / 2.0, kSigmas * sigma);
      const double bin_sigma = std::sqrt(kPackets * 0.1 * 0.9);
      for (const int b : bins) EXPECT_NEAR(b, kPackets * 0.1, kSigmas * bin_sigma);
    }
  }
}

/// Loss rate and mean loss run of `n` packets through a schedule.
struct LossRuns {
  double rate = 0.0;
  double mean_run = 0.0;
  long runs = 0;
};
LossRuns MeasureLoss(const ChannelOptions& options, int n, std::uint64_t seed) {
  ChannelSchedule schedule;
  schedule.Reset(options, seed);
  long lost = 0, run_total = 0, runs = 0, run = 0;
  for (int k = 0; k < n; ++k) {
    double a = 0.0;
    if (!schedule.Schedule(k / options.send_rate_hz, &a)) {
      ++lost;
      ++run;
    } else if (run > 0) {
      run_total += run;
      ++runs;
      run = 0;
    }
  }
  if (run > 0) {
    run_total += run;
    ++runs;
  }
  return {static_cast<double>(lost) / n, runs > 0 ? static_cast<double>(run_total) / runs : 0.0,
          runs};
}

TEST(DelayLineTest, IndependentLossRateWithinTheBinomialBound) {
  constexpr int kPackets = 100000;
  for (const double loss : {0.01, 0.1, 0.5}) {
    SCOPED_TRACE(loss);
    ChannelOptions options;
    options.loss = loss;
    const LossRuns m = MeasureLoss(options, kPackets, 5);
    EXPECT_NEAR(m.rate, loss, kSigmas * std::sqrt(loss * (1.0 - loss) / kPackets));
    // independent losses: runs are geometric with mean 1/(1 − loss), σ² = loss/(1 − loss)²/runs
    const double run_sigma = std::sqrt(loss / m.runs) / (1.0 - loss);
    EXPECT_NEAR(m.mean_run, 1.0 / (1.0 - loss), kSigmas * run_sigma);
  }
  ChannelOptions none;
  EXPECT_EQ(MeasureLoss(none, 1000, 5).rate, 0.0);
}

TEST(DelayLineTest, BurstLossRateAndMeanRunLength) {
  constexpr int kPackets = 100000;
  for (const auto& [loss, burst] :
       {std::pair{0.05, 3.0}, std::pair{0.2, 4.0}, std::pair{0.1, 10.0}}) {
    SCOPED_TRACE(::testing::Message() << "loss " << loss << " burst " << burst);
    ChannelOptions options;
    options.loss = loss;
    options.burst_length = burst;
    const LossRuns m = MeasureLoss(options, kPackets, 9);
    // the chain's losses are correlated (lag-1 correlation λ = 1 − p − r): the variance of the
    // mean rate is the binomial one times (1 + λ)/(1 − λ)
    const double r = 1.0 / burst, p = loss * r / (1.0 - loss), lambda = 1.0 - p - r;
    const double sigma =
        std::sqrt(loss * (1.0 - loss) / kPackets * (1.0 + lambda) / (1.0 - lambda));
    EXPECT_NEAR(m.rate, loss, kSigmas * sigma);
    // runs are geometric with mean 1/r = burst_length, variance (1 − r)/r²
    const double run_sigma = std::sqrt((1.0 - r) / (r * r) / m.runs);
    EXPECT_NEAR(m.mean_run, burst, kSigmas * run_sigma);
    EXPECT_GT(m.runs, 100);
  }
}

TEST(DelayLineTest, InOrderNeverDeliversAnOlderPacketAndNeverReorders) {
  ChannelOptions options;
  options.delay_s = 0.1;
  options.jitter_s = 0.2;  // 20 send periods: without FIFO many packets would overtake
  options.in_order = true;
  DelayLine<TestPacket> line;
  line.Reset(options, 21);
  double last_send = -1.0;
  long fresh = 0;
  RunLoop(&line, 5.0, [&](double, const Received<TestPacket>& r) {
    if (r.fresh) {
      EXPECT_GE(r.send_time, last_send);
      last_send = r.send_time;
      ++fresh;
    }
  });
  EXPECT_EQ(line.stats().reordered, 0);
  EXPECT_GT(fresh, 0);
  ExpectConsistent(line.stats());
}

TEST(DelayLineTest, OutOfOrderReordersAndStillHoldsTheNewestBySendTime) {
  ChannelOptions options;
  options.delay_s = 0.1;
  options.jitter_s = 0.2;
  options.in_order = false;
  constexpr std::uint64_t kSeed = 21;
  DelayLine<TestPacket> line;
  line.Reset(options, kSeed);
  // the reference: the same schedule (same seed, same send times) computed on its own
  ChannelSchedule reference;
  reference.Reset(options, kSeed);
  std::vector<std::pair<double, double>> flights;  // (send, arrival) of packets not lost
  std::vector<Sent> sent;
  Received<TestPacket> received;
  double t = 0.0;
  long checked = 0;
  for (long k = 0; k <= 5000; ++k, t += kTick) {
    if (line.SendDue(t)) {
      double a = 0.0;
      if (reference.Schedule(t, &a)) flights.emplace_back(t, a);
      ASSERT_EQ(line.Send(t, MakePacket(static_cast<long>(sent.size()))), core::Status::kOk);
      sent.push_back({static_cast<long>(sent.size()), t});
    }
    ASSERT_EQ(line.Step(t, &received), core::Status::kOk);
    double newest = -1.0;
    for (const auto& [s, a] : flights) {
      if (a <= t + kTimeTolerance) newest = std::max(newest, s);
    }
    ASSERT_EQ(received.has_packet, newest >= 0.0) << "t = " << t;
    if (received.has_packet) {
      ASSERT_EQ(received.send_time, newest) << "t = " << t;
      ASSERT_EQ(received.packet.seq, std::lround(newest * options.send_rate_hz));
      EXPECT_DOUBLE_EQ(received.age_s, t - newest);
      ++checked;
    }
  }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(line.stats().reordered, 50);  // jitter of 20 send periods reorders most packets
  EXPECT_GT(line.stats().delivered, 50);
  ExpectConsistent(line.stats());
}

TEST(DelayLineTest, HoldsTheLastPacketBetweenArrivalsWithGrowingAge) {
  ChannelOptions options;
  options.delay_s = 0.05;
  options.send_rate_hz = 10.0;  // 100 ticks between packets
  DelayLine<TestPacket> line;
  line.Reset(options, 2);
  long fresh = 0, held_ticks = 0;
  long seq = -1;
  double previous_age = -1.0, age_sum = 0.0;
  RunLoop(&line, 2.0, [&](double t, const Received<TestPacket>& r) {
    if (t < 0.05 - kTimeTolerance) {
      EXPECT_FALSE(r.has_packet);
      return;
    }
    ASSERT_TRUE(r.has_packet) << "t = " << t;
    if (r.fresh) {
      ++fresh;
      EXPECT_EQ(r.packet.seq, seq + 1);
      seq = r.packet.seq;
      EXPECT_NEAR(r.age_s, 0.05, 1e-12);
    } else {
      ++held_ticks;
      EXPECT_EQ(r.packet.seq, seq);  // the same packet, kept
      EXPECT_NEAR(r.age_s - previous_age, kTick, 1e-12);
    }
    EXPECT_NEAR(r.age_s, t - r.send_time, 1e-15);
    previous_age = r.age_s;
    age_sum += r.age_s;
  });
  EXPECT_EQ(fresh, 20);  // packets sent at 0, 0.1, ..., 1.9 arrive by 1.95
  EXPECT_EQ(held_ticks, 2001 - 50 - 20);
  EXPECT_NEAR(line.stats().age_max_s, 0.05 + 0.099, 1e-9);
  EXPECT_EQ(line.stats().age_samples, 2001 - 50);
  EXPECT_NEAR(line.stats().mean_age_s(), age_sum / (2001 - 50), 1e-12);
  EXPECT_EQ(line.received().packet.seq, seq);
}

TEST(DelayLineTest, ADelayLongerThanTheTrialDeliversNothing) {
  ChannelOptions options;
  options.delay_s = 5.0;
  DelayLine<TestPacket> line;
  line.Reset(options, 4);
  const std::vector<Sent> sent = RunLoop(&line, 2.0, [&](double, const Received<TestPacket>& r) {
    EXPECT_FALSE(r.has_packet);
    EXPECT_FALSE(r.fresh);
  });
  EXPECT_EQ(sent.size(), 201u);  // 0, 0.01, ..., 2.0
  EXPECT_EQ(line.stats().sent, 201);
  EXPECT_EQ(line.stats().in_flight, 201);
  EXPECT_EQ(line.stats().delivered, 0);
  EXPECT_EQ(line.stats().age_samples, 0);
  EXPECT_EQ(line.stats().mean_age_s(), 0.0);
  ExpectConsistent(line.stats());
}

TEST(DelayLineTest, SameSeedSameScheduleDifferentSeedsDiffer) {
  ChannelOptions options;
  options.delay_s = 0.2;
  options.jitter_s = 0.05;
  options.loss = 0.1;
  options.burst_length = 2.0;
  const auto schedule_of = [&](std::uint64_t seed) {
    ChannelSchedule schedule;
    schedule.Reset(options, seed);
    std::vector<double> arrivals;
    for (int k = 0; k < 500; ++k) {
      double a = 0.0;
      arrivals.push_back(schedule.Schedule(k * 0.01, &a) ? a : -1.0);
    }
    return arrivals;
  };
  EXPECT_EQ(schedule_of(7), schedule_of(7));
  EXPECT_NE(schedule_of(7), schedule_of(8));
  // Reset restarts the sequence
  ChannelSchedule schedule;
  schedule.Reset(options, 7);
  double a0 = 0.0, a1 = 0.0;
  for (int k = 0; k < 10; ++k) schedule.Schedule(k * 0.01, &a0);
  schedule.Reset(options, 7);
  for (int k = 0; k < 10; ++k) schedule.Schedule(k * 0.01, &a1);
  EXPECT_EQ(a0, a1);
}

TEST(DelayLineTest, SendDueFiresOnTheSendGridFromAOneKilohertzLoop) {
  for (const double rate : {100.0, 30.0, 1000.0, 7.0}) {
    SCOPED_TRACE(rate);
    ChannelOptions options;
    options.send_rate_hz = rate;
    DelayLine<TestPacket> line;
    line.Reset(options, 1);
    const std::vector<Sent> sent =
        RunLoop(&line, 10.0 - kTick, [](double, const Received<TestPacket>&) {});
    // exactly rate packets per second over [0, 10)
    EXPECT_EQ(static_cast<double>(sent.size()), 10.0 * rate);
    for (const Sent& s : sent) {
      // at the first tick at or after its grid point
      const double grid = s.seq / rate;
      EXPECT_GE(s.send_time, grid - kTimeTolerance);
      EXPECT_LT(s.send_time - kTick, grid - kTimeTolerance);
    }
  }
  // a late sender does not shift the grid: a send at 0.0137 makes the next one due at 0.02
  ChannelOptions options;
  ChannelSchedule schedule;
  schedule.Reset(options, 1);
  double a = 0.0;
  EXPECT_TRUE(schedule.SendDue(0.0));
  schedule.Schedule(0.0137, &a);
  EXPECT_FALSE(schedule.SendDue(0.0199));
  EXPECT_TRUE(schedule.SendDue(0.02));
}

TEST(DelayLineTest, CountersStayConsistentEveryTick) {
  ChannelOptions options;
  options.delay_s = 0.12;
  options.jitter_s = 0.08;
  options.loss = 0.15;
  options.burst_length = 3.0;
  options.in_order = false;
  DelayLine<TestPacket> line;
  line.Reset(options, 99);
  RunLoop(&line, 6.0, [&](double, const Received<TestPacket>&) { ExpectConsistent(line.stats()); });
  const ChannelStats& s = line.stats();
  EXPECT_EQ(s.sent, 601);
  EXPECT_GT(s.lost, 0);
  EXPECT_GT(s.reordered, 0);
  EXPECT_GT(s.delivered, 0);
  EXPECT_GT(s.in_flight, 0);  // the last 0.12 s are still on their way
  EXPECT_GE(s.age_max_s, 0.12);
  EXPECT_GE(s.mean_age_s(), 0.12);
  EXPECT_LE(s.mean_age_s(), s.age_max_s);
}

TEST(DelayLineTest, SendingFasterThanTheRateOverflowsTheOldestAndSaysSo) {
  ChannelOptions options;
  options.delay_s = 0.1;
  DelayLine<TestPacket> line;
  line.Reset(options, 1);
  ChannelSchedule schedule;
  schedule.Reset(options, 1);
  const int capacity = schedule.Capacity();
  EXPECT_EQ(capacity, 12);  // ceil(0.1 s · 100 Hz) + 2
  core::Status last = core::Status::kOk;
  for (int k = 0; k < capacity + 3; ++k) last = line.Send(k * 1e-3, MakePacket(k));
  EXPECT_EQ(last, core::Status::kSaturated);
  EXPECT_EQ(line.stats().lost, 3);
  EXPECT_EQ(line.stats().in_flight, capacity);
  ExpectConsistent(line.stats());
  // the newest packet still arrives
  Received<TestPacket> r;
  EXPECT_EQ(line.Step(1.0, &r), core::Status::kOk);
  EXPECT_EQ(r.packet.seq, capacity + 2);
  ExpectConsistent(line.stats());
}

TEST(DelayLineTest, StatusBeforeResetAndForNonFiniteTimes) {
  DelayLine<TestPacket> line;
  Received<TestPacket> r;
  r.packet.seq = 42;
  EXPECT_FALSE(line.SendDue(0.0));
  EXPECT_EQ(line.Send(0.0, MakePacket(0)), core::Status::kNotReset);
  EXPECT_EQ(line.Step(0.0, &r), core::Status::kNotReset);
  EXPECT_EQ(r.packet.seq, 42);
  line.Reset(ChannelOptions{}, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(line.Send(nan, MakePacket(0)), core::Status::kNotFinite);
  EXPECT_EQ(line.Step(nan, &r), core::Status::kNotFinite);
  EXPECT_EQ(line.stats().sent, 0);
  EXPECT_EQ(r.packet.seq, 42);
}

TEST(DelayLineTest, ResetClearsEverything) {
  ChannelOptions options;
  options.delay_s = 0.01;
  DelayLine<TestPacket> line;
  line.Reset(options, 1);
  RunLoop(&line, 0.5, [](double, const Received<TestPacket>&) {});
  EXPECT_TRUE(line.received().has_packet);
  line.Reset(options, 1);
  EXPECT_FALSE(line.received().has_packet);
  EXPECT_EQ(line.stats().sent, 0);
  EXPECT_EQ(line.stats().in_flight, 0);
  EXPECT_TRUE(line.SendDue(0.0));
}

}  // namespace
}  // namespace teleassist::delay
