#include "teleassist/teleop/clutch_map.hpp"

#include <gtest/gtest.h>

#include <random>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::teleop {
namespace {

constexpr double kExact = 1e-12;  // a handful of rotations and quaternion conversions

core::Pose RandomPose(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  core::Pose X;
  X.p = Eigen::Vector3d(n(rng), n(rng), n(rng));
  X.q = core::QuatNormalized(core::Quat4(n(rng), n(rng), n(rng), n(rng)));
  return X;
}

// same rotation, whatever the quaternion sign
::testing::AssertionResult SamePose(const core::Pose& a, const core::Pose& b) {
  const ::testing::AssertionResult p = testing::CompareMatrices(a.p, b.p, kExact);
  if (!p) return p;
  return testing::CompareMatrices(core::QuatToRotation(a.q), core::QuatToRotation(b.q), kExact);
}

ClutchOptions OffsetOptions() {
  ClutchOptions options;
  options.offset.p = Eigen::Vector3d(0.1, -0.2, 0.05);
  options.offset.q = core::QuatExp(Eigen::Vector3d(0.1, 0.2, -0.3));
  options.tool = core::QuatExp(Eigen::Vector3d(0.0, 0.5, 0.1));
  return options;
}

TEST(ClutchMapTest, DefaultMirrorMovesTheRightHandForwardAndOutward) {
  const ClutchMap clutch;
  core::Pose left;
  left.p = Eigen::Vector3d(0.6, 0.8, 0.2);
  const core::Pose right = clutch.MasterToRemote(left);
  EXPECT_TRUE(testing::CompareMatrices(right.p, Eigen::Vector3d(0.6, -0.8, 0.2), kExact));
  // forward (+x) and outward (+y for the left hand) become forward and outward (−y) on the right
  Vector6d V = Vector6d::Zero();
  V.head<3>() = Eigen::Vector3d(0.1, 0.2, 0.0);
  EXPECT_TRUE(testing::CompareMatrices(clutch.MasterToRemoteTwist(V).head<3>(),
                                       Eigen::Vector3d(0.1, -0.2, 0.0), kExact));
}

TEST(ClutchMapTest, OrientationsStayProperRotationsAndMirror) {
  const ClutchMap clutch;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    const core::Pose X = RandomPose(rng);
    const Eigen::Matrix3d R = core::QuatToRotation(clutch.MasterToRemote(X).q);
    EXPECT_NEAR(R.determinant(), 1.0, kExact);
    const Eigen::Matrix3d S = Eigen::Vector3d(1, -1, 1).asDiagonal();
    EXPECT_TRUE(testing::CompareMatrices(R, S * core::QuatToRotation(X.q) * S, kExact));
  }
}

TEST(ClutchMapTest, RoundTripIsTheIdentityWithAndWithoutMirror) {
  std::mt19937_64 rng(11);
  for (const bool mirror : {true, false}) {
    ClutchOptions options = OffsetOptions();
    options.mirror = mirror;
    const ClutchMap clutch(options);
    for (int i = 0; i < 50; ++i) {
      const core::Pose X = RandomPose(rng);
      EXPECT_TRUE(SamePose(clutch.RemoteToMaster(clutch.MasterToRemote(X)), X));
      EXPECT_TRUE(SamePose(clutch.MasterToRemote(clutch.RemoteToMaster(X)), X));
      Vector6d V;
      V << X.p, X.q.tail<3>();
      EXPECT_TRUE(testing::CompareMatrices(
          clutch.RemoteToMasterTwist(clutch.MasterToRemoteTwist(V)), V, kExact));
    }
  }
}

// the twist map is the derivative of the pose map: finite differences along a moving hand
TEST(ClutchMapTest, TwistMapMatchesFiniteDifferencesOfThePoseMap) {
  constexpr double h = 1e-6;
  constexpr double kFd = 1e-8;  // central differences, O(h²) plus round-off 1e-16 / h
  for (const bool mirror : {true, false}) {
    ClutchOptions options = OffsetOptions();
    options.mirror = mirror;
    const ClutchMap clutch(options);
    const Eigen::Vector3d v(0.3, -0.1, 0.2), w(0.4, 0.7, -0.5);
    core::Pose X0;
    X0.p = Eigen::Vector3d(0.5, 0.4, 0.1);
    X0.q = core::QuatExp(Eigen::Vector3d(0.3, -0.2, 0.9));
    const auto at = [&](double t) {
      core::Pose X;
      X.p = X0.p + t * v;
      X.q = core::QuatMultiply(core::QuatExp(t * w), X0.q);  // world-frame ω
      return clutch.MasterToRemote(X);
    };
    const core::Pose plus = at(h), minus = at(-h);
    Vector6d V_master;
    V_master << v, w;
    const Vector6d V = clutch.MasterToRemoteTwist(V_master);
    EXPECT_TRUE(testing::CompareMatrices((plus.p - minus.p) / (2 * h), V.head<3>(), kFd));
    const Eigen::Vector3d omega =
        core::QuatLog(core::QuatMultiply(plus.q, core::QuatConjugate(minus.q))) / (2 * h);
    EXPECT_TRUE(testing::CompareMatrices(omega, V.tail<3>(), kFd));
  }
}

TEST(ClutchMapTest, ConfigSectionIsParsedAndCheckedWithItsPlace) {
  const core::ConfigNode root = core::ConfigNode::Parse(
      "clutch:\n  mirror: false\n  offset: {position: [0.1, 0, 0], orientation: [2, 0, 0, 0]}\n",
      "trial.yaml");
  const ClutchOptions options = ParseClutchOptions(root.Child("clutch"));
  EXPECT_FALSE(options.mirror);
  EXPECT_DOUBLE_EQ(options.offset.p.x(), 0.1);
  EXPECT_DOUBLE_EQ(options.offset.q(0), 1.0);  // normalised
  const core::ConfigNode bad =
      core::ConfigNode::Parse("clutch:\n  mirorr: true\n", "trial.yaml").Child("clutch");
  try {
    ParseClutchOptions(bad);
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "trial.yaml:2:3: unknown key 'clutch.mirorr' (expected one of: mirror, offset, tool)");
  }
  const core::ConfigNode zero =
      core::ConfigNode::Parse("clutch:\n  tool: [0, 0, 0, 0]\n", "trial.yaml").Child("clutch");
  EXPECT_THROW(ParseClutchOptions(zero), core::ConfigError);
}

}  // namespace
}  // namespace teleassist::teleop
