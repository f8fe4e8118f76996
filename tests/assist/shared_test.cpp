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
#include "teleassist/hsmm/gmr.hpp"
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

// By default (valve_grasp off) a closed gripper at the handle is no hold: the reference is GMR on
// the command (Eq. 4–9, the input's responsibilities while the filter has not started), bit for
// bit what hsmm::Gmr gives on the same adapted model, with its covariance.
TEST(SharedValve, ByDefaultThePapersReference) {
  HeldValve v;
  auto plain = test::MakePolicy("sc", v.context);
  PolicyOutput out;
  v.CommandAt(0.0);
  ASSERT_EQ(plain->Step(v.in, &out), core::Status::kOk);
  hsmm::GmrOptions g;
  g.compute_jacobian = true;
  g.weighting = v.context.frame_weighting;
  g.responsibility = hsmm::GmrOptions::Responsibility::kInput;
  hsmm::Gmr gmr(*v.task.adapted, g);
  hsmm::GmrResult r = gmr.MakeResult();
  Vector7d x;
  x << v.in.command.X.p, v.in.command.X.q;
  ASSERT_EQ(gmr.Step(x, &r), core::Status::kOk);
  EXPECT_EQ(out.mu, r.mean);
  EXPECT_EQ(out.Sigma, Matrix7d(r.covariance));
  EXPECT_GT((out.mu.head<3>() - v.arm.X_WE.p).norm(), 1e-6);  // not the hand's pose
}

// The reference twist at a site offset (the model learned on another site than the tracked one):
// V_ff is the twist of the tracked-site reference pose as the command moves, checked against
// central finite differences of the reference along a command moving with twist V = [v; ω].
// (Before the site mapping of policy_support.hpp, shared control fed the tracked site's twist to
// the model's Jacobian and returned the model site's twist: off by ω × lever, here ~1e-2 m/s.)
TEST(SharedControl, FeedForwardIsTheReferencesTwistAtANonIdentitySiteOffset) {
  std::mt19937 rng(5);
  TaskModel task;
  task.kind = teleop::TaskKind::kTarget;
  task.model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(3, 2, 7, rng, 0.5));
  task.adapted = std::make_unique<hsmm::AdaptedModel>(*task.model);
  task.site_offset.p = Eigen::Vector3d(0.02, -0.03, 0.12);
  task.site_offset.q = core::Quat4(0.9, 0.2, -0.3, 0.1).normalized();
  PolicyContext context;
  context.tasks = {&task};
  auto sc = test::MakePolicy("sc", context);
  ASSERT_NE(sc, nullptr);
  const Eigen::Vector3d v(0.08, -0.05, 0.1), w(0.3, -0.4, 0.5);
  core::Pose X0;
  X0.p = task.model->mu[0][1].head<3>();
  X0.q = task.model->mu[0][1].segment<4>(3).normalized();
  const auto command = [&](double t) {
    PolicyInput in;
    in.task = &task;
    in.command.valid = true;
    in.command.X.p = X0.p + t * v;
    in.command.X.q = core::QuatMultiply(
        core::FromEigen(Eigen::Quaterniond(Eigen::AngleAxisd(t * w.norm(), w.normalized()))), X0.q);
    in.command.V << v, w;
    return in;
  };
  const auto reference = [&](double t) {
    PolicyOutput out;
    EXPECT_EQ(sc->Step(command(t), &out), core::Status::kOk);
    return out;
  };
  const double h = 1e-5;
  const PolicyOutput now = reference(0.0), ahead = reference(h), behind = reference(-h);
  const Eigen::Vector3d p_dot = (ahead.mu.head<3>() - behind.mu.head<3>()) / (2 * h);
  core::Quat4 qa = ahead.mu.tail<4>(), qb = behind.mu.tail<4>();
  const core::Quat4 q = now.mu.tail<4>();
  qa /= qa.norm();
  qb /= qb.norm();
  const core::Quat4 q_dot = (qa - qb) / (2 * h);
  const Eigen::Vector3d omega =
      2.0 * core::QuatMultiply(q_dot, core::QuatConjugate(q / q.norm())).tail<3>();
  EXPECT_LT((now.V_ff.head<3>() - p_dot).norm(), 1e-6)
      << now.V_ff.head<3>().transpose() << " vs " << p_dot.transpose();
  EXPECT_LT((now.V_ff.tail<3>() - omega).norm(), 1e-6)
      << now.V_ff.tail<3>().transpose() << " vs " << omega.transpose();
  // the test can tell: the lever term is far above its tolerance here
  EXPECT_GT(w.cross(core::QuatToRotation(X0.q) * task.site_offset.p).norm(), 1e-2);
}

}  // namespace
}  // namespace teleassist::assist
