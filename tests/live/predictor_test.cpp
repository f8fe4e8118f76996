// live::Predictor (the predictive display's engine copy) against the real remote engine of batch
// trials: the trials' own tick observer (TrialHooks::on_tick) steps the predictor with what the
// operator side has (the packets sent, the downlink) and keeps the remote engine's reference of
// every tick beside it. No window, no timing.
#include "teleassist/live/predictor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "teleassist/experiments/trial.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;

// one control tick as both sides had it
struct Sample {
  double t = 0;
  bool valid = false;
  core::Pose ghost, reference, sent, received_by_remote, perceived;
  int ghost_mode = -1, mode = -1;
};

experiments::TrialOptions Config(const std::string& file, double up_s, double down_s,
                                 const std::string& mode) {
  experiments::TrialOptions o =
      experiments::LoadTrialConfig(testing::SourceDir() / "configs" / file, testing::SourceDir());
  o.quiet = true;
  o.uplink.delay_s = up_s;
  o.downlink.delay_s = down_s;
  o.assistance.mode = mode;
  o.time_limit_s = 3.0;  // the approach: the hand moves all along
  return o;
}

core::Pose PoseOf(const Eigen::Matrix<double, 7, 1>& mu) {
  core::Pose X;
  X.p = mu.head<3>();
  X.q = mu.tail<4>();
  return X;
}

std::vector<Sample> RunWithPredictor(const experiments::TrialOptions& o, const std::string& name) {
  std::unique_ptr<live::Predictor> predictor;
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>(o.time_limit_s * o.control_rate_hz) + 8);
  live::PredictorOutput out;
  experiments::TrialHooks hooks;
  hooks.on_tick = [&](const experiments::TrialTick& tick) {
    if (!predictor) {
      live::PredictorOptions po;
      po.uplink_delay_s = o.uplink.delay_s;
      po.perception = o.scripted.perception;
      predictor =
          std::make_unique<live::Predictor>(o.assistance, *tick.engine_setup, o.config_file, po);
    }
    live::PredictorInput in;
    in.time = tick.t;
    in.sent = tick.sent;
    in.downlink = tick.downlink;
    EXPECT_EQ(predictor->Step(in, &out), core::Status::kOk);
    Sample s;
    s.t = tick.t;
    s.valid = out.valid;
    s.ghost = out.X_ghost;
    s.ghost_mode = out.mode;
    s.reference = PoseOf(tick.engine->reference.mu);
    s.mode = tick.engine->mode;
    if (tick.sent != nullptr) s.sent = tick.sent->X_cmd;
    if (tick.downlink->has_packet) s.perceived = tick.downlink->packet.X_ee;
    samples.push_back(s);
    return true;
  };
  experiments::RunTrial(o, testing::MakeTempDir("predictor_" + name), hooks);
  return samples;
}

double Distance(const core::Pose& a, const core::Pose& b) { return (a.p - b.p).norm(); }

// the copy and the remote engine take the same inputs when nothing is delayed: identical output
TEST(PredictorTest, WithoutDelayTheGhostIsTheRemoteEnginesReference) {
  for (const std::string mode : {"dc", "sc"}) {
    SCOPED_TRACE(mode);
    const std::vector<Sample> s =
        RunWithPredictor(Config("target_sc.yaml", 0, 0, mode), "zero_" + mode);
    ASSERT_GT(s.size(), 2000u);
    double largest_assistance = 0;  // how far the reference is from the raw command
    for (const Sample& x : s) {
      ASSERT_TRUE(x.valid) << x.t;
      ASSERT_EQ(x.ghost.p, x.reference.p) << x.t;
      ASSERT_EQ(x.ghost.q, x.reference.q) << x.t;
      ASSERT_EQ(x.ghost_mode, x.mode) << x.t;
      largest_assistance = std::max(largest_assistance, Distance(x.reference, x.sent));
    }
    if (mode == "sc") {
      EXPECT_GT(largest_assistance, 5e-3);  // SC's reference is not the command
    } else {
      EXPECT_EQ(largest_assistance, 0.0);
    }
  }
}

// the copy adapts its model to the task frames the operator perceives: with the target believed
// 3 cm off, shared control's ghost (no delay) leaves the remote reference, adapted to the true one
TEST(PredictorTest, TheGhostUsesThePerceivedTaskFrames) {
  experiments::TrialOptions o = Config("target_sc.yaml", 0, 0, "sc");
  o.scripted.perception.target_position = Eigen::Vector3d(0.03, 0, 0);
  const std::vector<Sample> s = RunWithPredictor(o, "perceived");
  double largest = 0;
  for (const Sample& x : s) largest = std::max(largest, Distance(x.ghost, x.reference));
  EXPECT_GT(largest, 3e-3);
}

// direct control under delay: the ghost is the command just sent, the pose the remote side will
// be asked to track when it arrives, ahead of the perceived hand by the round trip
TEST(PredictorTest, UnderDelayInDirectControlTheGhostIsTheCommandSentAndLeads) {
  const double d = 0.3;
  const std::vector<Sample> s = RunWithPredictor(Config("target_sc.yaml", d, d, "dc"), "dc_delay");
  const std::size_t n = static_cast<std::size_t>(std::lround(d * 1000.0));
  int valid = 0, leading = 0, moving = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s[i].valid) {
      EXPECT_LT(s[i].t, d + 0.02);  // the first downlink packet arrives one delay (+ stream) late
      continue;
    }
    ++valid;
    ASSERT_EQ(s[i].ghost.p, s[i].sent.p) << s[i].t;
    ASSERT_EQ(s[i].ghost.q, s[i].sent.q) << s[i].t;
    // the ghost now is the remote reference one uplink delay later (the packet then held: sent
    // at most one stream period, 10 ms, before)
    if (i + n < s.size()) {
      double nearest = 1e9;
      for (std::size_t k = i + n; k <= std::min(s.size() - 1, i + n + 10); ++k)
        nearest = std::min(nearest, Distance(s[i].ghost, s[k].reference));
      EXPECT_EQ(nearest, 0.0) << s[i].t;
    }
    // the ghost leads: where it is ahead of the perceived hand (by > 2 cm: the hand moves), it
    // is nearer where the perceived hand will be one round trip later than where it is now
    const double lead = Distance(s[i].ghost, s[i].perceived);
    if (lead > 0.02 && i + 2 * n < s.size()) {
      ++moving;
      if (Distance(s[i].ghost, s[i + 2 * n].perceived) < 0.5 * lead) ++leading;
    }
  }
  EXPECT_GT(valid, 2500);
  EXPECT_GT(moving, 500);  // the hand moves on many ticks
  EXPECT_EQ(leading, moving);
}

// the policies that follow the operator's command (shared control, virtual fixtures) under
// delay: the ghost is the remote engine's reference one uplink delay later, which is not the raw
// command (the model's product of Gaussians, the fixture); autonomous control observes the remote
// arm, which the copy sees one downlink delay late, so it is not asserted here
TEST(PredictorTest, UnderDelayTheGhostIsTheReferenceTheRemoteWillHave) {
  for (const std::string mode : {"sc", "vfc"}) {
    SCOPED_TRACE(mode);
    const double d = 0.3;
    const std::vector<Sample> s =
        RunWithPredictor(Config("target_sc.yaml", d, d, mode), mode + "_delay");
    const std::size_t n = static_cast<std::size_t>(std::lround(d * 1000.0));
    double worst = 0, assistance = 0;
    int compared = 0;
    for (std::size_t i = 0; i + n + 10 < s.size(); ++i) {
      if (!s[i].valid) continue;
      // the remote side holds the packet sent at t from t + d on, until the next one (10 ms)
      double nearest = 1e9;
      for (std::size_t k = i + n; k <= i + n + 10; ++k)
        nearest = std::min(nearest, Distance(s[i].ghost, s[k].reference));
      worst = std::max(worst, nearest);
      assistance = std::max(assistance, Distance(s[i].ghost, s[i].sent));
      ++compared;
    }
    EXPECT_GT(compared, 2000);
    EXPECT_GT(assistance, 3e-3);  // millimetres: the model's doing, not rounding
    EXPECT_EQ(worst, 0.0) << "ghost vs the remote reference one delay later";
  }
}

}  // namespace
}  // namespace teleassist
