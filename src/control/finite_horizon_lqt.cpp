#include "teleassist/control/finite_horizon_lqt.hpp"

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
