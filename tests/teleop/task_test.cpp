#include "teleassist/teleop/task.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "testing.hpp"

namespace teleassist::teleop {
namespace {

constexpr double kExact = 1e-12;
constexpr double kPi = 3.14159265358979323846;

// the stage's valve (scenes/workcell.xml): axis frame R_x(90°) at (0.59, −1.145, 0.26), handle site
// at radius 0.175 and 0.06 in front of the wheel: at angle θ it lies at
// (0.59 + 0.175 cos θ, −1.085, 0.26 − 0.175 sin θ)
TaskObjects StageValve(double theta) {
  TaskObjects objects;
  objects.valve_angle = theta;
  objects.X_valve.p = Eigen::Vector3d(0.59, -1.145, 0.26);
  objects.X_valve.q = core::Quat4(std::sqrt(0.5), std::sqrt(0.5), 0, 0);
  objects.X_handle.p =
      Eigen::Vector3d(0.59 + 0.175 * std::cos(theta), -1.085, 0.26 - 0.175 * std::sin(theta));
  return objects;
}

TEST(TaskTest, RotationAboutTheValveAxisFollowsTheStageGeometry) {
  const TaskObjects start = StageValve(kPi / 2);
  for (const double theta : {0.0, 0.3, kPi / 4, 2.0, kPi}) {
    const core::Pose X = RotateAboutValveAxis(start.X_valve, start.X_handle, theta - kPi / 2);
    EXPECT_TRUE(testing::CompareMatrices(X.p, StageValve(theta).X_handle.p, kExact)) << theta;
  }
  // the orientation turns with it, about −z of the axis frame = +y of the world
  const core::Pose X = RotateAboutValveAxis(start.X_valve, start.X_handle, 0.4);
  EXPECT_TRUE(testing::CompareMatrices(core::QuatToRotation(X.q),
                                       Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).matrix(),
                                       kExact));
}

TEST(TaskTest, AngleAboutTheValveAxisIsTheRotationsInverse) {
  const TaskObjects start = StageValve(kPi / 2);
  for (const double theta : {0.0, 0.3, kPi / 4, 2.0, 3.0}) {
    const TaskObjects there = StageValve(theta);
    // from the handle at 90° to the handle at θ: the rotation's own Δθ = θ − 90°
    EXPECT_NEAR(AngleAboutValveAxis(start.X_valve, start.X_handle.p, there.X_handle.p),
                theta - kPi / 2, kExact)
        << theta;
  }
  // off the wheel's plane and at another radius: only the direction in the plane counts
  const Eigen::Vector3d off = StageValve(1.0).X_handle.p + Eigen::Vector3d(0, 0.3, 0);
  const Eigen::Vector3d far =
      start.X_valve.p + 2.0 * (StageValve(2.0).X_handle.p - start.X_valve.p);
  EXPECT_NEAR(AngleAboutValveAxis(start.X_valve, off, far), 1.0, kExact);
  EXPECT_NEAR(AngleAboutValveAxis(start.X_valve, far, off), -1.0, kExact);
}

TEST(TaskTest, PerceptionMovesTheHandleAlongItsArcAndTheTarget) {
  TaskObjects truth = StageValve(1.0);
  truth.X_target.p = Eigen::Vector3d(0.7, -0.6, -0.1);
  PerceptionError error;
  EXPECT_FALSE(error.any());
  error.valve_angle_rad = kPi / 6;
  error.target_position = Eigen::Vector3d(0.05, 0, 0);
  error.target_rotation = Eigen::Vector3d(0, 0, 0.2);
  EXPECT_TRUE(error.any());
  const TaskObjects seen = Perceive(truth, error);
  EXPECT_DOUBLE_EQ(seen.valve_angle, 1.0 + kPi / 6);
  EXPECT_TRUE(
      testing::CompareMatrices(seen.X_handle.p, StageValve(1.0 + kPi / 6).X_handle.p, kExact));
  // a 30° error on a 0.175 m radius puts the handle a chord 2 r sin(15°) away
  EXPECT_NEAR((seen.X_handle.p - truth.X_handle.p).norm(), 2 * 0.175 * std::sin(kPi / 12), kExact);
  EXPECT_TRUE(testing::CompareMatrices(seen.X_target.p, Eigen::Vector3d(0.75, -0.6, -0.1), kExact));
  EXPECT_NEAR(std::abs(core::QuatLog(seen.X_target.q).z()), 0.2, kExact);
}

TEST(TaskTest, ValveFramesAreTheHandleAtTheInitialAndTheOpenAngle) {
  const TaskObjects now = StageValve(0.7);  // midway through a turn from 2.0 to 0
  const std::vector<core::Pose> frames = TaskFrames(TaskKind::kValve, now, 2.0, 0.0);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(testing::CompareMatrices(frames[0].p, StageValve(2.0).X_handle.p, kExact));
  EXPECT_TRUE(testing::CompareMatrices(frames[1].p, StageValve(0.0).X_handle.p, kExact));
  TaskObjects target;
  target.X_target.p = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(TaskFrames(TaskKind::kTarget, target, 0, 0).size(), 1u);
}

TEST(TaskTest, SuccessNeedsPositionAndToolAxisOrTheOpenAngle) {
  TaskObjects objects;
  objects.X_target.p = Eigen::Vector3d(0.7, -0.6, -0.1);
  objects.X_target.q = core::Quat4(0, 1, 0, 0);  // z down, as in the stage
  const SuccessCriteria criteria;
  core::Pose tip = objects.X_target;
  EXPECT_TRUE(TaskSucceeded(TaskKind::kTarget, tip, objects, criteria));
  tip.p.x() += 0.011;
  EXPECT_FALSE(TaskSucceeded(TaskKind::kTarget, tip, objects, criteria));
  tip.p.x() -= 0.002;
  EXPECT_TRUE(TaskSucceeded(TaskKind::kTarget, tip, objects, criteria));
  tip.q = core::QuatMultiply(core::QuatExp(Eigen::Vector3d(0.3, 0, 0)), objects.X_target.q);
  EXPECT_FALSE(TaskSucceeded(TaskKind::kTarget, tip, objects, criteria));  // 17° off the axis

  EXPECT_FALSE(TaskSucceeded(TaskKind::kValve, tip, StageValve(0.1), criteria));
  EXPECT_TRUE(TaskSucceeded(TaskKind::kValve, tip, StageValve(0.08), criteria));
  EXPECT_TRUE(TaskSucceeded(TaskKind::kValve, tip, StageValve(-0.2), criteria));  // past open
}

TEST(TaskTest, NamesRoundTrip) {
  for (const TaskKind kind : {TaskKind::kTarget, TaskKind::kValve}) {
    EXPECT_EQ(ParseTask(TaskName(kind)), kind);
  }
  EXPECT_FALSE(ParseTask("screw").has_value());
  for (int i = 0; i < kNumModes; ++i) {
    EXPECT_EQ(ParseMode(ModeName(static_cast<Mode>(i))), static_cast<Mode>(i));
  }
  EXPECT_EQ(ParseMode("autonomous"), Mode::kAutonomous);
  EXPECT_FALSE(ParseMode("manual").has_value());
}

}  // namespace
}  // namespace teleassist::teleop
