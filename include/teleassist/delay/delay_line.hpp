#pragma once
/// @file
/// A one-way communication channel in simulated time: fixed latency, seeded jitter, packet loss
/// (independent or in bursts), a send rate, in-order or out-of-order delivery. The receiver keeps
/// the newest packet it has (by send time) and knows its age. One DelayLine per direction.
///
///   delay::DelayLine<teleop::UplinkPacket> uplink;
///   uplink.Reset(options, seed);
///   per tick:  if (uplink.SendDue(t)) uplink.Send(t, packet);
///              uplink.Step(t, &received);      // received.has_packet, .packet, .age_s
///
/// Timing model, per packet k sent at s_k (the sender sends when SendDue(t): on the grid
/// s = 0, 1/rate, 2/rate, ... of the send rate, at the first tick at or after each grid point):
///   lost with probability `loss`: independently when burst_length == 1; when burst_length > 1 by a
///   two-state (Gilbert) chain whose bad state loses every packet and whose good state none: it
///   leaves the bad state with probability r = 1/burst_length per packet and enters it with
///   p = loss·r/(1 − loss), so the stationary loss rate is p/(p + r) = loss and the mean run of
///   consecutive losses is burst_length packets (requires p <= 1, i.e.
///   loss <= burst_length/(1 + burst_length)); the chain starts in the good state;
///   otherwise arrival a_k = s_k + delay_s + u_k, u_k uniform in [0, jitter_s] (so a_k − s_k lies
///   in [delay_s, delay_s + jitter_s]);
///   in-order delivery: a_k ← max(a_k, a_{k'}) over earlier delivered packets k' (a packet never
///   overtakes an earlier one: a FIFO link); out-of-order: each packet arrives at its own a_k.
/// Step(t) delivers every packet with a_k <= t (packets due in the same Step are taken in order of
/// a_k, ties in send order). The receiver keeps the delivered packet with the largest send time; a
/// packet that arrives after a newer one is counted as reordered and dropped.
/// Times are compared with kTimeTolerance, so that a tick computed as k·dt meets a grid point
/// n/rate or an arrival s + delay that is the same instant up to round-off. A delay longer than the
/// trial means nothing arrives (has_packet stays false). Random numbers come from a per-line
/// std::mt19937_64 seeded in Reset(), consumed in a fixed order (one draw for loss and one for
/// jitter per packet, both drawn whatever the options, turned into doubles in [0, 1) by the top 53
/// bits rather than by a library distribution), so a seed gives the same schedule on every run and
/// every standard library.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "teleassist/core/status.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::delay {

/// Two instants closer than this are the same instant (s): ticks k·dt and grid points n/rate differ
/// by round-off (~1e-13 s after an hour); 1 ns is six orders below a 1 ms tick.
inline constexpr double kTimeTolerance = 1e-9;
/// Largest (delay_s + jitter_s) · send_rate_hz accepted: the in-flight buffer is preallocated for
/// that many packets (1e6 is 2.8 h of 100 Hz traffic; a delay longer than the trial needs less).
inline constexpr double kMaxPacketsInFlight = 1e6;

struct ChannelOptions {
  double delay_s = 0.0;         ///< fixed one-way latency (s), >= 0
  double jitter_s = 0.0;        ///< extra latency uniform in [0, jitter_s] (s), >= 0
  double loss = 0.0;            ///< mean packet-loss probability, in [0, 1)
  double burst_length = 1.0;    ///< mean run of consecutive losses (packets), >= 1; 1 = independent
  double send_rate_hz = 100.0;  ///< packets per second, > 0
  bool in_order = true;         ///< FIFO delivery (true) or each packet on its own time (false)
};

/// Reads a channel config section {delay_s, jitter_s, loss, burst_length, send_rate_hz, in_order};
/// every key optional (defaults above; an empty section is all defaults), unknown keys and
/// out-of-range values are ConfigErrors naming file:line:col and the key.
ChannelOptions ParseChannelOptions(const core::ConfigNode& node);
/// @throws std::invalid_argument naming the field when a value is out of range.
void ValidateChannelOptions(const ChannelOptions& options);

/// The first problem of `options`, or an empty key: what ValidateChannelOptions and
/// ParseChannelOptions report (the key names the field, `problem` says what is wrong).
struct ChannelOptionsProblem {
  const char* key = nullptr;
  std::string problem;
};
ChannelOptionsProblem CheckChannelOptions(const ChannelOptions& options);

/// Counters of one channel since Reset() (for the trial's events and metrics).
struct ChannelStats {
  long sent = 0;
  long lost = 0;           ///< dropped by the loss model (or by a full buffer, see Send())
  long delivered = 0;      ///< arrived and became the newest packet
  long reordered = 0;      ///< arrived after a newer packet (out-of-order mode only), dropped
  long in_flight = 0;      ///< sent, not lost, not yet arrived
  double age_sum_s = 0.0;  ///< Σ over Step() calls with a packet of its age (for the mean)
  long age_samples = 0;
  double age_max_s = 0.0;
  double mean_age_s() const { return age_samples > 0 ? age_sum_s / age_samples : 0.0; }
};

/// The newest packet the receiver holds.
template <class Packet>
struct Received {
  bool has_packet = false;  ///< false until the first packet arrives
  bool fresh = false;       ///< a newer packet arrived in the last Step()
  Packet packet{};          ///< the newest packet (by send time)
  double send_time = 0.0;   ///< its send time (s)
  double age_s = 0.0;       ///< t − send_time at the last Step() (s)
};

/// Schedules arrivals; independent of the payload (tested on its own).
class ChannelSchedule {
 public:
  /// @throws std::invalid_argument from ValidateChannelOptions().
  void Reset(const ChannelOptions& options, std::uint64_t seed);
  /// True when a packet is due at time t: t is at or after the next send-grid point that no
  /// Schedule() has passed yet (false before Reset()).
  bool SendDue(double t) const;
  /// Registers a packet sent at `t`: returns false when it is lost, else its arrival time in
  /// *arrival. Advances the send grid past t.
  bool Schedule(double t, double* arrival);
  const ChannelOptions& options() const { return options_; }
  bool is_reset() const { return is_reset_; }
  /// Packets that can be in flight at once (for preallocation): ceil((delay + jitter) · rate) + 2.
  int Capacity() const;

 private:
  ChannelOptions options_;
  std::mt19937_64 rng_;
  long next_index_ = 0;       // index of the next send-grid point
  double last_arrival_ = 0;   // for in-order delivery (-inf after Reset)
  bool in_burst_ = false;     // Gilbert chain state
  double enter_burst_ = 0.0;  // p: good → bad per packet
  double stay_burst_ = 0.0;   // 1 − r: bad → bad per packet
  bool is_reset_ = false;
};

/// A one-way delay line carrying `Packet` (a fixed-size, trivially copyable struct).
template <class Packet>
class DelayLine {
 public:
  /// Preallocates the in-flight buffer. @throws std::invalid_argument on bad options.
  void Reset(const ChannelOptions& options, std::uint64_t seed);
  bool SendDue(double t) const { return schedule_.SendDue(t); }
  /// Sends `packet` at time t (whether or not it is due; the runner asks SendDue first).
  /// No allocation. Returns kOk (also when the loss model drops it), kSaturated when the buffer
  /// was full and the oldest packet in flight was dropped and counted lost (cannot happen with
  /// Capacity() unless the sender exceeds its rate), kNotReset before Reset(), kNotFinite for a
  /// non-finite t or packet time (nothing sent).
  core::Status Send(double t, const Packet& packet);
  /// Delivers every packet that has arrived by t and copies the newest packet held into *out
  /// (the line keeps it: *out may be a fresh object every tick). Returns kOk, kNotReset before
  /// Reset() (*out untouched), kNotFinite for a non-finite t (nothing delivered, *out untouched).
  /// No allocation, no throw. Send() and Step() times must not decrease.
  core::Status Step(double t, Received<Packet>* out);

  /// What the receiver holds after the last Step().
  const Received<Packet>& received() const { return held_; }
  const ChannelStats& stats() const { return stats_; }
  const ChannelOptions& options() const { return schedule_.options(); }

 private:
  struct Slot {
    double send_time = 0.0, arrival = 0.0;
    Packet packet{};
  };
  // removes the slots marked due from the ring, keeping the others in send order
  void Compact();

  ChannelSchedule schedule_;
  std::vector<Slot> flight_;  // ring buffer in send order, capacity from Reset()
  std::vector<int> due_;      // ring positions due in this Step (scratch, same capacity)
  std::vector<char> is_due_;  // per ring position (scratch)
  int head_ = 0, count_ = 0;
  double earliest_arrival_ = 0.0;  // min arrival in flight (+inf when empty): Step's fast path
  Received<Packet> held_;
  ChannelStats stats_;
};

}  // namespace teleassist::delay

#include "teleassist/delay/delay_line_impl.hpp"
