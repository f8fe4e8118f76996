#include <algorithm>
#include <cmath>
#include <limits>

#include "teleassist/delay/delay_line.hpp"

namespace teleassist::delay {
namespace {

/// A double in [0, 1) from the generator's top 53 bits: the same numbers on every standard
/// library (std::uniform_real_distribution's algorithm is implementation-defined).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

void ChannelSchedule::Reset(const ChannelOptions& options, std::uint64_t seed) {
  ValidateChannelOptions(options);
  options_ = options;
  rng_.seed(seed);
  next_index_ = 0;
  last_arrival_ = -std::numeric_limits<double>::infinity();
  in_burst_ = false;
  // Gilbert chain: leave the bad state with r = 1/L, enter it with p = loss·r/(1 − loss)
  const double r = 1.0 / options.burst_length;
  enter_burst_ = options.loss * r / (1.0 - options.loss);
  stay_burst_ = 1.0 - r;
  is_reset_ = true;
}

bool ChannelSchedule::SendDue(double t) const {
  return is_reset_ &&
         t + kTimeTolerance >= static_cast<double>(next_index_) / options_.send_rate_hz;
}

bool ChannelSchedule::Schedule(double t, double* arrival) {
  // the grid stays n/rate: a late send does not shift the later grid points
  const double passed = std::floor((t + kTimeTolerance) * options_.send_rate_hz);
  if (passed + 1.0 > static_cast<double>(next_index_)) {
    next_index_ = static_cast<long>(passed) + 1;
  }
  // one draw for loss, one for jitter, always, in this order
  const double u_loss = Uniform01(rng_);
  const double u_jitter = Uniform01(rng_);
  bool lost = false;
  if (options_.burst_length > 1.0) {
    in_burst_ = in_burst_ ? u_loss < stay_burst_ : u_loss < enter_burst_;
    lost = in_burst_;
  } else {
    lost = u_loss < options_.loss;
  }
  if (lost) return false;
  double a = t + options_.delay_s + options_.jitter_s * u_jitter;
  if (options_.in_order) a = std::max(a, last_arrival_);  // FIFO: never overtake
  last_arrival_ = a;
  *arrival = a;
  return true;
}

int ChannelSchedule::Capacity() const {
  return static_cast<int>(
             std::ceil((options_.delay_s + options_.jitter_s) * options_.send_rate_hz)) +
         2;
}

}  // namespace teleassist::delay
