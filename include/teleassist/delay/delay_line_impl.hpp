#pragma once
/// @file
/// Template bodies of delay::DelayLine (included by delay_line.hpp; not a public header on its
/// own).

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "teleassist/delay/delay_line.hpp"

namespace teleassist::delay {

template <class Packet>
void DelayLine<Packet>::Reset(const ChannelOptions& options, std::uint64_t seed) {
  // fixed-size packets (Eigen fixed-size members are fine, though not trivially copyable): they
  // are copied in Send and Step, which must not allocate or throw
  static_assert(std::is_copy_assignable_v<Packet> && std::is_default_constructible_v<Packet>,
                "DelayLine carries fixed-size packets copied without allocation in Send and Step");
  schedule_.Reset(options, seed);
  const int capacity = schedule_.Capacity();
  flight_.assign(static_cast<std::size_t>(capacity), Slot{});
  due_.assign(static_cast<std::size_t>(capacity), 0);
  is_due_.assign(static_cast<std::size_t>(capacity), 0);
  head_ = 0;
  count_ = 0;
  earliest_arrival_ = std::numeric_limits<double>::infinity();
  held_ = Received<Packet>{};
  stats_ = ChannelStats{};
}

template <class Packet>
core::Status DelayLine<Packet>::Send(double t, const Packet& packet) {
  if (!schedule_.is_reset()) return core::Status::kNotReset;
  if (!std::isfinite(t)) return core::Status::kNotFinite;
  ++stats_.sent;
  double arrival = 0.0;
  if (!schedule_.Schedule(t, &arrival)) {
    ++stats_.lost;
    return core::Status::kOk;
  }
  core::Status status = core::Status::kOk;
  const int capacity = static_cast<int>(flight_.size());
  if (count_ == capacity) {
    // full: the oldest packet in flight gives way (counted lost)
    head_ = (head_ + 1) % capacity;
    --count_;
    --stats_.in_flight;
    ++stats_.lost;
    status = core::Status::kSaturated;
    // earliest_arrival_ stays a lower bound of what is in flight: Step recomputes it
  }
  Slot& slot = flight_[static_cast<std::size_t>((head_ + count_) % capacity)];
  slot.send_time = t;
  slot.arrival = arrival;
  slot.packet = packet;
  ++count_;
  ++stats_.in_flight;
  earliest_arrival_ = std::min(earliest_arrival_, arrival);
  return status;
}

template <class Packet>
core::Status DelayLine<Packet>::Step(double t, Received<Packet>* out) {
  if (!schedule_.is_reset()) return core::Status::kNotReset;
  if (!std::isfinite(t)) return core::Status::kNotFinite;
  held_.fresh = false;
  if (count_ > 0 && earliest_arrival_ <= t + kTimeTolerance) {
    // the packets due now, in order of arrival (ties: send order, as the ring holds them)
    const int capacity = static_cast<int>(flight_.size());
    int n_due = 0;
    double earliest_left = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count_; ++i) {
      const int at = (head_ + i) % capacity;
      const Slot& slot = flight_[static_cast<std::size_t>(at)];
      if (slot.arrival <= t + kTimeTolerance) {
        due_[static_cast<std::size_t>(n_due++)] = at;
        is_due_[static_cast<std::size_t>(at)] = 1;
      } else {
        earliest_left = std::min(earliest_left, slot.arrival);
        // in order, arrivals do not decrease along the ring: the due packets are a prefix
        if (schedule_.options().in_order) break;
      }
    }
    if (!schedule_.options().in_order) {
      // in-place introsort of preallocated ints: no allocation
      const auto send_rank = [&](int at) { return (at - head_ + capacity) % capacity; };
      std::sort(due_.begin(), due_.begin() + n_due, [&](int a, int b) {
        const Slot& sa = flight_[static_cast<std::size_t>(a)];
        const Slot& sb = flight_[static_cast<std::size_t>(b)];
        if (sa.arrival != sb.arrival) return sa.arrival < sb.arrival;
        return send_rank(a) < send_rank(b);
      });
    }
    for (int k = 0; k < n_due; ++k) {
      const Slot& slot = flight_[static_cast<std::size_t>(due_[static_cast<std::size_t>(k)])];
      --stats_.in_flight;
      if (!held_.has_packet || slot.send_time >= held_.send_time) {
        held_.has_packet = true;
        held_.fresh = true;
        held_.packet = slot.packet;
        held_.send_time = slot.send_time;
        ++stats_.delivered;
      } else {
        ++stats_.reordered;  // a newer packet arrived first
      }
    }
    Compact();
    earliest_arrival_ = earliest_left;
  }
  if (held_.has_packet) {
    held_.age_s = t - held_.send_time;
    stats_.age_sum_s += held_.age_s;
    ++stats_.age_samples;
    stats_.age_max_s = std::max(stats_.age_max_s, held_.age_s);
  }
  *out = held_;
  return core::Status::kOk;
}

template <class Packet>
void DelayLine<Packet>::Compact() {
  const int capacity = static_cast<int>(flight_.size());
  // skip the due prefix (all of them in in-order mode), then move the survivors down
  int first = 0;
  while (first < count_ && is_due_[static_cast<std::size_t>((head_ + first) % capacity)] != 0) {
    is_due_[static_cast<std::size_t>((head_ + first) % capacity)] = 0;
    ++first;
  }
  const int new_head = (head_ + first) % capacity;
  int kept = 0;
  for (int i = first; i < count_; ++i) {
    const int from = (head_ + i) % capacity;
    if (is_due_[static_cast<std::size_t>(from)] != 0) {
      is_due_[static_cast<std::size_t>(from)] = 0;
      continue;
    }
    const int to = (new_head + kept) % capacity;
    if (to != from) flight_[static_cast<std::size_t>(to)] = flight_[static_cast<std::size_t>(from)];
    ++kept;
  }
  head_ = new_head;
  count_ = kept;
}

}  // namespace teleassist::delay
