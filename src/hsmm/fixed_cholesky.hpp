#pragma once
/// @file
/// Cholesky factorisation and triangular solves of compile-time size, for the GMR query's 7×7
/// blocks. Eigen's LLT of a fixed-size matrix still solves a matrix right-hand side through its
/// general blocked kernel (packing and blocking for 7 columns: ~10k instructions per product over
/// two frames). Same algorithm as Eigen's unblocked LLT (column by column), so results agree to
/// round-off. The loops are unrolled (`#pragma GCC unroll`): left rolled, their variable bounds
/// cost more than their arithmetic. Internal to hsmm.

#include <Eigen/Core>
#include <cmath>

namespace teleassist::hsmm::detail {

/// L Lᵀ = A for a symmetric N×N A (only its lower triangle is read), with the reciprocals of L's
/// diagonal kept for the solves.
template <int N>
class FixedCholesky {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;

  /// @return false when A is not positive definite (a pivot ≤ 0 or not finite); L is then
  ///         unspecified.
  template <typename Derived>
  bool Compute(const Eigen::MatrixBase<Derived>& a) {
#pragma GCC unroll 8
    for (int j = 0; j < N; ++j) {
      double d = a(j, j);
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k);
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      const double ljj = std::sqrt(d);
      l_(j, j) = ljj;
      inv_diag_(j) = 1.0 / ljj;
#pragma GCC unroll 8
      for (int i = j + 1; i < N; ++i) {
        double s = a(i, j);
#pragma GCC unroll 8
        for (int k = 0; k < j; ++k) s -= l_(i, k) * l_(j, k);
        l_(i, j) = s * inv_diag_(j);
      }
    }
    return true;
  }

  /// b ← L⁻¹ b, column by column.
  template <typename Derived>
  void SolveLowerInPlace(Eigen::MatrixBase<Derived>& b) const {
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
#pragma GCC unroll 8
      for (int i = 0; i < N; ++i) {
        double s = b(i, c);
#pragma GCC unroll 8
        for (int k = 0; k < i; ++k) s -= l_(i, k) * b(k, c);
        b(i, c) = s * inv_diag_(i);
      }
    }
  }

  /// b ← L⁻ᵀ b, column by column.
  template <typename Derived>
  void SolveUpperInPlace(Eigen::MatrixBase<Derived>& b) const {
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
#pragma GCC unroll 8
      for (int i = N - 1; i >= 0; --i) {
        double s = b(i, c);
#pragma GCC unroll 8
        for (int k = i + 1; k < N; ++k) s -= l_(k, i) * b(k, c);
        b(i, c) = s * inv_diag_(i);
      }
    }
  }

  /// b ← A⁻¹ b.
  template <typename Derived>
  void SolveInPlace(Eigen::MatrixBase<Derived>& b) const {
    SolveLowerInPlace(b);
    SolveUpperInPlace(b);
  }

 private:
  Matrix l_ = Matrix::Zero();
  Eigen::Matrix<double, N, 1> inv_diag_ = Eigen::Matrix<double, N, 1>::Zero();
};

/// z ← L⁻¹ z for a lower-triangular L stored in the lower part of `lower` (as LLT::matrixLLT()),
/// with `inv_diag` the reciprocals of its diagonal.
template <int N, typename MatrixL, typename VectorD, typename Vector>
void SolveLowerFixed(const MatrixL& lower, const VectorD& inv_diag, Vector& z) {
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i) {
    double s = z(i);
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= lower(i, k) * z(k);
    z(i) = s * inv_diag(i);
  }
}

/// z ← L⁻ᵀ z for L as in SolveLowerFixed().
template <int N, typename MatrixL, typename VectorD, typename Vector>
void SolveUpperFixed(const MatrixL& lower, const VectorD& inv_diag, Vector& z) {
#pragma GCC unroll 8
  for (int i = N - 1; i >= 0; --i) {
    double s = z(i);
#pragma GCC unroll 8
    for (int k = i + 1; k < N; ++k) s -= lower(k, i) * z(k);
    z(i) = s * inv_diag(i);
  }
}

}  // namespace teleassist::hsmm::detail
