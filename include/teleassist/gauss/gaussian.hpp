#pragma once
/// @file
/// Multivariate Gaussians N(μ, Σ) with a cached Cholesky factor, and the three operations the
/// generative model is built from: linear transformation (paper Eq. 2), product (Eq. 3) and
/// conditioning on a leading block (Eq. 8–9). Densities go through the Cholesky factor, never
/// through an explicit inverse; every covariance returned is re-symmetrised.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace teleassist::gauss {

/// A D-dimensional Gaussian N(μ, Σ), Σ symmetric positive definite.
///
/// The Cholesky factor L (Σ = L Lᵀ) and log|Σ| are computed once at construction.
class Gaussian {
 public:
  /// @param mean μ (D); @param covariance Σ (D×D), symmetrised as (Σ + Σᵀ)/2 before factorising.
  /// @param what names the Gaussian in error messages (e.g. "Product(): factor 2").
  /// @throws std::invalid_argument when D = 0, the sizes disagree, an entry is not finite or Σ is
  /// not
  ///         positive definite (`<what> covariance is not positive definite`).
  Gaussian(const Eigen::Ref<const Eigen::VectorXd>& mean,
           const Eigen::Ref<const Eigen::MatrixXd>& covariance,
           const std::string& what = "Gaussian()");

  int dim() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  /// Cholesky factorisation of Σ.
  const Eigen::LLT<Eigen::MatrixXd>& llt() const { return llt_; }
  /// log|Σ| = 2 Σ log L_kk.
  double log_det() const { return log_det_; }

  /// log N(x | μ, Σ) = −½ (D log 2π + log|Σ| + ‖L⁻¹(x − μ)‖²).
  /// @throws std::invalid_argument when x has the wrong size.
  double LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Squared Mahalanobis distance (x − μ)ᵀ Σ⁻¹ (x − μ). @throws std::invalid_argument on size.
  double SquaredMahalanobis(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Σ⁻¹ obtained by a Cholesky solve against the identity.
  Eigen::MatrixXd Precision() const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  double log_det_ = 0.0;
};

/// Eq. (2): the distribution of A x + b for x ~ N(μ, Σ), i.e. N(A μ + b, A Σ Aᵀ).
/// @param A (M×D), @param b (M). @throws std::invalid_argument on sizes or a result that is not PD
///        (A without full row rank).
Gaussian LinearTransform(const Gaussian& g, const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b);

/// Eq. (3): the normalised product Π_j N(μ_j, Σ_j) of any number (≥ 1) of D-dimensional factors:
/// Σ = (Σ_j Σ_j⁻¹)⁻¹, μ = Σ Σ_j Σ_j⁻¹ μ_j, computed with precision sums and Cholesky solves.
/// @throws std::invalid_argument when the list is empty or the dimensions differ.
Gaussian Product(const std::vector<Gaussian>& factors);
/// Same, from raw parameters; factors are numbered from 1 in messages:
/// `Product(): factor 2 covariance is not positive definite`.
/// @throws std::invalid_argument on an empty list, mismatched counts or sizes, or a non-PD factor.
Gaussian Product(const std::vector<Eigen::VectorXd>& means,
                 const std::vector<Eigen::MatrixXd>& covariances);

/// Eq. (8)–(9): the conditional of the trailing block given the leading `input_dim` entries,
/// with x = [x_I; x_O] ~ N(μ, Σ):
/// μ_O|I = μ_O + Σ_OI Σ_II⁻¹ (x_I − μ_I), Σ_O|I = Σ_OO − Σ_OI Σ_II⁻¹ Σ_IO.
/// @param input x_I (input_dim). @throws std::invalid_argument when input_dim is not in [1, D−1]
///        or the input has the wrong size.
Gaussian Condition(const Gaussian& g, int input_dim,
                   const Eigen::Ref<const Eigen::VectorXd>& input);

/// The marginal of the entries [start, start + size).
/// @throws std::invalid_argument when the block is out of range.
Gaussian Marginal(const Gaussian& g, int start, int size);

/// Copies (M + Mᵀ)/2 into M (in place, no allocation).
void Symmetrize(Eigen::Ref<Eigen::MatrixXd> M);

/// −½ D log 2π, the constant of a D-dimensional Gaussian log-density.
double LogNormalizer(int dim);

}  // namespace teleassist::gauss
