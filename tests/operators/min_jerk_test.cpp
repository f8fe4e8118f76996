#include "teleassist/operators/min_jerk.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "testing.hpp"

namespace teleassist::operators {
namespace {

using testing::CompareMatrices;

// rounding of the quintic and of Exp/Log on unit quaternions
constexpr double kExact = 1e-12;
// central differences with h = 1e-5 s on strokes of ~1 s: truncation ~h²·|d³x/dt³| ~ 1e-9
constexpr double kFiniteDifference = 1e-7;
constexpr double kH = 1e-5;

core::Pose MakePose(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation_vector) {
  core::Pose X;
  X.p = p;
  X.q = core::QuatExp(rotation_vector);
  return X;
}

// angle between two unit quaternions (sign-insensitive)
double QuatDistance(const core::Quat4& a, const core::Quat4& b) {
  return core::QuatLog(core::QuatMultiply(a, core::QuatConjugate(b))).norm();
}

// [v; ω] by central differences of a pose trajectory
template <class F>
teleop::Vector6d FiniteDifferenceTwist(const F& pose_at, double t) {
  const core::Pose a = pose_at(t - kH), b = pose_at(t + kH);
  teleop::Vector6d V;
  V.head<3>() = (b.p - a.p) / (2.0 * kH);
  V.tail<3>() = core::QuatLog(core::QuatMultiply(b.q, core::QuatConjugate(a.q))) / (2.0 * kH);
  return V;
}

TEST(MinJerkScalingTest, EndPointsAndBoundaryDerivatives) {
  const double t0 = 0.4, T = 1.3;
  const TimeScaling start = MinJerkScaling(t0, t0, T);
  EXPECT_EQ(start.s, 0.0);
  EXPECT_EQ(start.ds, 0.0);
  EXPECT_EQ(start.dds, 0.0);
  // just inside the end: s → 1, ṡ and s̈ → 0 (analytically ṡ ~ 30 ε²/T, s̈ ~ 60 ε/T²)
  const TimeScaling end = MinJerkScaling(t0 + T * (1.0 - 1e-9), t0, T);
  EXPECT_NEAR(end.s, 1.0, kExact);
  EXPECT_NEAR(end.ds, 0.0, 1e-15);
  EXPECT_NEAR(end.dds, 0.0, 1e-6);
  const TimeScaling after = MinJerkScaling(t0 + 2 * T, t0, T);
  EXPECT_EQ(after.s, 1.0);
  EXPECT_EQ(after.ds, 0.0);
  const TimeScaling before = MinJerkScaling(t0 - 1.0, t0, T);
  EXPECT_EQ(before.s, 0.0);
  // midpoint: s = 1/2, ṡ = 1.875/T (the peak), s̈ = 0
  const TimeScaling mid = MinJerkScaling(t0 + 0.5 * T, t0, T);
  EXPECT_NEAR(mid.s, 0.5, kExact);
  EXPECT_NEAR(mid.ds, 1.875 / T, kExact);
  EXPECT_NEAR(mid.dds, 0.0, kExact);
  // a zero duration is a step
  EXPECT_EQ(MinJerkScaling(t0, t0, 0.0).s, 1.0);
  EXPECT_EQ(MinJerkScaling(t0 - 1e-9, t0, 0.0).s, 0.0);
}

TEST(MinJerkScalingTest, DerivativesMatchFiniteDifferences) {
  const double t0 = 0.2, T = 0.9;
  for (double t = t0 + 0.05; t < t0 + T - 0.05; t += 0.0731) {
    const TimeScaling a = MinJerkScaling(t - kH, t0, T), b = MinJerkScaling(t + kH, t0, T);
    const TimeScaling c = MinJerkScaling(t, t0, T);
    EXPECT_NEAR(c.ds, (b.s - a.s) / (2 * kH), kFiniteDifference) << "t = " << t;
    EXPECT_NEAR(c.dds, (b.ds - a.ds) / (2 * kH), 1e-5) << "t = " << t;
  }
}

TEST(MinJerkStrokeTest, EndPointsPeakSpeedAndSlerp) {
  const core::Pose from = MakePose({0.1, -0.2, 0.3}, {0.2, -0.1, 0.4});
  const core::Pose to = MakePose({0.4, -0.6, 0.1}, {-0.5, 0.3, 1.1});
  const double t0 = 1.0, T = 1.6;
  MinJerkStroke stroke;
  stroke.Set(from, to, t0, T);
  EXPECT_TRUE(CompareMatrices(stroke.PoseAt(t0).p, from.p, kExact));
  EXPECT_NEAR(QuatDistance(stroke.PoseAt(t0).q, from.q), 0.0, kExact);
  EXPECT_TRUE(CompareMatrices(stroke.PoseAt(t0 + T).p, to.p, 0.0));
  EXPECT_NEAR(QuatDistance(stroke.PoseAt(t0 + T).q, to.q), 0.0, kExact);
  EXPECT_TRUE(CompareMatrices(stroke.PoseAt(t0 - 5).p, from.p, 0.0));
  // zero twist at both ends and outside
  for (const double t : {t0 - 1.0, t0, t0 + T, t0 + T + 1.0}) {
    EXPECT_TRUE(CompareMatrices(stroke.TwistAt(t), teleop::Vector6d::Zero(), kExact)) << t;
  }
  // zero acceleration at the ends: the twist's finite difference just inside them
  const teleop::Vector6d a0 = (stroke.TwistAt(t0 + kH) - stroke.TwistAt(t0)) / kH;
  const teleop::Vector6d a1 = (stroke.TwistAt(t0 + T) - stroke.TwistAt(t0 + T - kH)) / kH;
  EXPECT_TRUE(CompareMatrices(a0, teleop::Vector6d::Zero(), 1e-3));
  EXPECT_TRUE(CompareMatrices(a1, teleop::Vector6d::Zero(), 1e-3));
  // peak speed 1.875 d / T at T/2, and nowhere higher
  const double d = (to.p - from.p).norm();
  EXPECT_NEAR(stroke.TwistAt(t0 + 0.5 * T).head<3>().norm(), 1.875 * d / T, kExact);
  EXPECT_NEAR(stroke.distance(), d, kExact);
  for (double t = t0; t <= t0 + T; t += 0.01) {
    EXPECT_LE(stroke.TwistAt(t).head<3>().norm(), 1.875 * d / T + kExact);
  }
  // midway: half the distance and half the rotation, about the fixed axis
  const core::Pose mid = stroke.PoseAt(t0 + 0.5 * T);
  EXPECT_TRUE(CompareMatrices(mid.p, 0.5 * (from.p + to.p), kExact));
  const Eigen::Quaterniond qa = core::ToEigen(from.q), qb = core::ToEigen(to.q);
  EXPECT_NEAR(QuatDistance(mid.q, core::FromEigen(qa.slerp(0.5, qb))), 0.0, kExact);
  EXPECT_NEAR(QuatDistance(mid.q, from.q), 0.5 * stroke.angle(), kExact);
}

TEST(MinJerkStrokeTest, TwistMatchesFiniteDifferences) {
  const core::Pose from = MakePose({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  const core::Pose to = MakePose({0.2, 0.1, -0.3}, {0.9, -0.4, 0.2});
  MinJerkStroke stroke;
  stroke.Set(from, to, 0.0, 1.0);
  for (double t = 0.03; t < 1.0; t += 0.0917) {
    EXPECT_TRUE(CompareMatrices(
        stroke.TwistAt(t), FiniteDifferenceTwist([&](double s) { return stroke.PoseAt(s); }, t),
        kFiniteDifference))
        << "t = " << t;
  }
}

TEST(MinJerkStrokeTest, TakesTheShorterRotationWhenTheTargetQuaternionIsNegated) {
  const core::Pose from = MakePose({0, 0, 0}, {0.1, 0.2, 0.3});
  core::Pose to = MakePose({0, 0, 0}, {0.3, 0.2, 0.1});
  to.q = -to.q;  // same rotation, other hemisphere
  MinJerkStroke stroke;
  stroke.Set(from, to, 0.0, 1.0);
  EXPECT_LT(stroke.angle(), 0.3);
  EXPECT_NEAR(QuatDistance(stroke.PoseAt(1.0).q, to.q), 0.0, kExact);
}

TEST(MinJerkArcTest, RotatesRigidlyAboutTheLine) {
  const core::Pose from = MakePose({0.6, -1.0, 0.1}, {0.0, 0.7, 0.0});
  const Eigen::Vector3d c(0.59, -1.145, 0.26), axis(0.0, 2.0, 0.0);  // normalised inside
  const double angle = -1.3, T = 2.5;
  MinJerkArc arc;
  arc.Set(from, c, axis, angle, 0.5, T);
  const Eigen::AngleAxisd R(angle, Eigen::Vector3d::UnitY());
  const core::Pose end = arc.PoseAt(0.5 + T);
  EXPECT_TRUE(CompareMatrices(end.p, c + R * (from.p - c), kExact));
  EXPECT_NEAR(QuatDistance(end.q, core::FromEigen(Eigen::Quaterniond(R) * core::ToEigen(from.q))),
              0.0, kExact);
  // constant radius and constant position along the axis
  for (double t = 0.5; t <= 0.5 + T; t += 0.1) {
    const Eigen::Vector3d p = arc.PoseAt(t).p;
    EXPECT_NEAR((p - c).norm(), (from.p - c).norm(), kExact);
    EXPECT_NEAR(p.y(), from.p.y(), kExact);
  }
  for (double t = 0.55; t < 0.5 + T; t += 0.213) {
    teleop::Vector6d V;
    arc.Evaluate(t, nullptr, &V);
    EXPECT_TRUE(CompareMatrices(
        V, FiniteDifferenceTwist([&](double s) { return arc.PoseAt(s); }, t), kFiniteDifference))
        << "t = " << t;
  }
  // peak angular speed 1.875 |angle| / T at T/2
  teleop::Vector6d V;
  arc.Evaluate(0.5 + 0.5 * T, nullptr, &V);
  EXPECT_NEAR(V.tail<3>().norm(), 1.875 * std::abs(angle) / T, kExact);
}

}  // namespace
}  // namespace teleassist::operators
