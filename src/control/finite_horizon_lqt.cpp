#include "teleassist/control/finite_horizon_lqt.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "checks.hpp"

namespace teleassist::control {
namespace {

// In-place symmetrisation without an aliasing temporary.
void Symmetrize(Eigen::MatrixXd& X) {
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < X.cols(); ++j) {
      const double m = 0.5 * (X(i, j) + X(j, i));
      X(i, j) = m;
      X(j, i) = m;
    }
  }
}

// S⁻¹ of a small symmetric positive definite S by its Cholesky factor: S = L Lᵀ, M = L⁻¹,
// S⁻¹ = Mᵀ M. Plain loops on fixed N (the compiler unrolls them); S is positive definite by
// construction (R = r·I with r > 0 plus BᵀPB with P positive semi-definite).
// Full unrolling of the triangular loops below (gcc does not unroll them by itself): 2.6x fewer
// instructions for N = 6.
#if defined(__GNUC__) && !defined(__clang__)
#define TELEASSIST_UNROLL _Pragma("GCC unroll 8")
#else
#define TELEASSIST_UNROLL
#endif

template <int N>
bool SpdInverse(const Eigen::Matrix<double, N, N>& S, Eigen::Matrix<double, N, N>* S_inv) {
  double L[N][N] = {}, M[N][N] = {};
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    double d = S(j, j);
    TELEASSIST_UNROLL
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    if (!(d > 0.0)) return false;  // not positive definite (or NaN)
    const double ljj = std::sqrt(d), inv = 1.0 / ljj;
    L[j][j] = ljj;
    TELEASSIST_UNROLL
    for (int i = j + 1; i < N; ++i) {
      double v = S(i, j);
      TELEASSIST_UNROLL
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v * inv;
    }
  }
  // M = L⁻¹ (lower triangular), column by column
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    M[j][j] = 1.0 / L[j][j];
    TELEASSIST_UNROLL
    for (int i = j + 1; i < N; ++i) {
      double v = 0.0;
      TELEASSIST_UNROLL
      for (int k = j; k < i; ++k) v -= L[i][k] * M[k][j];
      M[i][j] = v / L[i][i];
    }
  }
  // S⁻¹(i, j) = Σ_{k >= max(i, j)} M[k][i] M[k][j]
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    TELEASSIST_UNROLL
    for (int i = j; i < N; ++i) {
      double v = 0.0;
      TELEASSIST_UNROLL
      for (int k = i; k < N; ++k) v += M[k][i] * M[k][j];
      (*S_inv)(i, j) = v;
      (*S_inv)(j, i) = v;
    }
  }
  return true;
}

}  // namespace

FiniteHorizonLqt::FiniteHorizonLqt(int horizon, int dim, double dt, double r) {
  Reset(horizon, dim, dt, r);
}

void FiniteHorizonLqt::Reset(int horizon, int dim, double dt, double r) {
  if (horizon < 2) {
    throw std::invalid_argument("FiniteHorizonLqt::Reset(): horizon must be >= 2 steps, got " +
                                std::to_string(horizon));
  }
  detail::RequirePositive("FiniteHorizonLqt::Reset()", "r", r);
  sys_ = MakeDoubleIntegrator(dim, dt);  // checks dim and dt
  horizon_ = horizon;
  dim_ = dim;
  dt_ = dt;
  r_ = r;
  const int n = dim, n2 = 2 * dim;
  mu_.assign(horizon, Eigen::VectorXd::Zero(n));
  Lambda_.assign(horizon, Eigen::MatrixXd::Identity(n, n));
  K_.assign(horizon, Eigen::MatrixXd::Zero(n, n2));
  k_.assign(horizon, Eigen::VectorXd::Zero(n));
  P_.setZero(n2, n2);
  P_next_.setZero(n2, n2);
  PB_.setZero(n2, n);
  S_.setZero(n, n);
  BtPA_.setZero(n, n2);
  k_tmp_.setZero(n);
  p_.setZero(n2);
  p_next_.setZero(n2);
  llt_n_ = Eigen::LLT<Eigen::MatrixXd>(n);
  llt_n_.compute(Eigen::MatrixXd::Identity(n, n));
}

void FiniteHorizonLqt::SetReference(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  static constexpr const char* kFn = "FiniteHorizonLqt::SetReference()";
  if (t < 0 || t >= horizon_) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                " outside the horizon [0, " + std::to_string(horizon_) + ")");
  }
  detail::RequireShape(kFn, "mu", mu.rows(), mu.cols(), dim_, 1);
  detail::RequireShape(kFn, "Sigma", Sigma.rows(), Sigma.cols(), dim_, dim_);
  if (!mu.allFinite() || !Sigma.allFinite()) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": mean or covariance is not finite");
  }
  if (SetPrecisionFixed(t, Sigma)) {
    mu_[t] = mu;
    return;
  }
  llt_n_.compute(Sigma);
  if (llt_n_.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": covariance is not positive definite");
  }
  // Q_t position block Σ⁻¹ by Cholesky solves against the identity
  Lambda_[t].setIdentity();
  llt_n_.solveInPlace(Lambda_[t]);
  Symmetrize(Lambda_[t]);
  mu_[t] = mu;
}

template <int N>
bool FiniteHorizonLqt::SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  using MatN = Eigen::Matrix<double, N, N>;
  const MatN S = 0.5 * (Sigma + Sigma.transpose());
  MatN S_inv;
  if (!SpdInverse<N>(S, &S_inv)) {
    throw std::invalid_argument("FiniteHorizonLqt::SetReference(): step " + std::to_string(t) +
                                ": covariance is not positive definite");
  }
  Eigen::Map<MatN>(Lambda_[t].data()) = S_inv;  // exactly symmetric by construction
  return true;
}

bool FiniteHorizonLqt::SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  switch (dim_) {
    case 1:
      return SetPrecisionFixed<1>(t, Sigma);
    case 2:
      return SetPrecisionFixed<2>(t, Sigma);
    case 3:
      return SetPrecisionFixed<3>(t, Sigma);
    case 6:
      return SetPrecisionFixed<6>(t, Sigma);
    default:
      return false;
  }
}

void FiniteHorizonLqt::SetReferencePrecision(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                                             const Eigen::Ref<const Eigen::MatrixXd>& Lambda) {
  static constexpr const char* kFn = "FiniteHorizonLqt::SetReferencePrecision()";
  if (t < 0 || t >= horizon_) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                " outside the horizon [0, " + std::to_string(horizon_) + ")");
  }
  detail::RequireShape(kFn, "mu", mu.rows(), mu.cols(), dim_, 1);
  detail::RequireShape(kFn, "Lambda", Lambda.rows(), Lambda.cols(), dim_, dim_);
  if (!mu.allFinite() || !Lambda.allFinite()) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": mean or precision is not finite");
  }
  Lambda_[t] = Lambda;
  Symmetrize(Lambda_[t]);
  mu_[t] = mu;
}

void FiniteHorizonLqt::Solve() {
  switch (dim_) {
    case 1:
      return SolveFixed<1>();
    case 2:
      return SolveFixed<2>();
    case 3:
      return SolveFixed<3>();
    case 6:
      return SolveFixed<6>();
    default:
      return SolveDynamic();
  }
}

// The recursion of the file comment on fixed-size n×n blocks (stack storage, unrolled products).
// With P = [[X, Y], [Yᵀ, Z]] (X, Z symmetric) and a = h²/2:
//   PB = P B = [aX + hY; aYᵀ + hZ],  S_t = R + aPB₁ + hPB₂
//   G = BᵀPA = [G₁, G₂] = [PB₁ᵀ, hPB₁ᵀ + PB₂ᵀ],  K_t = S⁻¹G = [K₁, K₂]
//   X' = X − G₁ᵀK₁ + Λ_t,  Y' = hX + Y − G₁ᵀK₂,  Z' = h²X + h(Y + Yᵀ) + Z − G₂ᵀK₂
//   k_t = S⁻¹ Bᵀp,  p' = Aᵀp − Gᵀ k_t + Λ_t μ_t   (K_tᵀ Bᵀp = Gᵀ S⁻¹ Bᵀp)
// A and B never appear as matrices: the double integrator is the same on every axis, so their
// products are the scalar blends above; S⁻¹ is formed once (Cholesky) and the rest are small
// dense products that vectorise, instead of triangular solves on 2n right-hand sides.
template <int N>
void FiniteHorizonLqt::SolveFixed() {
  using MatN = Eigen::Matrix<double, N, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  using Gain = Eigen::Matrix<double, N, 2 * N>;
  const int T = horizon_;
  const double h = dt_, a = 0.5 * dt_ * dt_, hh = dt_ * dt_;
  MatN X = Eigen::Map<const MatN>(Lambda_[T - 1].data());
  MatN Y = MatN::Zero(), Z = MatN::Zero();
  VecN p1 = X * Eigen::Map<const VecN>(mu_[T - 1].data()), p2 = VecN::Zero();
  K_[T - 1].setZero();
  k_[T - 1].setZero();
  MatN G1, G2, PB2t, YYt, S, S_inv, X_next;
  VecN b;
  for (int t = T - 2; t >= 0; --t) {
    // G₁ = PB₁ᵀ = aX + hYᵀ, PB₂ᵀ = aY + hZ, G₂ = hG₁ + PB₂ᵀ, and
    // S = R + aG₁ + hPB₂ᵀ = R + a²X + ah(Y + Yᵀ) + h²Z, exactly symmetric in this form
    YYt = Y + Y.transpose();
    G1 = a * X + h * Y.transpose();
    PB2t = a * Y + h * Z;
    G2 = h * G1 + PB2t;
    S = (a * a) * X + (a * h) * YYt + hh * Z;
    S.diagonal().array() += r_;
    SpdInverse<N>(S, &S_inv);  // S >= r·I: always succeeds
    Eigen::Map<Gain> K(K_[t].data());
    K.template leftCols<N>().noalias() = S_inv.lazyProduct(G1);
    K.template rightCols<N>().noalias() = S_inv.lazyProduct(G2);
    b = a * p1 + h * p2;
    Eigen::Map<VecN> k(k_[t].data());
    k.noalias() = S_inv * b;
    // p' = Aᵀp − Gᵀ k + Λ μ
    const Eigen::Map<const MatN> Lambda(Lambda_[t].data());
    const VecN g1 = G1.transpose() * k;
    const VecN g2 = G2.transpose() * k;
    p2 += h * p1 - g2;
    p1 -= g1;
    p1.noalias() += Lambda * Eigen::Map<const VecN>(mu_[t].data());
    // P' = AᵀPA − GᵀK + Q (Y' from the old X before X is overwritten)
    X_next = X + Lambda;
    X_next.noalias() -= G1.transpose().lazyProduct(K.template leftCols<N>());
    Z += hh * X + h * YYt;
    Z.noalias() -= G2.transpose().lazyProduct(K.template rightCols<N>());
    Y += h * X;
    Y.noalias() -= G1.transpose().lazyProduct(K.template rightCols<N>());
    X = 0.5 * (X_next + X_next.transpose());
    Z = (0.5 * (Z + Z.transpose())).eval();
  }
}

void FiniteHorizonLqt::SolveDynamic() {
  const int n = dim_;
  const int T = horizon_;
  const double h = dt_, a = 0.5 * dt_ * dt_;
  // terminal cost-to-go: P_{T−1} = Q_{T−1}, p_{T−1} = Q_{T−1} μ̄_{T−1}
  P_.setZero();
  P_.topLeftCorner(n, n) = Lambda_[T - 1];
  p_.setZero();
  p_.head(n).noalias() = Lambda_[T - 1] * mu_[T - 1];
  K_[T - 1].setZero();
  k_[T - 1].setZero();
  // The recursion of the file comment, written on n×n blocks so that A = [[I, hI], [0, I]] and
  // B = [[aI], [hI]] (a = h²/2) cost O(n²) instead of dense 2n×2n products.
  for (int t = T - 2; t >= 0; --t) {
    const Eigen::Ref<const Eigen::MatrixXd> P11 = P_.topLeftCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P12 = P_.topRightCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P21 = P_.bottomLeftCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P22 = P_.bottomRightCorner(n, n);
    // PB = P B (2n×n)
    PB_.topRows(n) = a * P11 + h * P12;
    PB_.bottomRows(n) = a * P21 + h * P22;
    // S_t = R + Bᵀ P B
    S_ = a * PB_.topRows(n) + h * PB_.bottomRows(n);
    S_.diagonal().array() += r_;
    Symmetrize(S_);
    llt_n_.compute(S_);
    // G = Bᵀ P A = (PB)ᵀ A = [(PB)_1ᵀ, h (PB)_1ᵀ + (PB)_2ᵀ]  (n×2n)
    BtPA_.leftCols(n) = PB_.topRows(n).transpose();
    BtPA_.rightCols(n) = h * PB_.topRows(n).transpose() + PB_.bottomRows(n).transpose();
    // K_t = S⁻¹ G, k_t = S⁻¹ Bᵀ p
    K_[t] = BtPA_;
    llt_n_.solveInPlace(K_[t]);
    k_[t] = a * p_.head(n) + h * p_.tail(n);
    llt_n_.solveInPlace(k_[t]);
    // P_t = Q_t + AᵀPA − Gᵀ K_t (= Q_t + AᵀP(A − BK_t)), AᵀPA by blocks
    Eigen::Ref<Eigen::MatrixXd> N11 = P_next_.topLeftCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N12 = P_next_.topRightCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N21 = P_next_.bottomLeftCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N22 = P_next_.bottomRightCorner(n, n);
    N11 = P11;
    N12 = h * P11 + P12;
    N21 = h * P11 + P21;
    N22 = (h * h) * P11 + h * (P12 + P21) + P22;
    P_next_.noalias() -= BtPA_.transpose().lazyProduct(K_[t]);  // small: no GEMM blocking
    N11 += Lambda_[t];
    Symmetrize(P_next_);
    // p_t = Q_t μ̄_t + (A − B K_t)ᵀ p = Q_t μ̄_t + Aᵀp − K_tᵀ (Bᵀp)
    p_next_.head(n) = p_.head(n);
    p_next_.tail(n) = h * p_.head(n) + p_.tail(n);
    k_tmp_ = a * p_.head(n) + h * p_.tail(n);
    p_next_.noalias() -= K_[t].transpose() * k_tmp_;
    p_next_.head(n).noalias() += Lambda_[t] * mu_[t];
    std::swap(P_, P_next_);
    std::swap(p_, p_next_);
  }
}

void FiniteHorizonLqt::Control(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = -K_[t] * x;
  u += k_[t];
}

void FiniteHorizonLqt::Rollout(const Eigen::Ref<const Eigen::VectorXd>& x0, Eigen::MatrixXd* states,
                               Eigen::MatrixXd* inputs) const {
  detail::RequireShape("FiniteHorizonLqt::Rollout()", "x0", x0.rows(), x0.cols(), 2 * dim_, 1);
  states->resize(2 * dim_, horizon_);
  inputs->resize(dim_, horizon_);
  states->col(0) = x0;
  for (int t = 0; t < horizon_; ++t) {
    Control(t, states->col(t), inputs->col(t));
    if (t + 1 < horizon_) {
      states->col(t + 1).noalias() = sys_.A * states->col(t);
      states->col(t + 1).noalias() += sys_.B * inputs->col(t);
    }
  }
}

double FiniteHorizonLqt::Cost(const Eigen::Ref<const Eigen::MatrixXd>& states,
                              const Eigen::Ref<const Eigen::MatrixXd>& inputs) const {
  static constexpr const char* kFn = "FiniteHorizonLqt::Cost()";
  detail::RequireShape(kFn, "states", states.rows(), states.cols(), 2 * dim_, horizon_);
  if (inputs.rows() != dim_ || (inputs.cols() != horizon_ && inputs.cols() != horizon_ - 1)) {
    throw std::invalid_argument(
        std::string(kFn) + ": inputs is " + detail::Shape(inputs.rows(), inputs.cols()) +
        ", expected " + detail::Shape(dim_, horizon_) + " or " + detail::Shape(dim_, horizon_ - 1));
  }
  double cost = 0.0;
  for (int t = 0; t < horizon_; ++t) {
    const Eigen::VectorXd e = states.col(t).head(dim_) - mu_[t];
    cost += e.dot(Lambda_[t] * e);
  }
  for (int t = 0; t + 1 < horizon_; ++t) cost += r_ * inputs.col(t).squaredNorm();
  return cost;
}

}  // namespace teleassist::control
