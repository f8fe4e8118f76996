// EM's internal kernels (src/hsmm: sample_lanes, weighted_moments) against direct formulas, on
// every dimension path: D = 14 and 8 (unrolled, cloned) and an odd D (generic, a zero column in
// the last row of tiles), with sample counts that leave partial blocks.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "sample_lanes.hpp"
#include "weighted_moments.hpp"

namespace teleassist::hsmm::detail {
namespace {

TEST(KernelsTest, SampleColumnsAreAlignedAndPadded) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const int N : {1, 7, 64, 203}) {
    const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(5, N, [&] { return n(rng); });
    const SampleColumns columns(x);
    ASSERT_EQ(columns.samples(), N);
    ASSERT_EQ(columns.dim(), 5);
    for (int c = 0; c < 5; ++c) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(columns.column(c)) % 64, 0u) << "column " << c;
      for (int k = 0; k < N; ++k) ASSERT_EQ(columns.column(c)[k], x(c, k));
      for (int k = N; k % kLanes != 0; ++k) ASSERT_EQ(columns.column(c)[k], 0.0);
    }
  }
}

TEST(KernelsTest, WeightedMomentsOverTheSamplesAboveTheCut) {
  // the kernel sums in lanes, the reference in sample order: round-off of sums of ~40 terms
  constexpr double kRelTol = 1e-13;
  constexpr double kCut = 1e-3;
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MomentsScratch scratch;  // reused across sizes, as EM does
  for (const int D : {14, 8, 5}) {
    for (const int N : {3, 41}) {
      const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(D, N, [&] { return 2.0 + n(rng); });
      // every third sample below the cut: it must not count
      Eigen::VectorXd w(N);
      for (int k = 0; k < N; ++k) w(k) = k % 3 == 1 ? 0.5 * kCut * u(rng) : 0.1 + u(rng);
      const double total = w.sum();
      Eigen::VectorXd mu_ref = Eigen::VectorXd::Zero(D);
      for (int k = 0; k < N; ++k) {
        if (w(k) > kCut) mu_ref += w(k) * x.col(k);
      }
      mu_ref /= total;
      Eigen::MatrixXd s_ref = Eigen::MatrixXd::Zero(D, D);
      for (int k = 0; k < N; ++k) {
        if (w(k) > kCut) s_ref += w(k) * (x.col(k) - mu_ref) * (x.col(k) - mu_ref).transpose();
      }
      Eigen::VectorXd mu;
      Eigen::MatrixXd s;
      WeightedMoments(SampleColumns(x), w, kCut, total, &scratch, &mu, &s);
      ASSERT_EQ(mu.size(), D);
      ASSERT_EQ(s.rows(), D);
      ASSERT_EQ(s.cols(), D);
      EXPECT_LE((mu - mu_ref).cwiseAbs().maxCoeff(), kRelTol * mu_ref.cwiseAbs().maxCoeff())
          << "D " << D << " N " << N;
      EXPECT_LE((s - s_ref).cwiseAbs().maxCoeff(), kRelTol * s_ref.cwiseAbs().maxCoeff())
          << "D " << D << " N " << N;
      EXPECT_EQ(s, s.transpose()) << "D " << D << " N " << N;
    }
  }
}

}  // namespace
}  // namespace teleassist::hsmm::detail
