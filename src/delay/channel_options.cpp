#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/delay/delay_line.hpp"

namespace teleassist::delay {

ChannelOptionsProblem CheckChannelOptions(const ChannelOptions& o) {
  const auto got = [](double v) { return ", got " + core::FormatNumber(v); };
  // !(x >= 0) also refuses NaN
  if (!(o.delay_s >= 0.0) || !std::isfinite(o.delay_s)) {
    return {"delay_s", "must be a finite latency >= 0 s" + got(o.delay_s)};
  }
  if (!(o.jitter_s >= 0.0) || !std::isfinite(o.jitter_s)) {
    return {"jitter_s", "must be a finite jitter >= 0 s" + got(o.jitter_s)};
  }
  if (!(o.loss >= 0.0 && o.loss < 1.0)) {
    return {"loss", "must be a probability in [0, 1)" + got(o.loss)};
  }
  if (!(o.burst_length >= 1.0) || !std::isfinite(o.burst_length)) {
    return {"burst_length", "must be a mean run of losses >= 1 packet" + got(o.burst_length)};
  }
  if (!(o.send_rate_hz > 0.0) || !std::isfinite(o.send_rate_hz)) {
    return {"send_rate_hz", "must be a finite rate > 0 Hz" + got(o.send_rate_hz)};
  }
  // the Gilbert chain's entry probability p = loss / (burst_length (1 − loss)) must be <= 1
  if (o.burst_length > 1.0 && o.loss > o.burst_length / (1.0 + o.burst_length)) {
    return {"burst_length", "a mean run of " + core::FormatNumber(o.burst_length) +
                                " lost packets cannot give a loss rate of " +
                                core::FormatNumber(o.loss) +
                                " (at most burst_length / (1 + burst_length) = " +
                                core::FormatNumber(o.burst_length / (1.0 + o.burst_length)) + ")"};
  }
  if ((o.delay_s + o.jitter_s) * o.send_rate_hz > kMaxPacketsInFlight) {
    return {"delay_s", "(delay_s + jitter_s) * send_rate_hz = " +
                           core::FormatNumber((o.delay_s + o.jitter_s) * o.send_rate_hz) +
                           " packets in flight, more than the " +
                           core::FormatNumber(kMaxPacketsInFlight) + " the line preallocates"};
  }
  return {};
}

void ValidateChannelOptions(const ChannelOptions& options) {
  const ChannelOptionsProblem problem = CheckChannelOptions(options);
  if (problem.key != nullptr) {
    throw std::invalid_argument(std::string("ValidateChannelOptions(): ") + problem.key + " " +
                                problem.problem);
  }
}

ChannelOptions ParseChannelOptions(const core::ConfigNode& node) {
  ChannelOptions o;
  if (node.IsNull()) return o;  // an empty section: every default
  node.ExpectKeys({"delay_s", "jitter_s", "loss", "burst_length", "send_rate_hz", "in_order"});
  o.delay_s = node.GetDouble("delay_s", o.delay_s);
  o.jitter_s = node.GetDouble("jitter_s", o.jitter_s);
  o.loss = node.GetDouble("loss", o.loss);
  o.burst_length = node.GetDouble("burst_length", o.burst_length);
  o.send_rate_hz = node.GetDouble("send_rate_hz", o.send_rate_hz);
  o.in_order = node.GetBool("in_order", o.in_order);
  const ChannelOptionsProblem problem = CheckChannelOptions(o);
  if (problem.key != nullptr) node.FailAtKey(problem.key, problem.problem);
  return o;
}

}  // namespace teleassist::delay
