// Shared control on the valve while the hand holds the handle: the reference is the hand rotated
// about the sensed valve axis by the command's turn since the hold began, within ±turn_lead_deg,
// with direct control's covariance (src/assist/policies/shared.cpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "../hsmm/random_model.hpp"
#include "policy_test_util.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::assist {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct HeldValve {
  TaskModel task;
  PolicyContext context;
  teleop::TaskObjects objects;
  core::ArmState arm;
  PolicyInput in;
  HeldValve() {
    std::mt19937 rng(7);
    task.kind = teleop::TaskKind::kValve;
    task.model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(4, 2, 7, rng));
    task.adapted = std::make_unique<hsmm::AdaptedModel>(*task.model);
    context.tasks = {&task};
    context.direct_covariance = Matrix7d::Identity() * 1e-4;
    // valve axis frame at (0.6, -1.1, 0.1), its z along world y (the hinge turns about −z)
    objects.X_valve.p = Eigen::Vector3d(0.6, -1.1, 0.1);
    objects.X_valve.q = core::FromEigen(
        Eigen::Quaterniond(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX())));
    core::Pose handle;
    handle.p = objects.X_valve.p + Eigen::Vector3d(0.1, 0.0, 0.0);
    objects.X_handle = handle;
    arm.X_WE = handle;  // the hand on the handle
    in.task = &task;
    in.objects = &objects;
    in.arm = &arm;
    in.command.valid = true;
    in.command.gripper_closed = true;
  }
  // the command at the hand rotated by `angle` about the valve axis
  void CommandAt(double angle) {
    in.command.X = teleop::RotateAboutValveAxis(objects.X_valve, arm.X_WE, angle);
  }
  // the signed angle of the reference from the hand about the valve axis
  double ReferenceAngle(const PolicyOutput& out) const {
    const Eigen::Vector3d axis = -(core::QuatToRotation(objects.X_valve.q).col(2));
    const Eigen::Vector3d u = arm.X_WE.p - objects.X_valve.p;
    const Eigen::Vector3d v = out.mu.head<3>() - objects.X_valve.p;
    return std::atan2(axis.dot(u.cross(v)), u.dot(v));
  }
};

TEST(SharedValve, HeldHandFollowsTheCommandsTurnSinceTheHoldWithinTheLead) {
  HeldValve v;
  auto sc = test::MakePolicy("sc", v.context, "{valve_grasp: true}");
  ASSERT_NE(sc, nullptr);
  PolicyOutput out;
  // the hold starts with the command 30° behind the hand (a misperceived valve): no turn
  v.CommandAt(30.0 * kDeg);
  ASSERT_EQ(sc->Step(v.in, &out), core::Status::kOk);
  EXPECT_NEAR(v.ReferenceAngle(out), 0.0, 1e-12);
  EXPECT_TRUE(out.Sigma.isApprox(v.context.direct_covariance));
  // the operator turns 4° on: the reference leads the hand by 4°, on the arc (radius kept)
  v.CommandAt(26.0 * kDeg);
  ASSERT_EQ(sc->Step(v.in, &out), core::Status::kOk);
  EXPECT_NEAR(v.ReferenceAngle(out), -4.0 * kDeg, 1e-9);
  EXPECT_NEAR((out.mu.head<3>() - v.objects.X_valve.p).norm(), 0.1, 1e-12);
  // 25° on: clamped to the 10° lead
  v.CommandAt(5.0 * kDeg);
  ASSERT_EQ(sc->Step(v.in, &out), core::Status::kOk);
  EXPECT_NEAR(v.ReferenceAngle(out), -10.0 * kDeg, 1e-9);
  // the gripper opens: no hold, the GMR's reference again (not on the hand's arc)
  v.in.command.gripper_closed = false;
  ASSERT_EQ(sc->Step(v.in, &out), core::Status::kOk);
  EXPECT_GT((out.mu.head<3>() - v.arm.X_WE.p).norm(), 1e-6);
}

TEST(SharedValve, ByDefaultThePapersReference) {
  HeldValve v;
  auto plain = test::MakePolicy("sc", v.context);
  PolicyOutput out;
  v.CommandAt(0.0);
  ASSERT_EQ(plain->Step(v.in, &out), core::Status::kOk);
  EXPECT_GT((out.mu.head<3>() - v.arm.X_WE.p).norm(), 1e-6);  // GMR on the command, not the hold
}

}  // namespace
}  // namespace teleassist::assist
