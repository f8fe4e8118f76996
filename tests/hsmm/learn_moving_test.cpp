// Learning with a moving task frame (learn.hpp, demonstration.hpp): each sample is seen from the
// frames as they were at that sample (Eq. 1 with A_j, b_j per sample). Synthetic demonstrations in
// which the hand holds fixed offsets in a handle frame that turns during every demonstration; the
// frames' kinds (FrameInfos) and SelectFrames.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/relevance.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

using teleassist::testing::CompareMatrices;

constexpr int kSamples = 40;                      // per demonstration, 20 per offset
constexpr double kTurn = 1.2;                     // rad the handle turns during a demonstration
constexpr double kRegularization = 1e-4;          // LearnOptions::reg_absolute of these tests
const Eigen::Vector3d kHandleArm(0.1, 0.0, 0.0);  // handle origin from the valve axis

core::Quat4 AboutZ(double angle) {
  return core::Quat4(std::cos(angle / 2), 0.0, 0.0, std::sin(angle / 2));
}

/// The hand's pose in the handle frame: offset A for the first half, B for the second.
core::Pose HandInHandle(int n) {
  core::Pose X;
  if (n < kSamples / 2) {
    X.p = Eigen::Vector3d(0.02, 0.0, 0.05);
    X.q = core::Quat4(0.8, 0.6, 0.0, 0.0);
  } else {
    X.p = Eigen::Vector3d(0.0, 0.03, 0.10);
    X.q = core::Quat4(0.8, 0.0, 0.6, 0.0);
  }
  return X;
}

core::Pose Compose(const core::Pose& X_AB, const core::Pose& X_BC) {
  core::Pose X_AC;
  X_AC.p = X_AB.p + core::QuatToRotation(X_AB.q) * X_BC.p;
  X_AC.q = core::QuatMultiply(X_AB.q, X_BC.q);
  return X_AC;
}

/// Demonstration d: frame 1 a static base identical in every demo, frame 2 the handle, turning
/// about the valve's axis (placed and started differently in every demo) by kTurn, with its pose
/// at every sample; the hand at HandInHandle(n) in the handle frame of sample n. Noise-free.
Demonstration TurningDemo(int d) {
  Demonstration demo;
  demo.source = "turning_" + std::to_string(d + 1);
  demo.t.resize(kSamples);
  demo.pose.resize(kSamples, 7);
  Eigen::MatrixXd track(kSamples, 7);
  const Eigen::Vector3d axis(0.6 + 0.04 * d, -1.1 + 0.03 * (d % 2), 0.3);
  const double start = 0.25 * d;
  for (int n = 0; n < kSamples; ++n) {
    demo.t(n) = 0.1 * (n + 1);
    const double angle = start + kTurn * n / (kSamples - 1);
    core::Pose X_WH;
    X_WH.q = AboutZ(angle);
    X_WH.p = axis + core::QuatToRotation(X_WH.q) * kHandleArm;
    track.row(n) = X_WH.AsVector().transpose();
    demo.pose.row(n) = Compose(X_WH, HandInHandle(n)).AsVector().transpose();
  }
  core::Pose base;
  base.p = Eigen::Vector3d(0.6, -1.1, 0.0);
  base.q = AboutZ(0.4);
  demo.frames = {base, core::Pose::FromVector(track.row(0).transpose())};
  demo.frame_tracks = {Eigen::MatrixXd(), track};
  return demo;
}

std::vector<Demonstration> TurningDemos() {
  std::vector<Demonstration> demos;
  for (int d = 0; d < 4; ++d) demos.push_back(TurningDemo(d));
  return demos;
}

LearnOptions TwoStates() {
  LearnOptions options;
  options.num_states = 2;
  options.reg_absolute = kRegularization;
  options.frame_names = {"base", "handle"};
  return options;
}

// Eq. (1) per sample: seen from the handle as it was at each sample, the hand is at its offset
TEST(LearnMovingTest, LocalDataUsesTheFrameAtEachSample) {
  const std::vector<Demonstration> demos = TurningDemos();
  const std::vector<std::vector<Eigen::MatrixXd>> local = BuildLocalData(demos, LearnOptions());
  for (size_t d = 0; d < demos.size(); ++d) {
    for (int n = 0; n < kSamples; ++n) {
      const Eigen::VectorXd xi = local[d][1].col(n);
      EXPECT_TRUE(CompareMatrices(xi.segment<3>(7), HandInHandle(n).p, 1e-12))
          << "demo " << d << ", sample " << n;
      EXPECT_NEAR(std::abs(xi.segment<4>(10).dot(HandInHandle(n).q)), 1.0, 1e-12);
      // the input part stays the global pose
      EXPECT_TRUE(CompareMatrices(xi.head(3), demos[d].pose.row(n).head(3).transpose(), 1e-15));
    }
  }
}

TEST(LearnMovingTest, StateMeansInTheMovingFrameAreTheOffsets) {
  const std::vector<Demonstration> demos = TurningDemos();
  const TpHsmm m = LearnTpHsmm(demos, TwoStates());
  ASSERT_EQ(m.num_frames, 2);
  Eigen::Vector2d handle_spread, base_spread;
  for (int i = 0; i < 2; ++i) {
    const core::Pose offset = HandInHandle(i == 0 ? 0 : kSamples - 1);
    // noise-free data: the mean is exact up to round-off of the weighted sums (the regularisation
    // enters the covariance only); 1e-9 m leaves room for responsibilities of ~1e-10 elsewhere
    EXPECT_TRUE(CompareMatrices(m.mu[1][i].segment<3>(7), offset.p, 1e-9)) << "state " << i;
    EXPECT_NEAR(std::abs(m.mu[1][i].tail<4>().dot(offset.q)), 1.0, 1e-9) << "state " << i;
    // and the spread there is the regularisation floor: tr = 3 λ
    handle_spread(i) = m.sigma[1][i].block(7, 7, 3, 3).trace();
    EXPECT_NEAR(handle_spread(i), 3 * kRegularization, 1e-9);
    // in the base frame the hand went round with the valve: a spread of centimetres (≈ 1e-3 m²)
    base_spread(i) = m.sigma[0][i].block(7, 7, 3, 3).trace();
    EXPECT_GT(base_spread(i), 3 * handle_spread(i));
  }
  // so frame relevance puts the states on the handle: w = (1/v_h) / (1/v_h + 1/v_b) > 3/4
  const Eigen::MatrixXd w = FrameRelevance(m);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(w(i, 1), base_spread(i) / (base_spread(i) + handle_spread(i)), 1e-12);
    EXPECT_GT(w(i, 1), 0.75);
  }
  // the model file's frame kinds
  ASSERT_EQ(m.frames.size(), 2u);
  EXPECT_EQ(m.frames[0].name, "base");
  EXPECT_FALSE(m.frames[0].moving);
  EXPECT_FALSE(m.frames[0].varied);  // identical in every demo
  EXPECT_EQ(m.frames[1].name, "handle");
  EXPECT_TRUE(m.frames[1].moving);
  EXPECT_TRUE(m.frames[1].varied);
}

// The same data with the handle frozen at its first pose (a static frame, as the paper's): the
// hand's offset in it is smeared over the turn, centimetres away from the true one
TEST(LearnMovingTest, AStaticFrameAtTheFirstPoseDoesNotRecoverTheOffsets) {
  std::vector<Demonstration> demos = TurningDemos();
  for (Demonstration& d : demos) d.frame_tracks.clear();  // frames[1] is the first sample's pose
  const TpHsmm m = LearnTpHsmm(demos, TwoStates());
  EXPECT_FALSE(m.frames[1].moving);
  EXPECT_TRUE(m.frames[1].varied);  // the first pose still differs between demos
  for (int i = 0; i < 2; ++i) {
    const core::Pose offset = HandInHandle(i == 0 ? 0 : kSamples - 1);
    // |r + offset| ≈ 0.12 m turned by up to 0.6 rad within a half: means 3.5 and 9 cm off
    EXPECT_GT((m.mu[1][i].segment<3>(7) - offset.p).norm(), 0.02) << "state " << i;
  }
}

TEST(LearnMovingTest, FrameInfosVariedBeyondTheTolerance) {
  std::vector<Demonstration> demos = TurningDemos();
  LearnOptions options;  // unnamed frames
  std::vector<FrameInfo> info = FrameInfos(demos, options);
  ASSERT_EQ(info.size(), 2u);
  EXPECT_EQ(info[0].name, "");
  EXPECT_FALSE(info[0].varied);
  EXPECT_TRUE(info[1].moving);
  // kFrameVariedTolerance = 1e-6: a position 1e-7 away, or the same rotation as −q, is not a
  // variation; 1e-5 is, and so is a rotation by 0.01 rad (1 − cos(0.005) ≈ 1.25e-5)
  demos[2].frames[0].p.x() += 1e-7;
  demos[3].frames[0].q = -demos[3].frames[0].q;
  EXPECT_FALSE(FrameInfos(demos, options)[0].varied);
  demos[2].frames[0].p.x() += 1e-5;
  EXPECT_TRUE(FrameInfos(demos, options)[0].varied);
  demos[2].frames[0].p = demos[0].frames[0].p;
  // 1e-4 rad: 1 − cos(5e-5) ≈ 3e-10, not varied
  demos[1].frames[0].q = core::QuatMultiply(demos[0].frames[0].q, AboutZ(1e-4));
  EXPECT_FALSE(FrameInfos(demos, options)[0].varied);
  demos[1].frames[0].q = core::QuatMultiply(demos[0].frames[0].q, AboutZ(0.01));
  EXPECT_TRUE(FrameInfos(demos, options)[0].varied);
}

TEST(LearnMovingTest, SelectFramesKeepsTheGivenFramesInOrder) {
  std::vector<Demonstration> demos = TurningDemos();
  core::Pose open;
  open.p = Eigen::Vector3d(0.7, -1.0, 0.4);
  for (Demonstration& d : demos) {
    d.frames.push_back(open);
    d.frame_tracks.emplace_back();
  }
  const std::vector<Demonstration> picked = SelectFrames(demos, {1, 2});
  ASSERT_EQ(picked.size(), demos.size());
  for (size_t d = 0; d < demos.size(); ++d) {
    ASSERT_EQ(picked[d].frames.size(), 2u);
    EXPECT_TRUE(picked[d].moving(0));
    EXPECT_FALSE(picked[d].moving(1));
    EXPECT_TRUE(CompareMatrices(picked[d].frame_tracks[0], demos[d].frame_tracks[1], 0.0));
    EXPECT_EQ(picked[d].frames[0].p, demos[d].frames[1].p);
    EXPECT_EQ(picked[d].frames[1].p, open.p);
    EXPECT_TRUE(CompareMatrices(picked[d].pose, demos[d].pose, 0.0));  // the data untouched
  }
  const std::vector<Demonstration> swapped = SelectFrames(demos, {2, 0});
  EXPECT_FALSE(swapped[0].moving(0));
  EXPECT_FALSE(swapped[0].moving(1));
  EXPECT_EQ(swapped[0].frames[0].p, open.p);
  EXPECT_EQ(swapped[0].frames[1].p, demos[0].frames[0].p);
  // the handle alone learns, as a moving frame
  LearnOptions options = TwoStates();
  options.frame_names = {"handle"};
  const TpHsmm m = LearnTpHsmm(SelectFrames(demos, {1}), options);
  ASSERT_EQ(m.num_frames, 1);
  EXPECT_TRUE(m.frames[0].moving);
  EXPECT_TRUE(CompareMatrices(m.mu[0][0].segment<3>(7), HandInHandle(0).p, 1e-9));
  const auto expect_refused = [&](const std::vector<int>& keep, const std::string& message) {
    try {
      SelectFrames(demos, keep);
      ADD_FAILURE() << "no exception; expected: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_refused({0, 3}, "SelectFrames(): frame 3 of 3");
  expect_refused({-1}, "SelectFrames(): frame -1 of 3");
  expect_refused({1, 0, 1}, "SelectFrames(): frame 1 given twice");
}

TEST(LearnMovingTest, RefusesInconsistentMovingFrames) {
  const auto expect_refused = [](const std::vector<Demonstration>& demos,
                                 const std::string& message) {
    try {
      LearnTpHsmm(demos, TwoStates());
      ADD_FAILURE() << "no exception; expected: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  std::vector<Demonstration> demos = TurningDemos();
  demos[2].frame_tracks.clear();
  expect_refused(demos, "LearnTpHsmm(): turning_3: frame 2 is static, but moving in turning_1");
  demos = TurningDemos();
  demos[1].frame_tracks[1].conservativeResize(kSamples - 1, 7);
  expect_refused(demos,
                 "LearnTpHsmm(): turning_2: moving frame 2 needs a finite pose (x y z qw qx qy "
                 "qz) at each of the 40 samples");
  demos = TurningDemos();
  demos[0].frame_tracks[1](5, 2) = std::nan("");
  expect_refused(demos,
                 "LearnTpHsmm(): turning_1: moving frame 2 needs a finite pose (x y z qw qx qy "
                 "qz) at each of the 40 samples");
}

}  // namespace
}  // namespace teleassist::hsmm
