// Channel options: parsing a config section, defaults, and every bad key or value as a located
// ConfigError (file:line:col and the key); the same checks on the struct as std::invalid_argument.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/delay/delay_line.hpp"

namespace teleassist::delay {
namespace {

std::string ConfigMessage(const std::string& text) {
  try {
    ParseChannelOptions(core::ConfigNode::Parse(text, "trial.yaml").Child("uplink"));
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for\n" << text;
  return "";
}

TEST(ChannelOptionsTest, ReadsEveryKeyAndDefaultsTheRest) {
  const core::ConfigNode root = core::ConfigNode::Parse(
      "uplink:\n  delay_s: 0.5\n  jitter_s: 0.02\n  loss: 0.1\n  burst_length: 3\n"
      "  send_rate_hz: 50\n  in_order: false\ndownlink: {delay_s: 1.5}\nempty:\n",
      "trial.yaml");
  const ChannelOptions up = ParseChannelOptions(root.Child("uplink"));
  EXPECT_EQ(up.delay_s, 0.5);
  EXPECT_EQ(up.jitter_s, 0.02);
  EXPECT_EQ(up.loss, 0.1);
  EXPECT_EQ(up.burst_length, 3.0);
  EXPECT_EQ(up.send_rate_hz, 50.0);
  EXPECT_FALSE(up.in_order);
  const ChannelOptions down = ParseChannelOptions(root.Child("downlink"));
  const ChannelOptions defaults;
  EXPECT_EQ(down.delay_s, 1.5);
  EXPECT_EQ(down.jitter_s, defaults.jitter_s);
  EXPECT_EQ(down.loss, defaults.loss);
  EXPECT_EQ(down.burst_length, defaults.burst_length);
  EXPECT_EQ(down.send_rate_hz, defaults.send_rate_hz);
  EXPECT_EQ(down.in_order, defaults.in_order);
  const ChannelOptions empty = ParseChannelOptions(root.Child("empty"));
  EXPECT_EQ(empty.send_rate_hz, defaults.send_rate_hz);
}

TEST(ChannelOptionsTest, EveryBadKeyOrValueNamesFileLineColumnAndKey) {
  EXPECT_EQ(ConfigMessage("uplink:\n  delay_s: 0.1\n  dealy_s: 2\n"),
            "trial.yaml:3:3: unknown key 'uplink.dealy_s' (expected one of: delay_s, jitter_s, "
            "loss, burst_length, send_rate_hz, in_order)");
  EXPECT_EQ(ConfigMessage("uplink:\n  delay_s: -0.5\n"),
            "trial.yaml:2:12: uplink.delay_s: must be a finite latency >= 0 s, got -0.5");
  EXPECT_EQ(ConfigMessage("uplink:\n  jitter_s: -1\n"),
            "trial.yaml:2:13: uplink.jitter_s: must be a finite jitter >= 0 s, got -1");
  EXPECT_EQ(ConfigMessage("uplink:\n  loss: 1\n"),
            "trial.yaml:2:9: uplink.loss: must be a probability in [0, 1), got 1");
  EXPECT_EQ(ConfigMessage("uplink:\n  loss: -0.1\n"),
            "trial.yaml:2:9: uplink.loss: must be a probability in [0, 1), got -0.1");
  EXPECT_EQ(ConfigMessage("uplink:\n  burst_length: 0.5\n"),
            "trial.yaml:2:17: uplink.burst_length: must be a mean run of losses >= 1 packet, got "
            "0.5");
  EXPECT_EQ(ConfigMessage("uplink:\n  send_rate_hz: 0\n"),
            "trial.yaml:2:17: uplink.send_rate_hz: must be a finite rate > 0 Hz, got 0");
  EXPECT_EQ(ConfigMessage("uplink:\n  send_rate_hz: -10\n"),
            "trial.yaml:2:17: uplink.send_rate_hz: must be a finite rate > 0 Hz, got -10");
  EXPECT_EQ(ConfigMessage("uplink:\n  loss: 0.9\n  burst_length: 2\n"),
            "trial.yaml:3:17: uplink.burst_length: a mean run of 2 lost packets cannot give a "
            "loss rate of 0.9 (at most burst_length / (1 + burst_length) = 0.6666666666666666)");
  EXPECT_EQ(ConfigMessage("uplink:\n  delay_s: 1e5\n  send_rate_hz: 1000\n"),
            "trial.yaml:2:12: uplink.delay_s: (delay_s + jitter_s) * send_rate_hz = 100000000 "
            "packets in flight, more than the 1000000 the line preallocates");
  EXPECT_EQ(ConfigMessage("uplink:\n  in_order: maybe\n"),
            "trial.yaml:2:13: uplink.in_order: expected true or false, got 'maybe'");
  EXPECT_EQ(ConfigMessage("uplink:\n  delay_s: soon\n"),
            "trial.yaml:2:12: uplink.delay_s: expected a finite number, got 'soon'");
  EXPECT_EQ(ConfigMessage("uplink: 3\n"),
            "trial.yaml:1:9: uplink: expected a map with keys: delay_s, jitter_s, loss, "
            "burst_length, send_rate_hz, in_order");
}

TEST(ChannelOptionsTest, ValidateNamesTheField) {
  const auto message = [](const std::function<void(ChannelOptions*)>& change) {
    ChannelOptions o;
    change(&o);
    try {
      ValidateChannelOptions(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([](ChannelOptions*) {}), "no error");
  EXPECT_EQ(message([](ChannelOptions* o) { o->delay_s = -1.0; }),
            "ValidateChannelOptions(): delay_s must be a finite latency >= 0 s, got -1");
  EXPECT_EQ(
      message([](ChannelOptions* o) { o->delay_s = std::numeric_limits<double>::quiet_NaN(); }),
      "ValidateChannelOptions(): delay_s must be a finite latency >= 0 s, got nan");
  EXPECT_EQ(message([](ChannelOptions* o) { o->loss = 1.0; }),
            "ValidateChannelOptions(): loss must be a probability in [0, 1), got 1");
  EXPECT_EQ(message([](ChannelOptions* o) { o->burst_length = 0.0; }),
            "ValidateChannelOptions(): burst_length must be a mean run of losses >= 1 packet, "
            "got 0");
  EXPECT_EQ(message([](ChannelOptions* o) { o->send_rate_hz = 0.0; }),
            "ValidateChannelOptions(): send_rate_hz must be a finite rate > 0 Hz, got 0");
  // Reset validates too
  ChannelOptions bad;
  bad.jitter_s = -0.1;
  ChannelSchedule schedule;
  EXPECT_THROW(schedule.Reset(bad, 1), std::invalid_argument);
  EXPECT_FALSE(schedule.is_reset());
}

}  // namespace
}  // namespace teleassist::delay
