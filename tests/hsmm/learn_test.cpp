#include "teleassist/hsmm/learn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "random_model.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/task_frame.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

// three segments in the frame's coordinates: positions and orientations of each state
struct Segment {
  Eigen::Vector3d p;
  core::Quat4 q;
  int duration;
};

std::vector<Segment> KnownSegments() {
  return {{Eigen::Vector3d(0.10, 0.00, 0.20), core::Quat4(1.0, 0.0, 0.0, 0.0), 20},
          {Eigen::Vector3d(-0.05, 0.15, 0.10), core::Quat4(0.8, 0.6, 0.0, 0.0), 30},
          {Eigen::Vector3d(0.00, -0.10, 0.00), core::Quat4(0.8, 0.0, 0.0, 0.6), 25}};
}

constexpr double kNoise = 0.005;  // std of the synthetic sample noise (m, quaternion units)

/// Demonstrations that hold each segment's pose (seen from a random frame) with noise, with the
/// segment durations jittered by ±2 samples.
std::vector<Demonstration> SyntheticDemos(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::uniform_int_distribution<int> jitter(-2, 2);
  std::vector<Demonstration> demos;
  for (int d = 0; d < count; ++d) {
    Demonstration demo;
    demo.source = "synthetic_" + std::to_string(d + 1);
    // frames vary like the valve's: a few cm of translation, a rotation about one axis
    core::Pose X_WF;
    X_WF.p = Eigen::Vector3d(0.5, -0.8, 0.2) +
             0.05 * Eigen::Vector3d(noise(rng), noise(rng), 0.0) / kNoise;
    const double angle = 0.3 * d;
    X_WF.q = core::Quat4(std::cos(angle / 2), 0.0, 0.0, std::sin(angle / 2));
    demo.frames = {X_WF};
    std::vector<Eigen::Matrix<double, 7, 1>> rows;
    for (const Segment& s : KnownSegments()) {
      const int n = s.duration + jitter(rng);
      for (int k = 0; k < n; ++k) {
        core::Pose local;
        local.p = s.p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        local.q =
            (s.q + Eigen::Vector4d(noise(rng), noise(rng), noise(rng), noise(rng))).normalized();
        core::Pose global;
        global.p = core::QuatToRotation(X_WF.q) * local.p + X_WF.p;
        global.q = core::QuatMultiply(X_WF.q, local.q);
        rows.push_back(global.AsVector());
      }
    }
    const int N = static_cast<int>(rows.size());
    demo.pose.resize(N, 7);
    demo.t.resize(N);
    for (int n = 0; n < N; ++n) {
      demo.pose.row(n) = rows[n].transpose();
      demo.t(n) = 0.1 * (n + 1);
    }
    demos.push_back(demo);
  }
  return demos;
}

TEST(LearnTest, RecoversKnownSegments) {
  const std::vector<Demonstration> demos = SyntheticDemos(6, 91);
  for (InitMethod init : {InitMethod::kKMeans, InitMethod::kKBins}) {
    LearnOptions options;
    options.num_states = 3;
    options.init = init;
    options.reg_absolute = 1e-6;
    LearnReport report;
    int calls = 0;
    options.progress = [&](int iteration, double ll) {
      ++calls;
      EXPECT_EQ(iteration, calls);
      EXPECT_TRUE(std::isfinite(ll));
    };
    const TpHsmm m = LearnTpHsmm(demos, options, &report);
    EXPECT_EQ(calls, static_cast<int>(report.log_likelihood.size()));
    EXPECT_TRUE(report.converged);
    ASSERT_EQ(m.dim, 14);
    ASSERT_EQ(m.input_dim, 7);
    // ~150 samples per state of noise 0.005: the standard error of a mean is 4e-4; 2e-3 is 5 SE
    constexpr double kMeanTol = 2e-3;
    const std::vector<Segment> truth = KnownSegments();
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(testing::CompareMatrices(m.mu[0][i].segment<3>(7), truth[i].p, kMeanTol))
          << "state " << i;
      EXPECT_TRUE(testing::CompareMatrices(m.mu[0][i].tail<4>(), truth[i].q, kMeanTol));
      // durations: the jitter is uniform on ±2 (std √2), 6 demos
      EXPECT_NEAR(m.duration_mean(i), truth[i].duration, 1.5);
      EXPECT_GE(m.duration_std(i), options.duration_std_floor);
    }
    Eigen::Matrix3d expected_a;
    expected_a << 0, 1, 0, 0, 0, 1, 0, 0, 0;
    EXPECT_TRUE(testing::CompareMatrices(m.transition, expected_a, 1e-9));
    EXPECT_NEAR(m.initial(0), 1.0, 1e-12);
    EXPECT_NEAR(m.mixing.sum(), 1.0, 1e-12);
    EXPECT_NEAR(m.mixing(1), 30.0 / 75.0, 0.02);
    EXPECT_GE(m.s_max, static_cast<int>(m.duration_mean.maxCoeff()));
    EXPECT_EQ(m.training.iterations, report.iterations);
    EXPECT_EQ(m.training.init, init == InitMethod::kKBins ? "kbins" : "kmeans");
    EXPECT_DOUBLE_EQ(m.training.log_likelihood, report.log_likelihood.back());
    EXPECT_NEAR(m.dt, 0.1, 1e-12);
    // the Viterbi path of every demo is left-right
    for (const Eigen::VectorXi& path : report.viterbi) {
      for (int n = 1; n < path.size(); ++n) EXPECT_GE(path(n), path(n - 1));
    }
  }
}

TEST(LearnTest, SameSeedSameModel) {
  const std::vector<Demonstration> demos = SyntheticDemos(4, 92);
  LearnOptions options;
  options.num_states = 3;
  options.seed = 5;
  const TpHsmm a = LearnTpHsmm(demos, options);
  const TpHsmm b = LearnTpHsmm(demos, options);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(testing::CompareMatrices(a.mu[0][i], b.mu[0][i], 0.0));
    EXPECT_TRUE(testing::CompareMatrices(a.sigma[0][i], b.sigma[0][i], 0.0));
  }
  EXPECT_TRUE(testing::CompareMatrices(a.transition, b.transition, 0.0));
  EXPECT_TRUE(testing::CompareMatrices(a.duration_mean, b.duration_mean, 0.0));
  EXPECT_EQ(a.training.log_likelihood, b.training.log_likelihood);
  // k-means itself is deterministic for a seed
  Eigen::MatrixXd centers_a, centers_b;
  const Eigen::MatrixXd data = demos[0].pose.transpose();
  EXPECT_EQ(KMeans(data, 3, 9, 50, &centers_a), KMeans(data, 3, 9, 50, &centers_b));
  EXPECT_TRUE(testing::CompareMatrices(centers_a, centers_b, 0.0));
}

TEST(LearnTest, PhaseInputLayout) {
  const std::vector<Demonstration> demos = SyntheticDemos(3, 93);
  LearnOptions options;
  options.num_states = 3;
  options.phase_input = true;
  const TpHsmm m = LearnTpHsmm(demos, options);
  EXPECT_EQ(m.dim, 8);
  EXPECT_EQ(m.input_dim, 1);
  EXPECT_EQ(m.variable_names.front(), "s");
  EXPECT_TRUE(m.training.phase_input);
  // the states are ordered along the phase
  EXPECT_LT(m.mu[0][0](0), m.mu[0][1](0));
  EXPECT_LT(m.mu[0][1](0), m.mu[0][2](0));
}

TEST(LearnTest, LogisticPhase) {
  EXPECT_EQ(LogisticPhase(0.0, 8.0), 0.0);
  EXPECT_NEAR(LogisticPhase(1.0, 8.0), 1.0, 1e-15);
  EXPECT_NEAR(LogisticPhase(0.5, 8.0), 0.5, 1e-15);
  // slower than the ramp at the ends, faster in the middle
  EXPECT_LT(LogisticPhase(0.05, 8.0), 0.05);
  EXPECT_GT(LogisticPhase(0.6, 8.0) - LogisticPhase(0.4, 8.0), 0.2);
  EXPECT_NEAR(LogisticPhase(0.3, 0.0), 0.3, 1e-15);
}

TEST(LearnTest, ParameterCountOfThePaper) {
  TpHsmm m;
  m.num_states = 7;
  m.num_frames = 2;
  m.dim = 14;
  EXPECT_EQ(m.ParameterCount(), 1736);
  m.num_states = 2;
  m.num_frames = 1;
  EXPECT_EQ(m.ParameterCount(), 248);
}

/// A model of any dimension D with random means and covariances (TpLogEmission reads only these).
TpHsmm RandomGaussians(int K, int P, int D, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  TpHsmm m;
  m.num_states = K;
  m.num_frames = P;
  m.dim = D;
  m.mu.assign(P, std::vector<Eigen::VectorXd>(K));
  m.sigma.assign(P, std::vector<Eigen::MatrixXd>(K));
  for (int j = 0; j < P; ++j) {
    for (int i = 0; i < K; ++i) {
      m.mu[j][i] = Eigen::VectorXd::NullaryExpr(D, [&] { return n(rng); });
      m.sigma[j][i] = test::RandomSpd(D, 0.2, rng, 0.1);
    }
  }
  return m;
}

// The emissions' kernel (samples across SIMD lanes, unrolled for D = 14 and 8, a loop for other D,
// a partial last block when N is not a multiple of 4) against each sample's density.
TEST(LearnTest, TpLogEmissionEqualsTheDensityOfEachSample) {
  // round-off of a D-term triangular product and a D-term sum of squares, in another order than
  // the solve: ~D·1e-16 relative to the quadratic form, which dominates |log b|
  constexpr double kRelTol = 1e-13;
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const int D : {14, 8, 5}) {
    for (const int N : {1, 4, 11}) {
      const TpHsmm m = RandomGaussians(3, 2, D, rng);
      std::vector<Eigen::MatrixXd> local(2);
      for (Eigen::MatrixXd& x : local)
        x = Eigen::MatrixXd::NullaryExpr(D, N, [&] { return n(rng); });
      const Eigen::MatrixXd log_b = TpLogEmission(m, local);
      ASSERT_EQ(log_b.rows(), 3);
      ASSERT_EQ(log_b.cols(), N);
      for (int i = 0; i < 3; ++i) {
        for (int t = 0; t < N; ++t) {
          double direct = 0.0;
          for (int j = 0; j < 2; ++j) {
            direct += gauss::Gaussian(m.mu[j][i], m.sigma[j][i]).LogDensity(local[j].col(t));
          }
          EXPECT_NEAR(log_b(i, t), direct, kRelTol * std::abs(direct))
              << "D " << D << " N " << N << " state " << i << " sample " << t;
        }
      }
    }
  }
}

TEST(LearnTest, ViterbiOnAKnownChain) {
  // two states, emissions clearly favour 0 then 1; a left-right chain
  Eigen::MatrixXd L(2, 5);
  L << -1, -1, -5, -5, -5,  //
      -5, -5, -1, -1, -1;
  Eigen::Matrix2d A;
  A << 0.8, 0.2, 0.0, 1.0;
  Eigen::VectorXi expected(5);
  expected << 0, 0, 1, 1, 1;
  EXPECT_EQ(Viterbi(L, Eigen::Vector2d(1.0, 0.0), A), expected);
}

TEST(LearnTest, ErrorsNameTheDemonstration) {
  std::vector<Demonstration> demos = SyntheticDemos(2, 94);
  LearnOptions options;
  options.num_states = 3;
  auto expect_message = [&](const std::vector<Demonstration>& d, const LearnOptions& o,
                            const std::string& message) {
    try {
      LearnTpHsmm(d, o);
      FAIL() << "expected std::invalid_argument: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_message({}, options, "LearnTpHsmm(): no demonstrations");
  LearnOptions bad = options;
  bad.reg_absolute = 0.0;
  expect_message(
      demos, bad,
      "LearnTpHsmm(): reg_absolute must be > 0 (it keeps covariances positive definite)");
  bad = options;
  bad.num_states = 0;
  expect_message(demos, bad, "LearnTpHsmm(): num_states is 0, expected >= 1");
  std::vector<Demonstration> wrong = demos;
  wrong[1].pose.conservativeResize(Eigen::NoChange, 6);
  expect_message(wrong, options,
                 "LearnTpHsmm(): synthetic_2: pose is " + std::to_string(wrong[1].pose.rows()) +
                     "x6, expected Nx7 (x y z qw qx qy qz)");
  wrong = demos;
  wrong[0].t(3) = wrong[0].t(2);
  expect_message(wrong, options,
                 "LearnTpHsmm(): synthetic_1: time is not strictly increasing at sample 4");
  wrong = demos;
  wrong[1].frames.push_back(core::Pose());
  expect_message(wrong, options,
                 "LearnTpHsmm(): synthetic_2: 2 task frames, expected 1 as in synthetic_1");
}

// EM never lowers the likelihood; a regularisation that dominates the states' spread (λ = 1 on
// data of a few cm) breaks that guarantee, and EM must say so instead of calling it convergence
TEST(LearnTest, LikelihoodDecreaseIsReported) {
  LearnOptions options;
  options.num_states = 5;
  options.reg_absolute = 1.0;
  options.max_iterations = 60;
  options.tolerance = 0.0;
  LearnReport report;
  LearnTpHsmm(SyntheticDemos(3, 91), options, &report);
  ASSERT_EQ(report.stop, EmStop::kLikelihoodDecreased);
  EXPECT_FALSE(report.converged);
  const std::vector<double>& ll = report.log_likelihood;
  ASSERT_GE(ll.size(), 2u);
  const double fall = ll[ll.size() - 2] - ll.back();
  EXPECT_DOUBLE_EQ(report.likelihood_decrease, fall);
  EXPECT_GT(fall, 1e-6 * std::abs(ll.back()));  // far beyond the 1e-10 round-off allowance
  EXPECT_LT(static_cast<int>(ll.size()) - 1, options.max_iterations);  // it stopped there
  // the same data with the default regularisation rises to convergence
  LearnOptions normal;
  normal.num_states = 5;
  LearnTpHsmm(SyntheticDemos(3, 91), normal, &report);
  EXPECT_NE(report.stop, EmStop::kLikelihoodDecreased);
}

// a sample that jumped far from all others leaves no usable Gaussian: bad data (exit 65) naming the
// demonstration and the sample, not an internal error
TEST(LearnTest, AJumpInTheDataIsADataErrorNamingTheSample) {
  const std::vector<Demonstration> demos = SyntheticDemos(2, 94);
  LearnOptions options;
  options.num_states = 3;
  for (double jump : {1e100, 1e160}) {  // a blown-up covariance; an infinite regularisation
    std::vector<Demonstration> bad = demos;
    bad[1].pose(40, 0) = jump;
    try {
      LearnTpHsmm(bad, options);
      FAIL() << "expected a FileFormatError for a jump to " << jump;
    } catch (const core::FileFormatError& e) {
      EXPECT_EQ(e.code(), core::ExitCode::kDataError);
      EXPECT_EQ(e.file(), "synthetic_2");
      EXPECT_EQ(e.place(), "sample 41");
      EXPECT_NE(e.problem().find("jumps or outliers"), std::string::npos) << e.problem();
    }
  }
}

}  // namespace
}  // namespace teleassist::hsmm
