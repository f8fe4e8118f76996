#include "teleassist/control/double_integrator_lqr.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace teleassist::control {
namespace {

using Complex = std::complex<double>;

// Roots of x² − b x + c = 0 without cancellation: the larger-magnitude one first, the other by
// Vieta (x₁x₂ = c).
void QuadraticRoots(Complex b, Complex c, Complex* x1, Complex* x2) {
  const Complex s = std::sqrt(b * b - 4.0 * c);
  const Complex plus = 0.5 * (b + s), minus = 0.5 * (b - s);
  *x1 = std::abs(plus) >= std::abs(minus) ? plus : minus;
  *x2 = *x1 != 0.0 ? c / *x1 : Complex(0.0);
}

// The root d of d² − u d + u = 0 with |1 − d| < 1 (the stable pole z = 1 − d of its pair).
Complex StableD(Complex u) {
  Complex d1, d2;
  QuadraticRoots(u, u, &d1, &d2);
  return std::abs(1.0 - d1) < std::abs(1.0 - d2) ? d1 : d2;
}

}  // namespace

Eigen::Vector2d DoubleIntegratorLqr::ScalarGain(double rho, double dt) {
  if (!(rho > 0.0)) return Eigen::Vector2d::Zero();
  const double h = dt;
  // σ = ρ h⁴ / 4; u² − σu + 4σ = 0 (u = 2 − (z + 1/z))
  const double sigma = 0.25 * rho * h * h * h * h;
  Complex u1, u2;
  QuadraticRoots(Complex(sigma), Complex(4.0 * sigma), &u1, &u2);
  // one stable pole per u: d² − u d + u = 0 (d = 1 − z)
  const Complex d1 = StableD(u1), d2 = StableD(u2);
  // pole placement on the 2×2 closed loop: k_p = d₁d₂/h², k_v = (2(d₁ + d₂) − d₁d₂)/(2h)
  const Complex prod = d1 * d2, sum = d1 + d2;
  return Eigen::Vector2d(prod.real() / (h * h), (2.0 * sum - prod).real() / (2.0 * h));
}

DoubleIntegratorLqr::DoubleIntegratorLqr(int dim, double dt, double r) { Reset(dim, dt, r); }

void DoubleIntegratorLqr::Reset(int dim, double dt, double r) {
  if (dim < 1 || dim > kMaxDim) {
    throw std::invalid_argument("DoubleIntegratorLqr::Reset(): dim must be in [1, " +
                                std::to_string(kMaxDim) + "], got " + std::to_string(dim));
  }
  detail::RequirePositive("DoubleIntegratorLqr::Reset()", "dt", dt);
  detail::RequirePositive("DoubleIntegratorLqr::Reset()", "r", r);
  dim_ = dim;
  dt_ = dt;
  r_ = r;
  K_.setZero(dim, 2 * dim);
  W_.setZero(dim, dim);
  tmp_.setZero(dim, dim);
  kp_.setZero(dim);
  kv_.setZero(dim);
  eig_ = Eigen::SelfAdjointEigenSolver<MatrixN>(dim);
}

core::Status DoubleIntegratorLqr::Update(const Eigen::Ref<const Eigen::MatrixXd>& W) {
  if (dim_ == 0) return core::Status::kNotReset;
  if (W.rows() != dim_ || W.cols() != dim_) {
    K_.setZero();
    return core::Status::kSizeMismatch;
  }
  if (!W.allFinite()) {
    K_.setZero();
    return core::Status::kNotFinite;
  }
  // decouple: W = U diag(w) Uᵀ (the double integrator is the same on every axis)
  W_ = W;
  eig_.compute(W_);
  const VectorN& w = eig_.eigenvalues();
  const double scale = w.cwiseAbs().maxCoeff();
  if (eig_.info() != Eigen::Success || w.minCoeff() < -1e-12 * scale) {
    K_.setZero();
    return core::Status::kNotPositiveDefinite;
  }
  for (int i = 0; i < dim_; ++i) {
    const Eigen::Vector2d k = ScalarGain(std::max(w(i), 0.0) / r_, dt_);
    kp_(i) = k(0);
    kv_(i) = k(1);
  }
  // K = [U diag(k_p) Uᵀ, U diag(k_v) Uᵀ]
  const MatrixN& U = eig_.eigenvectors();
  tmp_.noalias() = U * kp_.asDiagonal();
  K_.leftCols(dim_).noalias() = tmp_ * U.transpose();
  tmp_.noalias() = U * kv_.asDiagonal();
  K_.rightCols(dim_).noalias() = tmp_ * U.transpose();
  return core::Status::kOk;
}

}  // namespace teleassist::control
