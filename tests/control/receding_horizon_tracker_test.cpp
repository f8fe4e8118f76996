#include "teleassist/control/receding_horizon_tracker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "testing.hpp"

namespace teleassist::control {
namespace {

using core::Status;

// Products of gains (~1e3..1e5) with states (~1) at an exact fixed point: round-off only.
constexpr double kFixedPointTol = 1e-8;
// The same quantities computed along two exact paths (7-D and 6-D plan, wrapper and hand-built
// LQT): round-off of the chart maps and of the 6×6 Cholesky inverses, amplified by gains ~1e5.
constexpr double kSamePathTol = 1e-7;

core::Quat4 UnitQuat(double angle, const Eigen::Vector3d& axis) {
  return core::FromEigen(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
}

Matrix7d PoseCovariance(double sigma_p, double sigma_q) {
  Matrix7d S = Matrix7d::Zero();
  S.diagonal() << Eigen::Vector3d::Constant(sigma_p * sigma_p),
      Eigen::Vector4d::Constant(sigma_q * sigma_q);
  return S;
}

Vector7d PoseVector(const Eigen::Vector3d& p, const core::Quat4& q) {
  Vector7d v;
  v << p, q;
  return v;
}

// Exact rigid-body motion over dt under constant world-frame accelerations [a; α].
void Integrate(const Vector6d& acc, double dt, core::Pose* X, Vector6d* V) {
  X->p += V->head<3>() * dt + 0.5 * acc.head<3>() * dt * dt;
  X->q = core::QuatMultiply(core::QuatExp(V->tail<3>() * dt + 0.5 * acc.tail<3>() * dt * dt), X->q);
  X->q.normalize();
  *V += acc * dt;
}

RecedingHorizonOptions Options1kHz() {
  RecedingHorizonOptions o;
  o.model_dt = 0.1;
  o.control_dt = 1e-3;
  o.horizon = 300;
  o.replan_ticks = 10;
  o.r = 1.0;
  o.max_plan_steps = 64;
  return o;
}

TEST(RecedingHorizonTrackerTest, ConstantReferenceGivesZeroAccelerationAtTheGoal) {
  RecedingHorizonTracker tracker(Options1kHz());
  const core::Pose goal{Eigen::Vector3d(0.6, -0.2, 0.9),
                        UnitQuat(2.3, Eigen::Vector3d(1, -2, 0.5))};
  // the plan gives the goal quaternion with the other sign: the same rotation
  const Vector7d mu = PoseVector(goal.p, -goal.q);
  const Eigen::MatrixXd means = mu.transpose().replicate(5, 1);
  const std::vector<Eigen::MatrixXd> covs(5, PoseCovariance(1e-3, 1e-3));
  ASSERT_EQ(tracker.SetPlan(3.0, means, covs), Status::kOk);
  RecedingHorizonOutput out;
  for (double t : {3.0, 3.05, 3.3, 10.0}) {
    ASSERT_EQ(tracker.Step({t, goal, Vector6d::Zero()}, &out), Status::kOk) << t;
    EXPECT_LT(out.a_d.norm(), kFixedPointTol) << "t = " << t << ": " << out.a_d.transpose();
    EXPECT_LT(out.x.tail<3>().norm(), 1e-12);  // at the base of the re-centred chart
  }
  // and it pulls back when displaced
  core::Pose off = goal;
  off.p.x() += 0.01;
  ASSERT_EQ(tracker.Step({10.001, off, Vector6d::Zero()}, &out), Status::kOk);
  EXPECT_LT(out.a_d.x(), -1.0);
  EXPECT_LT(out.a_d.tail<5>().norm(), 1e-6 * std::abs(out.a_d.x()));
}

TEST(RecedingHorizonTrackerTest, PiecewiseConstantStepsLandOnTheRightTicks) {
  for (const double control_dt : {1e-3, 1e-2}) {
    RecedingHorizonOptions o = Options1kHz();
    o.control_dt = control_dt;
    o.horizon = control_dt < 5e-3 ? 300 : 30;
    o.replan_ticks = control_dt < 5e-3 ? 10 : 1;
    RecedingHorizonTracker tracker(o);
    const int per_step = static_cast<int>(std::lround(0.1 / control_dt));
    const int T = 4;
    Eigen::MatrixXd means(T, 7);
    std::vector<Eigen::MatrixXd> covs;
    for (int s = 0; s < T; ++s) {
      means.row(s) =
          PoseVector(Eigen::Vector3d(0.1 * s, 0, 0), UnitQuat(0.1 * s, {0, 0, 1})).transpose();
      covs.push_back(PoseCovariance(1e-2 * (s + 1), 1e-2));
    }
    const double t0 = 12.345;  // not a multiple of either period
    ASSERT_EQ(tracker.SetPlan(t0, means, covs), Status::kOk);
    EXPECT_EQ(tracker.PlanStepOfTick(-5), 0);
    EXPECT_EQ(tracker.PlanStepOfTick(0), 0);
    EXPECT_EQ(tracker.PlanStepOfTick(per_step - 1), 0);
    EXPECT_EQ(tracker.PlanStepOfTick(per_step), 1);
    EXPECT_EQ(tracker.PlanStepOfTick(2 * per_step - 1), 1);
    EXPECT_EQ(tracker.PlanStepOfTick(2 * per_step), 2);
    EXPECT_EQ(tracker.PlanStepOfTick(3 * per_step), 3);
    EXPECT_EQ(tracker.PlanStepOfTick(100 * per_step), 3);  // the goal is held
    // every tick of the solved window carries its step's mean and precision in the chart
    RecedingHorizonOutput out;
    const core::Pose X{Eigen::Vector3d(0.02, 0.01, 0), UnitQuat(0.05, {0, 0, 1})};
    ASSERT_EQ(tracker.Step({t0 + 0.4 * control_dt, X, Vector6d::Zero()}, &out), Status::kOk);
    ASSERT_TRUE(out.solved);
    EXPECT_EQ(out.plan_step, 0);
    const PoseChart chart(X.q);
    const FiniteHorizonLqt& lqt = tracker.lqt();
    for (int j = 0; j < o.horizon; ++j) {
      const int s = std::min(j / per_step, T - 1);
      Vector6d mu6;
      Matrix6d Sigma6;
      chart.GaussianToTangent(means.row(s).transpose(), covs[s], &mu6, &Sigma6);
      ASSERT_TRUE(testing::CompareMatrices(lqt.mean(j), mu6, 1e-14)) << "tick " << j;
      ASSERT_TRUE(testing::CompareMatrices(lqt.precision(j) * Sigma6, Matrix6d::Identity(), 1e-9))
          << "tick " << j;
    }
    // the step reported per tick follows the same rule on the time axis
    for (int k : {per_step - 1, per_step, 2 * per_step + 1, 3 * per_step, 5 * per_step}) {
      ASSERT_TRUE(IsUsable(tracker.Step({t0 + k * control_dt, X, Vector6d::Zero()}, &out)));
      EXPECT_EQ(out.plan_step, std::min(k / per_step, T - 1)) << "tick " << k;
      EXPECT_EQ(out.X_ref.p, means.row(out.plan_step).head<3>().transpose());
    }
  }
}

TEST(RecedingHorizonTrackerTest, MatchesTheLqtBuiltByHand) {
  // the wrapper's a_d is the Eq. 11 solution of the resampled window in the chart at the measured
  // orientation
  const RecedingHorizonOptions o = Options1kHz();
  RecedingHorizonTracker tracker(o);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const int T = 6;
  Eigen::MatrixXd means(T, 7);
  std::vector<Eigen::MatrixXd> covs;
  for (int s = 0; s < T; ++s) {
    means.row(s) = PoseVector(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.1,
                              UnitQuat(0.2 * s, {1, 1, 0}))
                       .transpose();
    Eigen::Matrix<double, 7, 7> L = Eigen::Matrix<double, 7, 7>::Random() * 0.01;
    covs.push_back(L * L.transpose() + PoseCovariance(3e-3, 3e-3));
  }
  ASSERT_EQ(tracker.SetPlan(0.0, means, covs), Status::kOk);
  const core::Pose X{Eigen::Vector3d(0.05, -0.03, 0.02), UnitQuat(0.1, {0, 1, 1})};
  Vector6d V;
  V << 0.1, 0.0, -0.2, 0.3, 0.1, 0.0;
  const double t = 0.137;  // tick 137: plan step 1
  RecedingHorizonOutput out;
  ASSERT_EQ(tracker.Step({t, X, V}, &out), Status::kOk);
  FiniteHorizonLqt lqt(o.horizon, 6, o.control_dt, o.r);
  const PoseChart chart(X.q);
  for (int j = 0; j < o.horizon; ++j) {
    const int s = std::min((137 + j) / 100, T - 1);
    Vector6d mu6;
    Matrix6d Sigma6;
    chart.GaussianToTangent(means.row(s).transpose(), covs[s], &mu6, &Sigma6);
    lqt.SetReference(j, mu6, Sigma6);
  }
  lqt.Solve();
  Eigen::VectorXd x(12), u(6);
  x << chart.ToTangent(X), chart.TwistToTangent(X, V);
  lqt.Control(0, x, u);
  EXPECT_TRUE(testing::CompareMatrices(out.a_d, u, kSamePathTol * u.norm()));
  // five ticks later: the same solution at index 5, on the state measured then
  ASSERT_EQ(tracker.Step({t + 0.005, X, V}, &out), Status::kOk);
  EXPECT_FALSE(out.solved);
  EXPECT_EQ(out.lqt_step, 5);
  lqt.Control(5, x, u);
  EXPECT_TRUE(testing::CompareMatrices(out.a_d, u, kSamePathTol * u.norm()));
}

TEST(RecedingHorizonTrackerTest, TangentPlanEqualsThePosePlan) {
  const RecedingHorizonOptions o = Options1kHz();
  RecedingHorizonTracker pose_plan(o), tangent_plan(o);
  const core::Quat4 base = UnitQuat(0.7, {0.3, -1, 0.2});
  const PoseChart plan_chart(base);
  const int T = 3;
  Eigen::MatrixXd means7(T, 7), means6(T, 6);
  std::vector<Eigen::MatrixXd> covs7, covs6;
  for (int s = 0; s < T; ++s) {
    Vector6d r;
    r << 0.1 * s, 0.2, -0.1, 0.05 * s, -0.1, 0.2;
    Matrix6d L = Matrix6d::Random() * 0.02;
    const Matrix6d S6 = L * L.transpose() + 1e-4 * Matrix6d::Identity();
    means6.row(s) = r.transpose();
    covs6.push_back(S6);
    // the 7-D Gaussian whose chart image is N(r, S6): mean FromTangent(r), covariance E S6 Eᵀ
    const core::Pose P = plan_chart.FromTangent(r);
    means7.row(s) = P.AsVector().transpose();
    Eigen::Matrix<double, 7, 6> E = Eigen::Matrix<double, 7, 6>::Zero();
    E.topLeftCorner<3, 3>().setIdentity();
    E.bottomRightCorner<4, 3>() = 0.25 * QuatTangentProjection(P.q).transpose() *
                                  So3LeftJacobianInverse(r.tail<3>()).inverse();
    covs7.push_back(E * S6 * E.transpose() + 1e-12 * Matrix7d::Identity());
    // and back: the 6-D form is what GaussianToTangent gives in the plan's own chart
    Vector6d mu_back;
    Matrix6d S_back;
    plan_chart.GaussianToTangent(means7.row(s).transpose(), covs7.back(), &mu_back, &S_back);
    ASSERT_TRUE(testing::CompareMatrices(mu_back, r, 1e-12));
    ASSERT_TRUE(testing::CompareMatrices(S_back, S6, 1e-10));
  }
  ASSERT_EQ(pose_plan.SetPlan(1.0, means7, covs7), Status::kOk);
  ASSERT_EQ(tangent_plan.SetPlan(1.0, means6, covs6, base), Status::kOk);
  const core::Pose X{Eigen::Vector3d(0.0, 0.25, -0.05), UnitQuat(0.6, {0.2, -1, 0.4})};
  RecedingHorizonOutput a, b;
  for (double t : {1.0, 1.15, 1.3}) {
    ASSERT_EQ(pose_plan.Step({t, X, Vector6d::Zero()}, &a), Status::kOk);
    ASSERT_EQ(tangent_plan.Step({t, X, Vector6d::Zero()}, &b), Status::kOk);
    EXPECT_TRUE(testing::CompareMatrices(a.a_d, b.a_d, 1e-6 * a.a_d.norm())) << t;
  }
}

TEST(RecedingHorizonTrackerTest, PlanTowardAGoalConvergesOnTheDoubleIntegrator) {
  // a stepwise plan on the model grid (0.1 s): a 1 s minimum-jerk move of 20 cm and 0.6 rad in
  // 10 steps, then the goal held; the tracker at 1 kHz drives the exact rigid-body double
  // integrator from rest at the start pose
  for (const double control_dt : {1e-3, 1e-2}) {
    RecedingHorizonOptions o = Options1kHz();
    o.control_dt = control_dt;
    o.horizon = static_cast<int>(std::lround(0.3 / control_dt));
    o.replan_ticks = std::max(1, static_cast<int>(std::lround(0.01 / control_dt)));
    RecedingHorizonTracker tracker(o);
    const core::Pose start{Eigen::Vector3d(0.5, 0.1, 0.8), UnitQuat(0.4, {0, 1, 0})};
    const Eigen::Vector3d move(0.12, -0.05, 0.15),
        axis = Eigen::Vector3d(1, 0.5, -0.2).normalized();
    const core::Pose goal{start.p + move, core::QuatMultiply(UnitQuat(0.6, axis), start.q)};
    const int T = 12;
    Eigen::MatrixXd means(T, 7);
    std::vector<Eigen::MatrixXd> covs(T, PoseCovariance(1e-3, 1e-3));
    for (int s = 0; s < T; ++s) {
      const double tau = std::min(1.0, (s + 1) / 10.0);
      const double b = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      means.row(s) =
          PoseVector(start.p + b * move, core::QuatMultiply(UnitQuat(0.6 * b, axis), start.q))
              .transpose();
    }
    ASSERT_EQ(tracker.SetPlan(0.0, means, covs), Status::kOk);
    core::Pose X = start;
    Vector6d V = Vector6d::Zero();
    RecedingHorizonOutput out;
    const int ticks = static_cast<int>(std::lround(3.0 / control_dt));
    for (int k = 0; k < ticks; ++k) {
      ASSERT_EQ(tracker.Step({k * control_dt, X, V}, &out), Status::kOk) << k;
      Integrate(out.a_d, control_dt, &X, &V);
    }
    const double position_error = (X.p - goal.p).norm();
    const double rotation_error = RotationError(goal.q, X.q).norm();
    std::printf("control_dt %g: final position error %.3g m, rotation %.3g rad, speed %.3g\n",
                control_dt, position_error, rotation_error, V.norm());
    EXPECT_LT(position_error, 1e-9);
    EXPECT_LT(rotation_error, 1e-9);
    EXPECT_LT(V.norm(), 1e-8);
  }
}

TEST(RecedingHorizonTrackerTest, StatusesAndChecks) {
  RecedingHorizonTracker tracker;
  RecedingHorizonOutput out;
  const core::Pose X;
  EXPECT_EQ(tracker.Step({0.0, X, Vector6d::Zero()}, &out), Status::kNotReset);
  EXPECT_EQ(tracker.SetPlanStep(0, Vector7d::Zero(), Matrix7d::Identity()), Status::kNotReset);
  tracker.Reset(Options1kHz());
  // no plan yet
  out.a_d.setOnes();
  EXPECT_EQ(tracker.Step({0.0, X, Vector6d::Zero()}, &out), Status::kStale);
  EXPECT_EQ(out.a_d, Vector6d::Zero());
  // plan steps: sizes, finiteness, zero quaternion, definiteness, capacity
  const Vector7d mu = PoseVector(Eigen::Vector3d::Zero(), core::Quat4(1, 0, 0, 0));
  EXPECT_EQ(tracker.SetPlanStep(0, mu, Matrix6d::Identity()), Status::kSizeMismatch);
  EXPECT_EQ(tracker.SetPlanStep(0, Eigen::VectorXd::Zero(5), Eigen::MatrixXd::Identity(5, 5)),
            Status::kSizeMismatch);
  EXPECT_EQ(tracker.SetPlanStep(64, mu, Matrix7d::Identity()), Status::kSizeMismatch);
  EXPECT_EQ(tracker.SetPlanStep(-1, mu, Matrix7d::Identity()), Status::kSizeMismatch);
  Vector7d bad = mu;
  bad(1) = NAN;
  EXPECT_EQ(tracker.SetPlanStep(0, bad, Matrix7d::Identity()), Status::kNotFinite);
  EXPECT_EQ(tracker.SetPlanStep(0, PoseVector(Eigen::Vector3d::Zero(), core::Quat4::Zero()),
                                Matrix7d::Identity()),
            Status::kNotFinite);
  Matrix7d singular = PoseCovariance(1e-2, 1e-2);
  singular(0, 0) = 0.0;
  EXPECT_EQ(tracker.SetPlanStep(0, mu, singular), Status::kNotPositiveDefinite);
  // only the radial quaternion direction has variance: no rotation variance, not definite
  Matrix7d radial = PoseCovariance(1e-2, 0.0);
  radial.bottomRightCorner<4, 4>() = mu.tail<4>() * mu.tail<4>().transpose();
  EXPECT_EQ(tracker.SetPlanStep(0, mu, radial), Status::kNotPositiveDefinite);
  // commit: steps that were never set (or were rejected) keep the previous plan
  EXPECT_EQ(tracker.CommitPlan(0.0, 1), Status::kNotFinite);
  EXPECT_FALSE(tracker.has_plan());
  EXPECT_EQ(tracker.SetPlanStep(0, mu, Matrix7d::Identity() * 1e-4), Status::kOk);
  EXPECT_EQ(tracker.CommitPlan(0.0, 2), Status::kNotFinite);
  EXPECT_EQ(tracker.CommitPlan(0.0, 0), Status::kSizeMismatch);
  EXPECT_EQ(tracker.CommitPlan(NAN, 1), Status::kNotFinite);
  EXPECT_EQ(tracker.CommitPlan(0.0, 1), Status::kOk);
  EXPECT_EQ(tracker.plan_steps(), 1);
  // a committed plan needs its steps anew
  EXPECT_EQ(tracker.CommitPlan(0.0, 1), Status::kNotFinite);
  EXPECT_EQ(tracker.plan_steps(), 1);
  // SetPlan with mismatched covariances keeps the active plan
  EXPECT_EQ(tracker.SetPlan(0.0, Eigen::MatrixXd::Zero(2, 7), {Matrix7d::Identity()}),
            Status::kSizeMismatch);
  EXPECT_EQ(tracker.plan_steps(), 1);
  // ticks: non-finite input; stale after the plan's end
  core::Pose nan_pose;
  nan_pose.p.x() = NAN;
  EXPECT_EQ(tracker.Step({0.0, nan_pose, Vector6d::Zero()}, &out), Status::kNotFinite);
  EXPECT_EQ(tracker.Step({0.05, X, Vector6d::Zero()}, &out), Status::kOk);
  RecedingHorizonOptions o = Options1kHz();
  o.stale_after = 0.5;
  tracker.Reset(o);
  ASSERT_EQ(tracker.SetPlan(0.0, mu.transpose(), {Matrix7d::Identity() * 1e-4}), Status::kOk);
  EXPECT_EQ(tracker.Step({0.55, X, Vector6d::Zero()}, &out), Status::kOk);     // end 0.1 + 0.45
  EXPECT_EQ(tracker.Step({0.65, X, Vector6d::Zero()}, &out), Status::kStale);  // still holding
  tracker.ClearPlan();
  EXPECT_EQ(tracker.Step({0.66, X, Vector6d::Zero()}, &out), Status::kStale);
  EXPECT_FALSE(tracker.has_plan());
}

TEST(RecedingHorizonTrackerTest, ResetChecksItsOptions) {
  const auto with = [](auto change) {
    RecedingHorizonOptions o;
    change(o);
    return o;
  };
  RecedingHorizonTracker tracker;
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.model_dt = 0; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.control_dt = -1; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.r = NAN; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.horizon = 1; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.replan_ticks = 0; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.replan_ticks = o.horizon; })),
               std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.max_plan_steps = 0; })), std::invalid_argument);
  EXPECT_THROW(tracker.Reset(with([](auto& o) { o.stale_after = -1; })), std::invalid_argument);
  EXPECT_NO_THROW(tracker.Reset(RecedingHorizonOptions{}));
}

}  // namespace
}  // namespace teleassist::control
