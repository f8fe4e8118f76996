// Virtual-fixture control (policies/virtual_fixture.cpp) on a synthetic phase model whose path
// is a straight line, so that the phase has a closed form (phase_dynamics.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "policy_test_util.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "testing.hpp"

namespace teleassist::assist {
namespace {

// GMR on the synthetic model returns the line to round-off (a few products of 7-vectors)
constexpr double kGmrTol = 1e-12;
// the start search's fine grid has spacing 2e-4: the phase it finds is within half of that
constexpr double kSearchTol = 1e-4 + 1e-12;
constexpr double kDt = 1e-3;

const Eigen::Vector3d kA(0.6, -0.5, 0.2);  // μ̂(0) position (m)
const Eigen::Vector3d kB(0.1, -0.3, 0.2);  // dμ̂/ds (m per unit phase)
const core::Quat4 kQ = core::Quat4(0.9, 0.1, -0.2, 0.3).normalized();

// A phase model (D_in = 1, one frame) whose two states both lie on the straight path
// p = a + b s with the orientation kQ: each state is the joint Gaussian of (s, p, q) with
// p − a − b s and q − kQ independent of s (spread ε), so every state's regression is the line
// and GMR returns μ̂(s) = [a + b s; kQ], J = [b; 0], Σ̂ = ε I whatever the responsibilities.
hsmm::TpHsmm LinePhaseModel() {
  hsmm::TpHsmm m;
  m.num_states = 2;
  m.num_frames = 1;
  m.input_dim = 1;
  m.dim = 8;
  m.variable_names = {"s", "ox", "oy", "oz", "oqw", "oqx", "oqy", "oqz"};
  const double var_s = 0.02, eps = 1e-4;
  m.mu.assign(1, std::vector<Eigen::VectorXd>(2));
  m.sigma.assign(1, std::vector<Eigen::MatrixXd>(2));
  for (int i = 0; i < 2; ++i) {
    const double c = 0.25 + 0.5 * i;
    Eigen::VectorXd mu(8);
    mu << c, kA + kB * c, kQ;
    Eigen::MatrixXd S = Eigen::MatrixXd::Identity(8, 8) * eps;
    S(0, 0) = var_s;
    S.block<3, 1>(1, 0) = var_s * kB;
    S.block<1, 3>(0, 1) = var_s * kB.transpose();
    S.block<3, 3>(1, 1) += var_s * kB * kB.transpose();
    m.mu[0][i] = mu;
    m.sigma[0][i] = S;
  }
  m.initial = Eigen::Vector2d(1.0, 0.0);
  m.mixing = Eigen::Vector2d(0.5, 0.5);
  m.transition = Eigen::MatrixXd::Zero(2, 2);
  m.transition(0, 1) = 1.0;
  m.duration_mean = Eigen::Vector2d(50.0, 50.0);
  m.duration_std = Eigen::Vector2d(10.0, 10.0);
  m.s_max = 100;
  m.training.phase_input = true;
  return m;
}

struct Scene {
  TaskModel task;
  PolicyContext context;
  Scene() {
    task.phase_model = std::make_shared<const hsmm::TpHsmm>(LinePhaseModel());
    task.adapted_phase = std::make_unique<hsmm::AdaptedModel>(*task.phase_model);
    context.tasks = {&task};
  }
  PolicyInput Input(double t, double s_op, double v_op, const Eigen::Vector3d& off = {0, 0, 0}) {
    PolicyInput in;
    in.time = t;
    in.dt = kDt;
    in.task = &task;
    in.command.valid = true;
    in.command.X.p = kA + kB * s_op + off;
    in.command.X.q = kQ;
    in.command.V.head<3>() = kB * v_op;
    return in;
  }
};

TEST(VirtualFixtureTest, RefusesATaskWithoutAPhaseModel) {
  TaskModel task;
  PolicyContext context;
  context.tasks = {&task};
  EXPECT_THAT([&] { test::MakePolicy("vfc", context); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::StrEq(
                  "virtual fixtures need a phase model (assistance.models[].phase_model)")));
}

TEST(VirtualFixtureTest, SwitchingInStartsAtThePhaseOfTheCommand) {
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context);
  const PolicyInput in = setup.Input(0.0, 0.7, 0.0);
  ASSERT_EQ(vfc->Activate(in), core::Status::kOk);
  PolicyOutput out;
  ASSERT_EQ(vfc->Step(in, &out), core::Status::kOk);
  EXPECT_NEAR(out.phase, 0.7, kSearchTol);
  // no jump: the reference is the operator's pose to the search's resolution
  EXPECT_LE((out.mu.head<3>() - in.command.X.p).norm(), kSearchTol * kB.norm());
  EXPECT_TRUE(testing::CompareMatrices(out.mu.tail<4>(), kQ, kGmrTol));
  EXPECT_TRUE(std::isnan(out.alpha));
}

// the operator moving along the path at a constant phase speed v, off the path by a
// perpendicular offset: phase(t) = s_x(t) + (s0 − s_x(0)) e^{−λt}; the reference is the path at
// the phase and its twist b ṡ
void CheckTracking(double s_start, double v) {
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context, "{K_sigma: 8, B_sigma: 2, max_rate: 1}");
  const double lambda = 4.0;
  Eigen::Vector3d off = Eigen::Vector3d(0.0, 0.02, 0.03);
  off -= kB * kB.dot(off) / kB.squaredNorm();  // perpendicular to the path
  ASSERT_EQ(vfc->Activate(setup.Input(0.0, s_start, v, off)), core::Status::kOk);
  PolicyOutput out;
  double previous = std::nan(""), s0 = std::nan("");
  for (int n = 0; n < 1000; ++n) {
    const PolicyInput in = setup.Input(n * kDt, s_start + v * n * kDt, v, off);
    ASSERT_EQ(vfc->Step(in, &out), core::Status::kOk);
    if (n == 0) {
      // s0: the searched phase; the first tick moved it by v Δt + (s_x − s0)(1 − e^{−λΔt})
      s0 = (out.phase - v * kDt - s_start * -std::expm1(-lambda * kDt)) / std::exp(-lambda * kDt);
      EXPECT_NEAR(s0, s_start, kSearchTol);
    }
    const double t = (n + 1) * kDt;
    const double closed = s_start + v * t + (s0 - s_start) * std::exp(-lambda * t);
    ASSERT_NEAR(out.phase, closed, 1e-11) << "tick " << n;  // GMR round-off over 1000 ticks
    if (n > 0) {
      const double rate = (out.phase - previous) / kDt;
      EXPECT_GT(rate * v, 0.0) << "tick " << n;  // the phase moves the operator's way
      ASSERT_TRUE(testing::CompareMatrices(out.mu.head<3>(), kA + kB * out.phase, kGmrTol));
      ASSERT_TRUE(testing::CompareMatrices(out.V_ff.head<3>(), kB * rate, 1e-9));
      ASSERT_TRUE(testing::CompareMatrices(out.V_ff.tail<3>(), Eigen::Vector3d::Zero(), 1e-9));
    }
    previous = out.phase;
  }
  EXPECT_NEAR(out.phase, s_start + v * 1.0, kSearchTol);
}

TEST(VirtualFixtureTest, PhaseAdvancesWhenTheOperatorMovesAlongThePath) { CheckTracking(0.2, 0.3); }

TEST(VirtualFixtureTest, PhaseGoesBackwardsWhenTheOperatorMovesAgainstIt) {
  CheckTracking(0.7, -0.3);
}

TEST(VirtualFixtureTest, DirectionChangeDrivesTheCartBackwards) {
  // forward for 1 s, then back at the same speed: the phase rises, then falls (paper Sec. IV)
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context);
  ASSERT_EQ(vfc->Activate(setup.Input(0.0, 0.3, 0.2)), core::Status::kOk);
  PolicyOutput out;
  double peak = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const double t = n * kDt;
    const double s_op = t < 1.0 ? 0.3 + 0.2 * t : 0.5 - 0.2 * (t - 1.0);
    ASSERT_EQ(vfc->Step(setup.Input(t, s_op, t < 1.0 ? 0.2 : -0.2), &out), core::Status::kOk);
    peak = std::max(peak, out.phase);
  }
  // on a straight path the phase follows the operator's projection (the feed-forward term is
  // exact, phase_dynamics.hpp) up to the start search's resolution
  EXPECT_NEAR(peak, 0.5, kSearchTol + 1e-9);
  EXPECT_NEAR(out.phase, 0.3, kSearchTol + 1e-9);  // and all the way back
}

TEST(VirtualFixtureTest, AGapInTheTicksResumesAtTheLastPhase) {
  // the engine did not step the policy for 1 s (a fallback to direct control) while the operator
  // went on from 0.3 to 0.6: the phase resumes at 0.3, at most max_rate (0.5/s) per second
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context);
  ASSERT_EQ(vfc->Activate(setup.Input(0.0, 0.3, 0.0)), core::Status::kOk);
  PolicyOutput out;
  ASSERT_EQ(vfc->Step(setup.Input(0.0, 0.3, 0.0), &out), core::Status::kOk);
  const double before = out.phase;
  EXPECT_NEAR(before, 0.3, kSearchTol);
  ASSERT_EQ(vfc->Step(setup.Input(1.0, 0.6, 0.0), &out), core::Status::kOk);
  EXPECT_NEAR(out.phase, before + 0.5 * kDt, 1e-15);
}

TEST(VirtualFixtureTest, ReferenceOrientationIsThePathsWhateverTheHands) {
  // the operator on the path at s = 0.5 but turned 60° about z: the phase stays at 0.5 with the
  // orientation unweighted (the default) and weighted (the path's orientation does not change
  // with s here, so the quaternion error projects to nothing), and the reference keeps the path's
  // orientation
  for (const char* options : {"{orientation_weight: 0}", "{orientation_weight: 1}"}) {
    Scene setup;
    auto vfc = test::MakePolicy("vfc", setup.context, options);
    PolicyInput in = setup.Input(0.0, 0.5, 0.0);
    in.command.X.q = core::QuatMultiply(core::QuatExp(Eigen::Vector3d(0, 0, 1.047)), kQ);
    ASSERT_EQ(vfc->Activate(in), core::Status::kOk);
    PolicyOutput out;
    for (int n = 0; n < 100; ++n) {
      in.time = n * kDt;
      ASSERT_EQ(vfc->Step(in, &out), core::Status::kOk);
    }
    EXPECT_NEAR(out.phase, 0.5, kSearchTol) << options;
    EXPECT_TRUE(
        testing::CompareMatrices(out.mu.tail<4>(), kQ, kGmrTol));  // the path's, not the hand's
  }
}

TEST(VirtualFixtureTest, FusedReferenceIsTheProductWithTheOperator) {
  // path Σ̂ = εI = 1e-4 I and direct control's 1e-4 I (the context's default): the product's mean
  // is halfway between the path at the phase and the operator 2 cm off it, with half the
  // covariance; the phase is the operator's projection all the same
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context, "{fuse_operator: true}");
  Eigen::Vector3d off(0.0, 0.02, 0.03);
  off -= kB * kB.dot(off) / kB.squaredNorm();
  const PolicyInput in = setup.Input(0.0, 0.4, 0.0, off);
  ASSERT_EQ(vfc->Activate(in), core::Status::kOk);
  PolicyOutput out;
  ASSERT_EQ(vfc->Step(in, &out), core::Status::kOk);
  EXPECT_NEAR(out.phase, 0.4, 1e-9);
  const Eigen::Vector3d path = kA + kB * out.phase;
  EXPECT_TRUE(
      testing::CompareMatrices(out.mu.head<3>(), path + 0.5 * (in.command.X.p - path), 1e-9));
  EXPECT_TRUE(testing::CompareMatrices(out.mu.tail<4>(), kQ, 1e-9));
  EXPECT_NEAR(out.Sigma(0, 0), 0.5e-4, 1e-9);
}

TEST(VirtualFixtureTest, KeepResumesAtTheLastPhase) {
  Scene setup;
  auto vfc = test::MakePolicy("vfc", setup.context, "{start: keep}");
  ASSERT_EQ(vfc->Activate(setup.Input(0.0, 0.6, 0.0)), core::Status::kOk);
  PolicyOutput out;
  ASSERT_EQ(vfc->Step(setup.Input(0.0, 0.6, 0.0), &out), core::Status::kOk);
  EXPECT_LT(out.phase, 0.1);  // from 0, one tick towards 0.6
  EXPECT_GT(out.phase, 0.0);
}

TEST(VirtualFixtureTest, BadOptionsNameTheKey) {
  Scene setup;
  EXPECT_THAT([&] { test::MakePolicy("vfc", setup.context, "{B_sigma: 0}"); },
              ::testing::ThrowsMessage<core::ConfigError>(::testing::HasSubstr("B_sigma")));
  EXPECT_THAT([&] { test::MakePolicy("vfc", setup.context, "{start: middle}"); },
              ::testing::ThrowsMessage<core::ConfigError>(
                  ::testing::HasSubstr("expected search or keep, got 'middle'")));
  EXPECT_THAT([&] { test::MakePolicy("vfc", setup.context, "{K_sgima: 1}"); },
              ::testing::ThrowsMessage<core::ConfigError>(::testing::HasSubstr("K_sgima")));
}

}  // namespace
}  // namespace teleassist::assist
