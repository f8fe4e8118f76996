// Every Step() (and the LQT's re-plan) runs without touching the heap. Heap allocations are counted
// by tests/testing/malloc_counter.hpp (malloc & co. replaced in this executable).

#include <gtest/gtest.h>

#include <cstddef>
#include <random>

#include "malloc_counter.hpp"
#include "synthetic_arm.hpp"
#include "teleassist/control/double_integrator_lqr.hpp"
#include "teleassist/control/finite_horizon_lqt.hpp"
#include "teleassist/control/impedance_drive.hpp"
#include "teleassist/control/operational_space_tracker.hpp"
#include "teleassist/control/pose_regulator.hpp"
#include "teleassist/control/receding_horizon_tracker.hpp"

namespace teleassist::control {
namespace {

using ::teleassist::testing::CountAllocations;

TEST(NoAllocTest, OperationalSpaceTrackerStep) {
  std::mt19937 rng(101);
  const core::ArmState arm = synthetic::RandomArm(rng);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  OperationalSpaceOptions options;
  options.kp.setConstant(10.0);
  options.kd.setConstant(2.0);
  tracker.Reset(synthetic::WideLimits(7, 3.0), arm.q + Eigen::VectorXd::Constant(7, 0.1), options,
                &out);
  TrackerInput in;
  in.arm = &arm;
  in.a_d = synthetic::RandomMatrix(6, 1, rng);
  in.X_ref = arm.X_WE;
  core::Status status = core::Status::kOk;
  EXPECT_EQ(CountAllocations([&] {
              for (int i = 0; i < 10; ++i) status = tracker.Step(in, &out);
            }),
            0);
  EXPECT_TRUE(core::IsUsable(status));
  // with a per-tick posture target (a recorded path's)
  const Eigen::VectorXd posture = arm.q - Eigen::VectorXd::Constant(7, 0.2);
  in.q_posture = &posture;
  EXPECT_EQ(CountAllocations([&] {
              for (int i = 0; i < 10; ++i) status = tracker.Step(in, &out);
            }),
            0);
  EXPECT_TRUE(core::IsUsable(status));
}

TEST(NoAllocTest, ImpedanceDriveStep) {
  std::mt19937 rng(103);
  const core::ArmState arm = synthetic::RandomArm(rng);
  ImpedanceDrive drive;
  ImpedanceOutput out;
  drive.Reset(synthetic::WideLimits(), {}, &out);
  ImpedanceInput in;
  in.arm = &arm;
  in.X_hand.p = arm.X_WE.p + Eigen::Vector3d(0.1, 0.0, 0.0);
  core::Status status = core::Status::kOk;
  EXPECT_EQ(CountAllocations([&] { status = drive.Step(in, &out); }), 0);
  EXPECT_EQ(status, core::Status::kOk);
}

TEST(NoAllocTest, PoseRegulatorAndDoubleIntegratorLqr) {
  PoseRegulator reg(0.01, 1e-3);
  PoseRegulatorInput in;
  in.Sigma = 1e-3 * Eigen::Matrix<double, 7, 7>::Identity();
  in.X_WE.p = Eigen::Vector3d(0.1, 0.0, 0.0);
  PoseRegulatorOutput out;
  core::Status status = core::Status::kOk;
  EXPECT_EQ(CountAllocations([&] { status = reg.Step(in, &out); }), 0);
  EXPECT_EQ(status, core::Status::kOk);
  DoubleIntegratorLqr lqr(6, 0.001, 1.0);
  const Eigen::MatrixXd W = 100.0 * Eigen::MatrixXd::Identity(6, 6);
  EXPECT_EQ(CountAllocations([&] { status = lqr.Update(W); }), 0);
  EXPECT_EQ(status, core::Status::kOk);
}

TEST(NoAllocTest, FiniteHorizonLqtReplan) {
  const int n = 6, T = 50;
  FiniteHorizonLqt lqt(T, n, 0.01, 1e-2);
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(n, 0.2);
  const Eigen::MatrixXd Sigma = 1e-3 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
  Eigen::VectorXd u(n);
  EXPECT_EQ(CountAllocations([&] {
              for (int t = 0; t < T; ++t) lqt.SetReference(t, mu, Sigma);
              lqt.Solve();
              lqt.Control(0, x, u);
            }),
            0);
  EXPECT_GT(u.norm(), 0.0);
}

TEST(NoAllocTest, RecedingHorizonTrackerPlansAndTicks) {
  RecedingHorizonOptions options;  // 1 kHz, 0.3 s window, re-solve every 10 ticks
  options.max_plan_steps = 32;
  RecedingHorizonTracker tracker(options);
  // a plan as the HSMM gives it (T × 7 means, 7×7 covariances), and a 6-D one, built beforehand
  const int T = 20;
  Eigen::MatrixXd means(T, 7), tangent(T, 6);
  std::vector<Eigen::MatrixXd> covs(T, 1e-4 * Eigen::MatrixXd::Identity(7, 7));
  std::vector<Eigen::MatrixXd> covs6(T, 1e-4 * Eigen::MatrixXd::Identity(6, 6));
  for (int t = 0; t < T; ++t) {
    means.row(t) << 0.5 + 0.01 * t, 0.1, 0.8, 1.0, 0.0, 0.0, 0.0;
    tangent.row(t) << 0.5 + 0.01 * t, 0.1, 0.8, 0.0, 0.0, 0.01 * t;
  }
  RecedingHorizonInput in;
  in.X_WE.p = Eigen::Vector3d(0.5, 0.1, 0.8);
  RecedingHorizonOutput out;
  core::Status plan = core::Status::kNotReset, tick = core::Status::kNotReset;
  EXPECT_EQ(CountAllocations([&] {
              plan = tracker.SetPlan(0.0, means, covs);
              for (int k = 0; k < 50; ++k) {
                in.time = k * 1e-3;
                tick = tracker.Step(in, &out);
              }
              plan = tracker.SetPlan(0.05, tangent, covs6);
              for (int k = 50; k < 100; ++k) {
                in.time = k * 1e-3;
                tick = tracker.Step(in, &out);
              }
            }),
            0);
  EXPECT_EQ(plan, core::Status::kOk);
  EXPECT_EQ(tick, core::Status::kOk);
  EXPECT_EQ(out.solves, 10);  // a solve on each plan and every 10 ticks
}

}  // namespace
}  // namespace teleassist::control
