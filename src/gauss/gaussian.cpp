#include "teleassist/gauss/gaussian.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace teleassist::gauss {
namespace {

std::string SizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

}  // namespace

void Symmetrize(Eigen::Ref<Eigen::MatrixXd> M) {
  const Eigen::Index n = M.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = c + 1; r < n; ++r) {
      const double v = 0.5 * (M(r, c) + M(c, r));
      M(r, c) = v;
      M(c, r) = v;
    }
  }
}

double LogNormalizer(int dim) { return -0.5 * dim * std::log(2.0 * std::numbers::pi); }

Gaussian::Gaussian(const Eigen::Ref<const Eigen::VectorXd>& mean,
                   const Eigen::Ref<const Eigen::MatrixXd>& covariance, const std::string& what)
    : mean_(mean), covariance_(covariance) {
  if (mean_.size() == 0) throw std::invalid_argument(what + " mean is empty");
  if (covariance_.rows() != mean_.size() || covariance_.cols() != mean_.size()) {
    throw std::invalid_argument(what + " covariance is " +
                                SizeText(covariance_.rows(), covariance_.cols()) + ", expected " +
                                SizeText(mean_.size(), mean_.size()) + " to match the mean");
  }
  if (!mean_.allFinite()) throw std::invalid_argument(what + " mean has a non-finite entry");
  if (!covariance_.allFinite()) {
    throw std::invalid_argument(what + " covariance has a non-finite entry");
  }
  Symmetrize(covariance_);
  llt_.compute(covariance_);
  if (llt_.info() != Eigen::Success || !(llt_.matrixLLT().diagonal().array() > 0.0).all()) {
    throw std::invalid_argument(what + " covariance is not positive definite");
  }
  log_det_ = 2.0 * llt_.matrixLLT().diagonal().array().log().sum();
}

double Gaussian::SquaredMahalanobis(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != mean_.size()) {
    throw std::invalid_argument("Gaussian::LogDensity(): x has " + std::to_string(x.size()) +
                                " entries, expected " + std::to_string(mean_.size()));
  }
  Eigen::VectorXd r = x - mean_;
  llt_.matrixL().solveInPlace(r);
  return r.squaredNorm();
}

double Gaussian::LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return LogNormalizer(dim()) - 0.5 * (log_det_ + SquaredMahalanobis(x));
}

Eigen::MatrixXd Gaussian::Precision() const {
  Eigen::MatrixXd P = llt_.solve(Eigen::MatrixXd::Identity(dim(), dim()));
  Symmetrize(P);
  return P;
}

Gaussian LinearTransform(const Gaussian& g, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b) {
  if (A.cols() != g.dim() || A.rows() != b.size() || A.rows() == 0) {
    throw std::invalid_argument("LinearTransform(): A is " + SizeText(A.rows(), A.cols()) +
                                " and b has " + std::to_string(b.size()) + " entries, expected " +
                                "Mx" + std::to_string(g.dim()) + " and M (M >= 1)");
  }
  // Eq. (2): N(A μ + b, A Σ Aᵀ)
  Eigen::VectorXd mean = b;
  mean.noalias() += A * g.mean();
  Eigen::MatrixXd AS = A * g.covariance();
  Eigen::MatrixXd cov(A.rows(), A.rows());
  cov.noalias() = AS * A.transpose();
  return Gaussian(mean, cov, "LinearTransform(): the result");
}

namespace {

// Eq. (3) on validated factors.
Gaussian ProductOf(const std::vector<const Gaussian*>& factors) {
  const int d = factors.front()->dim();
  Eigen::MatrixXd precision = Eigen::MatrixXd::Zero(d, d);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(d);
  for (const Gaussian* g : factors) {
    // Σ_j⁻¹ and Σ_j⁻¹ μ_j from the factor's Cholesky
    precision += g->Precision();
    eta += g->llt().solve(g->mean());
  }
  Symmetrize(precision);
  Eigen::LLT<Eigen::MatrixXd> llt(precision);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("Product(): the summed precision is not positive definite");
  }
  Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(d, d));
  Eigen::VectorXd mean = llt.solve(eta);
  return Gaussian(mean, cov, "Product(): the result");
}

}  // namespace

Gaussian Product(const std::vector<Gaussian>& factors) {
  if (factors.empty()) throw std::invalid_argument("Product(): no factors");
  std::vector<const Gaussian*> ptrs;
  for (size_t k = 0; k < factors.size(); ++k) {
    if (factors[k].dim() != factors.front().dim()) {
      throw std::invalid_argument("Product(): factor " + std::to_string(k + 1) + " has dimension " +
                                  std::to_string(factors[k].dim()) + ", expected " +
                                  std::to_string(factors.front().dim()) + " as factor 1");
    }
    ptrs.push_back(&factors[k]);
  }
  return ProductOf(ptrs);
}

Gaussian Product(const std::vector<Eigen::VectorXd>& means,
                 const std::vector<Eigen::MatrixXd>& covariances) {
  if (means.empty()) throw std::invalid_argument("Product(): no factors");
  if (means.size() != covariances.size()) {
    throw std::invalid_argument("Product(): " + std::to_string(means.size()) + " means but " +
                                std::to_string(covariances.size()) + " covariances");
  }
  std::vector<Gaussian> factors;
  factors.reserve(means.size());
  for (size_t k = 0; k < means.size(); ++k) {
    factors.emplace_back(means[k], covariances[k], "Product(): factor " + std::to_string(k + 1));
  }
  return Product(factors);
}

Gaussian Condition(const Gaussian& g, int input_dim,
                   const Eigen::Ref<const Eigen::VectorXd>& input) {
  const int d = g.dim();
  if (input_dim < 1 || input_dim >= d) {
    throw std::invalid_argument("Condition(): input_dim is " + std::to_string(input_dim) +
                                ", expected 1.." + std::to_string(d - 1) + " for a " +
                                std::to_string(d) + "-D Gaussian");
  }
  if (input.size() != input_dim) {
    throw std::invalid_argument("Condition(): input has " + std::to_string(input.size()) +
                                " entries, expected " + std::to_string(input_dim));
  }
  const int out = d - input_dim;
  const Eigen::MatrixXd& S = g.covariance();
  Eigen::LLT<Eigen::MatrixXd> llt_in(S.topLeftCorner(input_dim, input_dim));
  if (llt_in.info() != Eigen::Success) {
    throw std::invalid_argument("Condition(): the input block is not positive definite");
  }
  // Eq. (8): μ_O + Σ_OI Σ_II⁻¹ (x_I − μ_I)
  Eigen::VectorXd w = llt_in.solve(input - g.mean().head(input_dim));
  Eigen::VectorXd mean = g.mean().tail(out);
  mean.noalias() += S.bottomLeftCorner(out, input_dim) * w;
  // Eq. (9): Σ_OO − Σ_OI Σ_II⁻¹ Σ_IO
  Eigen::MatrixXd W = llt_in.solve(S.topRightCorner(input_dim, out));
  Eigen::MatrixXd cov = S.bottomRightCorner(out, out);
  cov.noalias() -= S.bottomLeftCorner(out, input_dim) * W;
  return Gaussian(mean, cov, "Condition(): the conditional");
}

Gaussian Marginal(const Gaussian& g, int start, int size) {
  if (start < 0 || size < 1 || start + size > g.dim()) {
    throw std::invalid_argument("Marginal(): block [" + std::to_string(start) + ", " +
                                std::to_string(start + size) + ") is outside 0.." +
                                std::to_string(g.dim()));
  }
  return Gaussian(g.mean().segment(start, size), g.covariance().block(start, start, size, size),
                  "Marginal()");
}

}  // namespace teleassist::gauss
