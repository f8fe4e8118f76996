#include "teleassist/hsmm/forward.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "random_model.hpp"
#include "teleassist/gauss/logsumexp.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kTol = 1e-12;  // both recursions sum O(K·s_max) terms of order 1 per step

/// K = 3, s_max = 6: durations and transitions with every kind of entry.
TpHsmm SmallModel(bool final_state_absorbing) {
  TpHsmm m;
  m.num_states = 3;
  m.num_frames = 1;
  m.input_dim = 1;
  m.dim = 8;
  m.variable_names = {"s", "ox", "oy", "oz", "oqw", "oqx", "oqy", "oqz"};
  m.mu.assign(1, std::vector<Eigen::VectorXd>(3, Eigen::VectorXd::Zero(8)));
  m.sigma.assign(1, std::vector<Eigen::MatrixXd>(3, Eigen::MatrixXd::Identity(8, 8)));
  m.initial = Eigen::Vector3d(0.6, 0.3, 0.1);
  m.mixing = Eigen::Vector3d::Constant(1.0 / 3.0);
  m.transition.resize(3, 3);
  m.transition << 0.0, 0.7, 0.3,  //
      0.4, 0.0, 0.6,              //
      0.5, 0.5, 0.0;
  if (final_state_absorbing) m.transition.row(2).setZero();
  m.duration_mean = Eigen::Vector3d(2.0, 3.5, 1.5);
  m.duration_std = Eigen::Vector3d(1.0, 1.5, 0.8);
  m.s_max = 6;
  return m;
}

/// Reference: the HSMM as an HMM on (state i, elapsed duration τ) pairs, filtered by brute force.
struct BruteForce {
  Eigen::MatrixXd occupancy, segment_end;  // K × T
  Eigen::VectorXd log_likelihood;          // T
};

BruteForce ExpandedStateFilter(const TpHsmm& m, const Eigen::MatrixXd& log_b) {
  const int K = m.num_states, S = m.s_max, T = static_cast<int>(log_b.cols());
  const Eigen::MatrixXd p = DurationPmf(m);
  const Eigen::MatrixXd a = EffectiveTransition(m);
  auto idx = [S](int i, int tau) { return i * S + (tau - 1); };
  const int n = K * S;
  Eigen::MatrixXd trans = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd end_prob = Eigen::MatrixXd::Zero(K, S);  // P(segment ends at τ | lasted τ)
  for (int i = 0; i < K; ++i) {
    for (int tau = 1; tau <= S; ++tau) {
      const double surv = p.row(i).tail(S - tau + 1).sum();  // P(D >= τ)
      if (surv <= 0.0) continue;
      const double end = p(i, tau - 1) / surv;
      end_prob(i, tau - 1) = end;
      if (tau < S) trans(idx(i, tau), idx(i, tau + 1)) = 1.0 - end;
      for (int j = 0; j < K; ++j) trans(idx(i, tau), idx(j, 1)) += end * a(i, j);
    }
  }
  BruteForce out;
  out.occupancy.resize(K, T);
  out.segment_end.resize(K, T);
  out.log_likelihood.resize(T);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  double ll = 0.0;
  for (int t = 0; t < T; ++t) {
    if (t == 0) {
      for (int i = 0; i < K; ++i) f(idx(i, 1)) = m.initial(i) / m.initial.sum();
    } else {
      f = (trans.transpose() * f).eval();
    }
    for (int i = 0; i < K; ++i) f.segment(i * S, S) *= std::exp(log_b(i, t));
    const double c = f.sum();
    f /= c;
    ll += std::log(c);
    out.log_likelihood(t) = ll;
    for (int i = 0; i < K; ++i) {
      out.occupancy(i, t) = f.segment(i * S, S).sum();
      out.segment_end(i, t) = f.segment(i * S, S).dot(end_prob.row(i).transpose());
    }
  }
  return out;
}

Eigen::MatrixXd RandomLogEmissions(int K, int T, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 0.0);
  Eigen::MatrixXd L(K, T);
  for (int t = 0; t < T; ++t)
    for (int i = 0; i < K; ++i) L(i, t) = u(rng);
  return L;
}

TEST(ForwardTest, DurationPmfIsNormalisedGaussian) {
  const TpHsmm m = SmallModel(false);
  const Eigen::MatrixXd p = DurationPmf(m);
  ASSERT_EQ(p.rows(), 3);
  ASSERT_EQ(p.cols(), 6);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.row(i).sum(), 1.0, 1e-15);
    // ratio of neighbouring entries is that of the Gaussian density
    const double mu = m.duration_mean(i), sd = m.duration_std(i);
    const double expected =
        std::exp(-0.5 * (std::pow((2 - mu) / sd, 2) - std::pow((1 - mu) / sd, 2)));
    EXPECT_NEAR(p(i, 1) / p(i, 0), expected, 1e-12);
  }
}

TEST(ForwardTest, EffectiveTransitionMakesFinalStateAbsorbing) {
  const Eigen::MatrixXd a = EffectiveTransition(SmallModel(true));
  EXPECT_TRUE(testing::CompareMatrices(a.row(2), Eigen::RowVector3d(0.0, 0.0, 1.0), 0.0));
  EXPECT_TRUE(testing::CompareMatrices(a.row(0), Eigen::RowVector3d(0.0, 0.7, 0.3), 1e-15));
}

class ForwardAgainstBruteForce : public ::testing::TestWithParam<bool> {};

TEST_P(ForwardAgainstBruteForce, BothFormsMatchExpandedStateFilter) {
  const TpHsmm m = SmallModel(GetParam());
  const int T = 30;
  const Eigen::MatrixXd log_b = RandomLogEmissions(3, T, 17);
  const BruteForce ref = ExpandedStateFilter(m, log_b);

  // (1) segment-end α of Eq. (10)
  const SegmentEndForwardResult seg = SegmentEndForward(m, log_b, m.initial);
  double worst_seg = 0.0, worst_ll = 0.0;
  for (int t = 0; t < T; ++t) {
    worst_ll = std::max(worst_ll, std::abs(seg.log_likelihood(t) - ref.log_likelihood(t)));
    for (int i = 0; i < 3; ++i) {
      const double post = std::exp(seg.log_alpha(i, t) - seg.log_likelihood(t));
      worst_seg = std::max(worst_seg, std::abs(post - ref.segment_end(i, t)));
    }
  }
  EXPECT_LT(worst_seg, kTol);
  EXPECT_LT(worst_ll, kTol * T);  // log-likelihood accumulates one rounding per step

  // (2) the streaming occupancy filter
  OccupancyFilter filter(m);
  double worst_occ = 0.0, worst_end = 0.0;
  for (int t = 0; t < T; ++t) {
    const core::Status status = t == 0 ? filter.Reset(log_b.col(0)) : filter.GridStep(log_b.col(t));
    ASSERT_EQ(status, core::Status::kOk);
    worst_occ =
        std::max(worst_occ, (filter.occupancy() - ref.occupancy.col(t)).cwiseAbs().maxCoeff());
    worst_end =
        std::max(worst_end, (filter.segment_end() - ref.segment_end.col(t)).cwiseAbs().maxCoeff());
    EXPECT_NEAR(filter.log_likelihood(), ref.log_likelihood(t), kTol * T);
  }
  EXPECT_LT(worst_occ, kTol);
  EXPECT_LT(worst_end, kTol);
  EXPECT_EQ(filter.steps(), T);
}

INSTANTIATE_TEST_SUITE_P(FinalRow, ForwardAgainstBruteForce, ::testing::Values(false, true));

TEST(ForwardTest, FourteenDimensionalEmissionsDoNotUnderflow) {
  std::mt19937 rng(31);
  TpHsmm m = test::RandomModel(3, 1, 7, rng, 0.3, 0.002);
  m.initial = Eigen::Vector3d::Constant(1.0 / 3.0);
  m.transition << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0;
  AdaptedModel adapted(m);
  // an observation far from every state: max_i log b_i well below log(DBL_MIN) ≈ −708
  Eigen::VectorXd xi = adapted.mean(0) + 0.6 * Eigen::VectorXd::Ones(14);
  xi.tail<7>() = adapted.mean(1).tail<7>() + 0.4 * Eigen::VectorXd::Ones(7);
  Eigen::VectorXd log_b(3);
  adapted.LogEmission(xi, log_b);
  ASSERT_LT(log_b.maxCoeff(), -745.0)
      << "the case must underflow exp() to 0: " << log_b.transpose();
  EXPECT_EQ(std::exp(log_b.maxCoeff()), 0.0);

  OccupancyFilter filter(m);
  ASSERT_EQ(filter.Reset(adapted, xi), core::Status::kOk);
  // log-domain answer: occupancy ∝ Π_i b_i Σ_d p_i(d) = Π_i b_i
  Eigen::VectorXd expected = log_b + m.initial.array().log().matrix();
  gauss::NormalizeLogWeights(expected);
  EXPECT_TRUE(testing::CompareMatrices(filter.occupancy(), expected, 1e-12));
  EXPECT_GT(filter.occupancy().maxCoeff() - filter.occupancy().minCoeff(), 0.1)
      << "belief collapsed to uniform: " << filter.occupancy().transpose();
  EXPECT_NEAR(filter.log_likelihood(), gauss::LogSumExp(log_b + m.initial.array().log().matrix()),
              1e-9);  // |log b| ≈ 1e3, relative round-off 1e-12

  // and over several steps against the segment-end recursion computed in the log domain
  const int T = 8;
  Eigen::MatrixXd L(3, T);
  L.col(0) = log_b;
  for (int t = 1; t < T; ++t) {
    xi.tail<7>() += 0.01 * Eigen::VectorXd::Ones(7);
    Eigen::VectorXd col(3);
    adapted.LogEmission(xi, col);
    L.col(t) = col;
    ASSERT_EQ(filter.GridStep(col), core::Status::kOk);
  }
  const SegmentEndForwardResult seg = SegmentEndForward(m, L, m.initial);
  Eigen::VectorXd end_post(3);
  for (int i = 0; i < 3; ++i)
    end_post(i) = std::exp(seg.log_alpha(i, T - 1) - seg.log_likelihood(T - 1));
  EXPECT_TRUE(testing::CompareMatrices(filter.segment_end(), end_post, 1e-9));
  EXPECT_NEAR(filter.log_likelihood(), seg.log_likelihood(T - 1),
              1e-12 * std::abs(seg.log_likelihood(T - 1)));
}

TEST(ForwardTest, InvalidObservationOnlyPredicts) {
  const TpHsmm m = SmallModel(false);
  OccupancyFilter filter(m);
  ASSERT_EQ(filter.Reset(Eigen::Vector3d(-1.0, -2.0, -3.0)), core::Status::kOk);
  const double ll = filter.log_likelihood();
  EXPECT_EQ(filter.GridStep(Eigen::Vector3d(std::nan(""), 0.0, 0.0)), core::Status::kNotFinite);
  EXPECT_EQ(filter.log_likelihood(), ll);
  EXPECT_NEAR(filter.occupancy().sum(), 1.0, 1e-15);
  const double kInf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(filter.GridStep(Eigen::Vector3d(-kInf, -kInf, -kInf)), core::Status::kNoSupport);
  EXPECT_NEAR(filter.occupancy().sum(), 1.0, 1e-15);
}

TEST(ForwardTest, TimeBaseGivesTheSameBeliefAtOneKilohertzAndTenHertz) {
  // one pose stream along the states' means, sampled at 1 kHz for 3 s; the 10 Hz stream is every
  // 100th sample (the model grid, Δt = 0.1 s)
  std::mt19937 rng(32);
  TpHsmm m = test::RandomModel(4, 1, 7, rng, 0.5, 0.01);
  m.dt = 0.1;
  AdaptedModel adapted(m);
  constexpr int kTicksPerStep = 100;
  constexpr int kSteps = 30;
  auto observation = [&](int tick, Eigen::VectorXd* xi) {
    const double s = 3.0 * tick / (kSteps * kTicksPerStep);  // 0 .. 3 across states 0 .. 3
    const int i = std::min(2, static_cast<int>(s));
    *xi = (1.0 - (s - i)) * adapted.mean(i) + (s - i) * adapted.mean(i + 1);
  };
  OccupancyFilter fast(m), slow(m), naive(m);
  FilterInput in = fast.MakeInput();
  FilterOutput out_fast = fast.MakeOutput(), out_slow = slow.MakeOutput();
  Eigen::VectorXd xi(14);
  observation(0, &xi);
  adapted.LogEmission(xi, in.log_emission);
  ASSERT_EQ(fast.Reset(in.log_emission), core::Status::kOk);
  ASSERT_EQ(slow.Reset(in.log_emission), core::Status::kOk);
  ASSERT_EQ(naive.Reset(in.log_emission), core::Status::kOk);
  int compared = 0;
  for (int tick = 1; tick <= kSteps * kTicksPerStep; ++tick) {
    observation(tick, &xi);
    adapted.LogEmission(xi, in.log_emission);
    in.elapsed_s = 0.001;
    ASSERT_EQ(fast.Step(in, &out_fast), core::Status::kOk);
    if (tick <= 300) naive.GridStep(in.log_emission);  // what calling Step per tick used to do
    if (tick % kTicksPerStep == 0) {
      in.elapsed_s = 0.1;
      ASSERT_EQ(slow.Step(in, &out_slow), core::Status::kOk);
      ASSERT_EQ(out_slow.grid_steps, 1);
      ASSERT_EQ(out_fast.grid_steps, 1) << "tick " << tick;
      // the same observations at the same grid points: the same belief, to round-off
      EXPECT_TRUE(testing::CompareMatrices(out_fast.occupancy, out_slow.occupancy, 1e-12))
          << "tick " << tick;
      EXPECT_NEAR(out_fast.log_likelihood, out_slow.log_likelihood, 1e-9);
      ++compared;
    } else {
      EXPECT_EQ(out_fast.grid_steps, 0);
    }
  }
  EXPECT_EQ(compared, kSteps);
  EXPECT_EQ(fast.steps(), kSteps + 1);
  // the per-tick grid step shrinks durations 100x: its belief differs from the grid's
  EXPECT_GT((naive.occupancy() - slow.occupancy()).cwiseAbs().maxCoeff(), 0.0);
  // a tick spanning several grid points predicts the missing steps
  in.elapsed_s = 0.35;
  ASSERT_EQ(slow.Step(in, &out_slow), core::Status::kOk);
  EXPECT_EQ(out_slow.grid_steps, 3);
  EXPECT_NEAR(out_slow.since_grid_s, 0.05, 1e-12);
  in.elapsed_s = -1.0;
  EXPECT_EQ(slow.Step(in, &out_slow), core::Status::kNotFinite);
}

TEST(ForwardTest, ResetAndSetLatticeCheckSizesAndSums) {
  const TpHsmm m = SmallModel(false);
  OccupancyFilter filter(m);
  FilterInput in = filter.MakeInput();
  FilterOutput out = filter.MakeOutput();
  EXPECT_EQ(filter.Step(in, &out), core::Status::kNotReset);
  const Eigen::Vector3d log_b(-1.0, -2.0, -3.0);
  EXPECT_EQ(filter.Reset(log_b, Eigen::Vector2d(0.5, 0.5)), core::Status::kSizeMismatch);
  EXPECT_EQ(filter.Reset(log_b, Eigen::Vector3d(0.5, -0.1, 0.6)), core::Status::kNotFinite);
  EXPECT_EQ(filter.Reset(log_b, Eigen::Vector3d(std::nan(""), 0.1, 0.6)), core::Status::kNotFinite);
  EXPECT_EQ(filter.Reset(log_b, Eigen::Vector3d::Zero()), core::Status::kNoSupport);
  EXPECT_FALSE(filter.is_reset());
  ASSERT_EQ(filter.Reset(log_b, Eigen::Vector3d(2.0, 1.0, 1.0)), core::Status::kOk);  // normalised
  const Eigen::MatrixXd before = filter.lattice();
  EXPECT_EQ(filter.SetLattice(Eigen::MatrixXd::Ones(3, 5)), core::Status::kSizeMismatch);
  EXPECT_EQ(filter.SetLattice(-Eigen::MatrixXd::Ones(3, m.s_max)), core::Status::kNotFinite);
  EXPECT_EQ(filter.SetLattice(Eigen::MatrixXd::Zero(3, m.s_max)), core::Status::kNoSupport);
  EXPECT_TRUE(testing::CompareMatrices(filter.lattice(), before, 0.0));  // unchanged on error
  EXPECT_EQ(filter.SetLattice(Eigen::MatrixXd::Ones(3, m.s_max)), core::Status::kOk);
  EXPECT_NEAR(filter.lattice().sum(), 1.0, 1e-15);
  EXPECT_EQ(filter.GridStep(Eigen::Vector2d(0.0, 0.0)), core::Status::kSizeMismatch);
}

TEST(ForwardTest, SizeErrors) {
  const TpHsmm m = SmallModel(false);
  try {
    SegmentEndForward(m, Eigen::MatrixXd::Zero(2, 4), m.initial);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "SegmentEndForward(): log_emission is 2x4 and initial has 3 entries, expected K = "
                 "3 rows and entries");
  }
  TpHsmm bad = m;
  bad.s_max = 0;
  EXPECT_THROW(DurationPmf(bad), std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::hsmm
