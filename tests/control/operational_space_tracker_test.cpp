#include "teleassist/control/operational_space_tracker.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic_arm.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

using ::testing::HasSubstr;

// J M⁻¹(τ − bias) + J̇q̇ = a_cmd holds to round-off times cond(M)·cond(JM⁻¹Jᵀ) (~1e4 here)
constexpr double kResidualTol = 1e-9;

OperationalSpaceOptions NoPosture() {
  OperationalSpaceOptions options;
  options.posture_frequency = 0.0;
  options.limit_stiffness = 0.0;
  return options;
}

Vector6d TaskAcceleration(const core::ArmState& arm, const Eigen::VectorXd& tau) {
  const Eigen::VectorXd qdd = arm.M.ldlt().solve(tau - arm.bias);
  return arm.J * qdd + arm.Jdot_qd;
}

TEST(OperationalSpaceTrackerTest, ProducesTheDesiredTaskAcceleration) {
  std::mt19937 rng(59);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  for (int trial = 0; trial < 20; ++trial) {
    const core::ArmState arm = synthetic::RandomArm(rng);
    tracker.Reset(synthetic::WideLimits(), arm.q, NoPosture(), &out);
    TrackerInput in;
    in.arm = &arm;
    in.a_d = synthetic::RandomMatrix(6, 1, rng);
    ASSERT_EQ(tracker.Step(in, &out), core::Status::kOk);
    EXPECT_TRUE(testing::CompareMatrices(TaskAcceleration(arm, out.tau), in.a_d, kResidualTol));
    EXPECT_EQ(out.saturated_joints, 0);
    EXPECT_GT(out.min_task_eigenvalue, tracker.options().sigma_min);  // far from singular
  }
}

TEST(OperationalSpaceTrackerTest, ReferenceFeedbackAddsToTheCommand) {
  std::mt19937 rng(61);
  const core::ArmState arm = synthetic::RandomArm(rng);
  OperationalSpaceOptions options = NoPosture();
  options.kp = Vector6d::Constant(100.0);
  options.kd = Vector6d::Constant(20.0);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  tracker.Reset(synthetic::WideLimits(), arm.q, options, &out);
  TrackerInput in;
  in.arm = &arm;
  in.X_ref = arm.X_WE;
  in.X_ref.p += Eigen::Vector3d(0.01, 0.0, -0.02);
  in.V_ref = synthetic::RandomMatrix(6, 1, rng);
  ASSERT_EQ(tracker.Step(in, &out), core::Status::kOk);
  const Vector6d expected = 100.0 * PoseError(in.X_ref, arm.X_WE) + 20.0 * (in.V_ref - arm.V_WE);
  EXPECT_TRUE(testing::CompareMatrices(out.a_cmd, expected, 1e-12));
  EXPECT_TRUE(testing::CompareMatrices(TaskAcceleration(arm, out.tau), expected, 1e-8));
}

TEST(OperationalSpaceTrackerTest, NullSpaceTermsCauseNoTaskAcceleration) {
  std::mt19937 rng(67);
  core::ArmState arm = synthetic::RandomArm(rng);
  const core::ArmLimits limits = synthetic::WideLimits();
  arm.q(2) = limits.q_max(2) - 0.05;  // inside the repulsion margin
  arm.q(4) = limits.q_min(4) + 0.01;
  Eigen::VectorXd q_rest = arm.q + synthetic::RandomMatrix(7, 1, rng);
  OperationalSpaceTracker with, without;
  TrackerOutput out_with, out_without;
  OperationalSpaceOptions options;
  options.posture_frequency = 5.0;
  options.limit_stiffness = 50.0;
  with.Reset(limits, q_rest, options, &out_with);
  without.Reset(limits, q_rest, NoPosture(), &out_without);
  TrackerInput in;
  in.arm = &arm;
  in.a_d = synthetic::RandomMatrix(6, 1, rng);
  ASSERT_EQ(with.Step(in, &out_with), core::Status::kOk);
  ASSERT_EQ(without.Step(in, &out_without), core::Status::kOk);
  const Eigen::VectorXd dtau = out_with.tau - out_without.tau;
  ASSERT_GT(dtau.norm(), 1.0);  // the posture and limit terms are really there
  const Vector6d task_acc = arm.J * arm.M.ldlt().solve(dtau);
  EXPECT_LT(task_acc.norm(), kResidualTol * dtau.norm());
  // and they do move the joints (toward the rest posture): Δτ·M⁻¹ is not zero
  EXPECT_GT((arm.M.ldlt().solve(dtau)).norm(), 1e-3);
}

TEST(OperationalSpaceTrackerTest, APerTickPostureReplacesTheResetOneInTheNullSpaceOnly) {
  std::mt19937 rng(71);
  const core::ArmState arm = synthetic::RandomArm(rng);
  const core::ArmLimits limits = synthetic::WideLimits();
  const Eigen::VectorXd q_a = arm.q + synthetic::RandomMatrix(7, 1, rng);
  const Eigen::VectorXd q_b = arm.q + synthetic::RandomMatrix(7, 1, rng);
  OperationalSpaceOptions options;
  options.posture_frequency = 5.0;
  OperationalSpaceTracker reset_a, reset_b;
  TrackerOutput out_a, out_b;
  reset_a.Reset(limits, q_a, options, &out_a);
  reset_b.Reset(limits, q_b, options, &out_b);
  TrackerOutput out_given = out_a;  // sized by Reset
  TrackerInput in;
  in.arm = &arm;
  in.a_d = synthetic::RandomMatrix(6, 1, rng);
  ASSERT_EQ(reset_b.Step(in, &out_b), core::Status::kOk);
  // the tracker reset to q_a, given q_b for this tick, is the tracker reset to q_b, bit for bit
  in.q_posture = &q_b;
  ASSERT_EQ(reset_a.Step(in, &out_given), core::Status::kOk);
  EXPECT_EQ(out_given.tau, out_b.tau);
  // and without it, q_a again: the two differ by null-space torque only
  in.q_posture = nullptr;
  ASSERT_EQ(reset_a.Step(in, &out_a), core::Status::kOk);
  const Eigen::VectorXd dtau = out_a.tau - out_b.tau;
  ASSERT_GT(dtau.norm(), 1.0);
  EXPECT_LT((arm.J * arm.M.ldlt().solve(dtau)).norm(), kResidualTol * dtau.norm());
  // a posture of the wrong size or not finite is refused, torques zeroed
  const Eigen::VectorXd short_posture = Eigen::VectorXd::Zero(6);
  in.q_posture = &short_posture;
  EXPECT_EQ(reset_a.Step(in, &out_a), core::Status::kSizeMismatch);
  EXPECT_TRUE(out_a.tau.isZero());
  Eigen::VectorXd nan_posture = q_b;
  nan_posture(3) = std::nan("");
  in.q_posture = &nan_posture;
  EXPECT_EQ(reset_a.Step(in, &out_a), core::Status::kNotFinite);
  EXPECT_TRUE(out_a.tau.isZero());
}

TEST(OperationalSpaceTrackerTest, SaturationIsClampedAndCounted) {
  std::mt19937 rng(71);
  const core::ArmState arm = synthetic::RandomArm(rng);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  const double limit = 5.0;
  tracker.Reset(synthetic::WideLimits(7, 1e6), arm.q, NoPosture(), &out);
  TrackerInput in;
  in.arm = &arm;
  in.a_d = 5.0 * synthetic::RandomMatrix(6, 1, rng);
  ASSERT_EQ(tracker.Step(in, &out), core::Status::kOk);
  const Eigen::VectorXd unclamped = out.tau;
  const int expected = static_cast<int>((unclamped.array().abs() > limit).count());
  ASSERT_GT(expected, 0);
  ASSERT_LT(expected, 7);
  tracker.Reset(synthetic::WideLimits(7, limit), arm.q, NoPosture(), &out);
  for (int tick = 1; tick <= 3; ++tick) {
    EXPECT_EQ(tracker.Step(in, &out), core::Status::kSaturated);
    EXPECT_EQ(out.saturated_joints, expected);
    EXPECT_EQ(out.saturated_ticks, tick);
  }
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(out.tau(i)), limit);
    if (std::abs(unclamped(i)) <= limit) {
      EXPECT_DOUBLE_EQ(out.tau(i), unclamped(i));
    }
  }
}

// The speed brake: joints above speed_limit_fraction·q̇_max get −M_ii·gain·excess against their
// motion, the others nothing; off by default.
TEST(OperationalSpaceTrackerTest, JointsAboveTheSpeedLimitAreBrakedInProportionToTheExcess) {
  std::mt19937 rng(79);
  core::ArmState arm = synthetic::RandomArm(rng);
  arm.qd << 1.5, -0.2, -1.8, 0.9, 0.0, 2.6, -1.01;  // WideLimits: q̇_max = 2, the cap at 0.5: 1
  OperationalSpaceTracker tracker;
  TrackerOutput free_out, braked_out;
  TrackerInput in;
  in.arm = &arm;
  in.a_d = synthetic::RandomMatrix(6, 1, rng);
  tracker.Reset(synthetic::WideLimits(), arm.q, NoPosture(), &free_out);
  ASSERT_EQ(tracker.Step(in, &free_out), core::Status::kOk);
  EXPECT_EQ(free_out.speed_limited_joints, 0);
  OperationalSpaceOptions options = NoPosture();
  options.speed_limit_fraction = 0.5;
  options.speed_limit_gain = 40.0;
  tracker.Reset(synthetic::WideLimits(), arm.q, options, &braked_out);
  ASSERT_EQ(tracker.Step(in, &braked_out), core::Status::kOk);
  EXPECT_EQ(braked_out.speed_limited_joints, 4);
  for (int i = 0; i < 7; ++i) {
    const double excess = std::max(0.0, std::abs(arm.qd(i)) - 1.0);
    const double brake =
        excess > 0.0 ? -std::copysign(arm.M(i, i) * 40.0 * excess, arm.qd(i)) : 0.0;
    EXPECT_NEAR(braked_out.tau(i) - free_out.tau(i), brake, 1e-9) << "joint " << i;
  }
  // a negative fraction, or a brake without speed limits, is refused at Reset
  options.speed_limit_fraction = -0.1;
  EXPECT_THROW(tracker.Reset(synthetic::WideLimits(), arm.q, options, &braked_out),
               std::invalid_argument);
  options.speed_limit_fraction = 0.9;
  core::ArmLimits no_speeds = synthetic::WideLimits();
  no_speeds.qd_max.resize(0);
  EXPECT_THROW(tracker.Reset(no_speeds, arm.q, options, &braked_out), std::invalid_argument);
}

TEST(OperationalSpaceTrackerTest, SingularJacobianStaysBounded) {
  std::mt19937 rng(73);
  core::ArmState arm = synthetic::RandomArm(rng);
  arm.J.row(5) = arm.J.row(4);  // rank 5: one task direction cannot be accelerated
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  tracker.Reset(synthetic::WideLimits(), arm.q, NoPosture(), &out);
  TrackerInput in;
  in.arm = &arm;
  in.a_d << 0.1, 0.2, -0.1, 0.3, 0.0, 1.0;  // asks for the impossible direction too
  ASSERT_EQ(tracker.Step(in, &out), core::Status::kOk);
  EXPECT_LT(out.min_task_eigenvalue, 1e-12);
  EXPECT_TRUE(out.tau.allFinite());
  // Λ is bounded by 1/(2λ) in the damped direction
  const double lambda_max =
      Eigen::SelfAdjointEigenSolver<Matrix6d>(tracker.Lambda()).eigenvalues().maxCoeff();
  EXPECT_LE(lambda_max, 0.5 / tracker.options().damping * (1.0 + 1e-9));
}

TEST(OperationalSpaceTrackerTest, BadInputsGiveAStatusAndBadResetThrows) {
  std::mt19937 rng(79);
  core::ArmState arm = synthetic::RandomArm(rng);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  TrackerInput in;
  in.arm = &arm;
  EXPECT_EQ(tracker.Step(in, &out), core::Status::kNotReset);
  tracker.Reset(synthetic::WideLimits(), arm.q, {}, &out);
  in.arm = nullptr;
  EXPECT_EQ(tracker.Step(in, &out), core::Status::kSizeMismatch);
  core::ArmState small = synthetic::RandomArm(rng, 6);
  in.arm = &small;
  EXPECT_EQ(tracker.Step(in, &out), core::Status::kSizeMismatch);
  EXPECT_TRUE(out.tau.isZero(0.0));
  in.arm = &arm;
  arm.M(0, 0) = -5.0;
  EXPECT_EQ(tracker.Step(in, &out), core::Status::kNotPositiveDefinite);
  arm.M(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(tracker.Step(in, &out), core::Status::kNotFinite);
  EXPECT_EQ(core::StatusName(core::Status::kNotFinite), "not finite");

  core::ArmLimits limits = synthetic::WideLimits();
  limits.tau_max(3) = 0.0;
  try {
    tracker.Reset(limits, arm.q);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("OperationalSpaceTracker::Reset(): limits.tau_max(3) must be "
                                    "positive and finite, got 0"));
  }
  try {
    tracker.Reset(synthetic::WideLimits(), Eigen::VectorXd::Zero(6));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("q_rest is 6x1, expected 7x1"));
  }
}

}  // namespace
}  // namespace teleassist::control
