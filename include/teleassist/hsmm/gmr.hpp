#pragma once
/// @file
/// Gaussian mixture regression for shared control (paper Sec. II-D.1, Eq. 4–9) and for the
/// phase-variable virtual fixture (Sec. III): in every frame j, the output given the input,
/// N(μ̃_t^{O j}, Σ̃_t^{O j}) (Eq. 5–9), then the product over frames N(μ̂_t, Σ̂_t).
///
/// The Jacobian of the per-frame GMR mean (ALGORITHMS.md):
///   J_j = Σ_k [h_k A_k + m_k (h_k (g_k − Σ_l h_l g_l))ᵀ],
///   A_k = Σ_k^{OI} Σ_k^{II}⁻¹, g_k = −Σ_k^{II}⁻¹ (x − μ_k^I), m_k the conditional mean of Eq. (8);
/// and of the fused mean μ̂ = Σ̂ Σ_j Λ_j μ_j (Λ_j = Σ_j⁻¹), including the input dependence of the
/// per-frame covariances through h_k and m_k:
///   ∂μ̂/∂x_l = Σ̂ Σ_j Λ_j [∂μ_j/∂x_l − (∂Σ_j/∂x_l) Λ_j (μ_j − μ̂)].
/// When the output is a pose, its quaternion is renormalised and kept in the hemisphere of the
/// previous prediction; the Jacobian returned is that of the renormalised mean. The covariance is
/// the one of Eq. (6) and the product, not transformed by the renormalisation.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

class AdaptedModel;

struct GmrOptions {
  /// Renormalise the output quaternion (entries [offset, offset + 4) of the output) and keep it in
  /// the hemisphere of the previous prediction. Ignored when the output has fewer entries.
  bool normalize_quaternion = true;
  int quaternion_offset = 3;
  /// For a 7-D pose input, flip the input quaternion into the hemisphere of the nearest state's
  /// input quaternion (the model's data were all in one hemisphere; q and −q are the same
  /// rotation).
  bool align_input_quaternion = true;
  /// Compute the Jacobian (costs about as much as the prediction).
  bool compute_jacobian = true;
};

/// Output of one GMR query; MakeResult() sizes it, Predict() then writes without allocating.
struct GmrResult {
  Eigen::VectorXd mean;        ///< μ̂ (D_out), quaternion renormalised when requested
  Eigen::MatrixXd covariance;  ///< Σ̂ (D_out × D_out)
  Eigen::MatrixXd jacobian;    ///< ∂μ̂/∂x (D_out × D_in)
  std::vector<Eigen::VectorXd> frame_mean;        ///< μ̃_t^{O j} per frame (D_out), Eq. (5)
  std::vector<Eigen::MatrixXd> frame_covariance;  ///< Σ̃_t^{O j} per frame, Eq. (6)
  std::vector<Eigen::MatrixXd> frame_jacobian;  ///< ∂μ̃_t^{O j}/∂x per frame (D_out × D_in)
  Eigen::MatrixXd responsibility;               ///< h_i(x) of Eq. (7), K × P
  bool valid = false;  ///< false when the input was not finite (outputs then untouched)
};

/// GMR workspace bound to one model; Update() after every adaptation, Predict() per query.
class Gmr {
 public:
  /// @pre the model outlives this object. @throws std::invalid_argument from ValidateModel() or
  ///      when the model has no output part.
  explicit Gmr(const TpHsmm& model, const GmrOptions& options = {});

  /// Caches, per frame and state, the input-block Cholesky, A_k and the conditional covariance of
  /// Eq. (9) for the adapted Gaussians. No allocation.
  /// @throws std::invalid_argument when `adapted` belongs to a model of another size, or
  ///         an input block is not positive definite.
  void Update(const AdaptedModel& adapted);
  /// A result of the right sizes.
  GmrResult MakeResult() const;
  /// GMR for input x (D_in). @pre Update() was called and `result` came from MakeResult().
  /// No allocation; never throws.
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& input, GmrResult* result);
  /// Predict() for a model whose input is the phase variable s (D_in = 1); the Jacobian is dμ̂/ds.
  void PredictPhase(double s, GmrResult* result);
  /// Forgets the previous quaternion (the next prediction chooses w ≥ 0).
  void ResetContinuity() { have_previous_ = false; }

 private:
  const TpHsmm& model_;
  GmrOptions options_;
  int K_, P_, din_, dout_;
  bool updated_ = false;
  // per frame j, state k (index j*K + k)
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_in_;
  std::vector<double> log_norm_;  // log π_k − ½(D_in log 2π + log|Σ^II|)
  std::vector<Eigen::VectorXd> mu_in_, mu_out_;
  std::vector<Eigen::MatrixXd> gain_;      // A_k = Σ^OI Σ^II⁻¹ (D_out × D_in)
  std::vector<Eigen::MatrixXd> cond_cov_;  // Eq. (9)
  std::vector<Eigen::VectorXd> m_, g_;  // per query: conditional mean, −Σ^II⁻¹ (x − μ^I)
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_frame_;  // of Σ̃_t^{O j}
  Eigen::VectorXd x_, r_, logw_, gbar_, v_, tmp_out_, eta_, phase_;
  Eigen::MatrixXd M_, sum_precision_, lambda_block_, tmp_oo_, tmp_oi_;
  Eigen::LLT<Eigen::MatrixXd> llt_sum_;
  Eigen::Vector4d previous_q_ = Eigen::Vector4d::Zero();
  bool have_previous_ = false;
};

}  // namespace teleassist::hsmm
