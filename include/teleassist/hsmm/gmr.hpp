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
/// the one of Eq. (6) and the product, not transformed by the renormalisation. A 7-D pose input
/// whose quaternion is flipped into the model's hemisphere (x → S x, S = diag(I₃, ±I₄)) gives the
/// Jacobian of the function of the input as given, J S: its quaternion columns flip with it.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "teleassist/core/status.hpp"
#include "teleassist/hsmm/relevance.hpp"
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
  /// Copy frames (see Gmr): a (frame j, state k) whose regression only copies the input uses the
  /// state's output marginal in that frame, N(μ_k^O, Σ_k^OO) (A_k = 0), instead of Eq. (8)–(9).
  /// On by default: without it a frame that never moved across the demonstrations (the valve's
  /// open pose) returns the operator's own pose at the regularisation floor and that expert
  /// dominates the product, so shared control barely corrects (valve_test.cpp measures it).
  bool marginal_in_copy_frames = true;
  /// A (frame, state) is a copy when λ_max(Σ_k^{O|I}) ≤ copy_floor_factor · λ_reg, with λ_reg
  /// copy_regularization when > 0, else the model's TrainingInfo::reg_absolute (a model without
  /// a recorded regularisation, reg_absolute = 0, has no copy frames). Exact affine data
  /// o = M x + c (M orthonormal, Eq. 1) regularised by λI gives λ ≤ eig(Σ^{O|I}) ≤ 2λ; 4 leaves
  /// room for a residual spread below λ (e.g. frames rounded to 9 digits). With
  /// LearnOptions::reg_relative > 0 the floor differs per dimension: pass it here.
  double copy_floor_factor = 4.0;
  double copy_regularization = 0.0;
  /// How the frames' predictions are fused: the paper's product, or weighted by frame relevance
  /// (relevance.hpp): frame j's covariance Σ̃_t^{O j} divided by w_j(x) = Σ_k h_k(x) w_kj, its
  /// states' relevance under the responsibilities of Eq. (7). The Jacobian includes ∂w_j/∂x.
  FrameWeighting weighting = FrameWeighting::kProduct;
  /// Which marginal Eq. (7)'s responsibilities are taken under. kInput: the paper's,
  /// h_k ∝ π_k N(x | μ̃_k^{x_j}, Σ̃_k^{x_j}); the input block of A_j is the identity (Eq. 1), so this
  /// is the state's input as it was in the demonstrations, in global coordinates, blurred over
  /// their configurations, and a configuration none of them had (the valve at an angle between
  /// two trained ones, a target 7 cm outside) puts the operator's pose in the states of the
  /// nearest trained configuration. kAdaptedOutput (pose input only): h_k ∝ π_k N(x | μ̄_k, Σ̄_k)
  /// with N(μ̄_k, Σ̄_k) the product over the frames (weighted as `weighting` says) of the state's
  /// adapted output marginals: where the hand is in state k in this configuration, which is what
  /// the operator's pose is evidence of (in the demonstrations input and output are one pose).
  /// Eq. (8)–(9) are unchanged.
  enum class Responsibility { kInput, kAdaptedOutput };
  Responsibility responsibility = Responsibility::kInput;
};

/// Output of one GMR query; MakeResult() sizes it, Step() then writes without allocating.
struct GmrResult {
  Eigen::VectorXd mean;        ///< μ̂ (D_out), quaternion renormalised when requested
  Eigen::MatrixXd covariance;  ///< Σ̂ (D_out × D_out)
  Eigen::MatrixXd jacobian;    ///< ∂μ̂/∂x (D_out × D_in), w.r.t. the input as given
  std::vector<Eigen::VectorXd> frame_mean;        ///< μ̃_t^{O j} per frame (D_out), Eq. (5)
  std::vector<Eigen::MatrixXd> frame_covariance;  ///< Σ̃_t^{O j} per frame, Eq. (6)
  std::vector<Eigen::MatrixXd> frame_jacobian;  ///< ∂μ̃_t^{O j}/∂x per frame (D_out × D_in)
  /// h_i(x) of Eq. (7), K × P; exactly 0 for a state below 1e-18 of the frame's largest on the
  /// fixed-size path (Gmr::kLogNegligibleResponsibility), which then skips it
  Eigen::MatrixXd responsibility;
  /// w_j(x) of each frame in the product (P): 1 for the plain product, the relevance otherwise;
  /// frame_covariance[j] is already divided by it
  Eigen::VectorXd frame_weight;
  bool valid = false;  ///< true when Step() returned kOk (outputs otherwise unspecified)
};

/// GMR workspace of one adaptation (MuJoCo's data of a model): per-frame, per-state caches of the
/// input-block Cholesky, A_k and Eq. (9), refreshed whenever the AdaptedModel's generation changes,
/// so a query after a re-adaptation never uses a stale cache. One per trial; many may share a
/// TpHsmm. Holds a pointer to `adapted`: @pre it outlives this object (cannot bind a temporary).
///
/// Copy frames. The input part of ξ is the global pose and the output part the same pose seen
/// from frame j (Eq. 1), so within one demonstration o^(j) = A_j⁻¹(x − b_j) exactly; the
/// regression of frame j learns anything beyond that map only from how frame j varied across the
/// demonstrations. A frame that never varied (or a state seen in one demonstration only) has
/// Σ_k^{O|I} at the learner's regularisation floor and a conditional mean that is the input
/// itself mapped into the frame: the expert says "the output is where the operator is" with the
/// tightest variance of all frames and dominates the product, although it carries no evidence of
/// input-output coupling beyond the copy. What such a frame does know is where the pose was,
/// relative to it, while state k was active: the output marginal N(μ_k^O, Σ_k^OO), tight where
/// the demonstrations agreed in that frame (the end of the valve's turn) and wide where they did
/// not (the approach, whose end varies with the handle). With GmrOptions::marginal_in_copy_frames
/// that marginal replaces the regression of a copy (frame, state); the responsibilities (Eq. 7)
/// are unchanged. The test is on the model's local parameters, so it does not depend on the
/// frames (Σ^{O|I} maps by an orthonormal Ã, its eigenvalues do not change) and is made once.
class Gmr {
 public:
  /// @throws std::invalid_argument when the model has no input (D_in = 0) or no output part, or
  ///         copy_floor_factor / copy_regularization is negative or not finite.
  explicit Gmr(const AdaptedModel& adapted, const GmrOptions& options = {});
  explicit Gmr(const AdaptedModel&& adapted, const GmrOptions& options = {}) = delete;

  /// A result of the right sizes.
  GmrResult MakeResult() const;
  /// GMR for input x (D_in). No allocation, no throw.
  /// @return kOk; kSizeMismatch (input or result sizes); kNotFinite (input not finite);
  ///         kNotReset (the adapted model is invalid: its last Adapt() failed);
  ///         kNotPositiveDefinite (an input block of the adaptation, or a per-frame or the fused
  ///         output covariance, is not positive definite). result->valid = (return == kOk).
  core::Status Step(const Eigen::Ref<const Eigen::VectorXd>& input, GmrResult* result);
  /// Step() with Eq. (7)'s responsibilities given (K, non-negative, summing to 1): the HSMM's
  /// forward variable P(state k | ξ_1..t) of the online filter, so that the states follow their
  /// learned sequence and durations instead of the nearest input marginal (Tanwani & Calinon's
  /// time-dependent GMR). The Jacobian takes them as constant. kSizeMismatch on a wrong size.
  core::Status Step(const Eigen::Ref<const Eigen::VectorXd>& input,
                    const Eigen::Ref<const Eigen::VectorXd>& responsibility, GmrResult* result);
  /// Step() for a model whose input is the phase variable s (D_in = 1); the Jacobian is dμ̂/ds.
  core::Status StepPhase(double s, GmrResult* result);
  /// Forgets the previous quaternion (the next prediction chooses w ≥ 0). No throw.
  void ResetContinuity() { have_previous_ = false; }
  /// Switches the Jacobian on or off for the next queries. No throw, no allocation.
  void set_compute_jacobian(bool on) { options_.compute_jacobian = on; }
  const GmrOptions& options() const { return options_; }
  const AdaptedModel& adapted() const { return *adapted_; }
  /// Whether (frame j, state k) is a copy (see the class comment), whatever the option says.
  bool is_copy(int j, int k) const { return copy_[static_cast<size_t>(j * K_ + k)] != 0; }
  /// λ_max(Σ_k^{O|I}) of (frame j, state k) in the model's local parameters.
  double conditional_max_eigenvalue(int j, int k) const {
    return cond_max_eig_[static_cast<size_t>(j * K_ + k)];
  }

 private:
  core::Status Refresh();
  /// The responsibilities' Gaussians from the adapted output marginals
  /// (GmrOptions::responsibility).
  core::Status AdaptedOutputResponsibility();
  /// Eq. (5)–(9) and the product on x_ (already in the model's hemisphere): sizes fixed at compile
  /// time for the pose layouts, dynamic otherwise; the same arithmetic.
  template <int DI, int DO>
  core::Status StepFixed(GmrResult* result);
  /// The product over frames of the fixed-size path: closed form for two frames, precisions for
  /// more; and M_j = (∂Σ_j/∂x) v of the Jacobian (class comment of the .cpp).
  template <int DI, int DO>
  core::Status ProductOfTwo(GmrResult* result);
  template <int DI, int DO>
  core::Status ProductOfMany(GmrResult* result);
  template <int DI, int DO>
  Eigen::Matrix<double, DO, DI> FrameCovarianceDerivative(int j,
                                                          const Eigen::Matrix<double, DO, 1>& v,
                                                          const GmrResult* result) const;
  core::Status StepDynamic(GmrResult* result);
  /// The responsibilities of frame j into logw_ (normalised, negligible ones exactly 0): given
  /// (external_), or Eq. (7) under the responsibility Gaussians with g_[n] = L⁻¹ (x − μ).
  template <int DI>
  void Responsibilities(int j);
  core::Status Run(const Eigen::Ref<const Eigen::VectorXd>& input, GmrResult* result);
  /// Relevance: w_j = Σ_k h_k w_kj of frame j and its gradient Σ_k h_k (g_k − ḡ) w_kj (when the
  /// Jacobian is computed), then Σ̃_t^{O j} ← Σ̃_t^{O j} / w_j. No allocation.
  void WeighFrame(int j, GmrResult* result);
  /// (∂Σ_j'/∂x) v of the weighted frame covariance Σ_j' = Σ_j / w_j from M_j = (∂Σ_j/∂x) v:
  /// (M_j − (Σ_j' v) ∇w_jᵀ) / w_j.
  template <int DI, int DO>
  Eigen::Matrix<double, DO, DI> WeightedDerivative(int j, const Eigen::Matrix<double, DO, 1>& v,
                                                   const GmrResult* result) const;
  /// Frames the fixed-size path keeps on the stack; more go through StepDynamic().
  static constexpr int kMaxFixedFrames = 4;
  /// log of the responsibility, relative to the largest, below which a state is skipped in the
  /// fixed-size path: h_k < 1e-18 h_max adds less than 1e-18 of its |m_k|, |Σ_k + m_k m_kᵀ| to
  /// Eq. (5)–(6), below the round-off of the sums themselves (ε ≈ 2.2e-16 of terms of order one).
  static constexpr double kLogNegligibleResponsibility = -41.44653167389282;  // log(1e-18)

  const AdaptedModel* adapted_;
  const TpHsmm* model_;
  GmrOptions options_;
  int K_, P_, din_, dout_;
  std::uint64_t generation_ = 0;
  bool cached_ = false;
  // per frame j, state k (index j*K + k)
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_in_;
  // the Gaussian of Eq. (7)'s responsibilities: the input marginal (llt_in_, mu_in_) or the
  // adapted output product (GmrOptions::responsibility), its 1 / diag(L) for the fixed-size solves
  std::vector<Eigen::LLT<Eigen::MatrixXd>> resp_llt_;
  std::vector<Eigen::VectorXd> resp_mu_, resp_inv_diag_;
  std::vector<double> log_norm_;  // log π_k − ½(D_in log 2π + log|Σ|) of that Gaussian
  std::vector<Eigen::VectorXd> mu_in_, mu_out_;
  std::vector<Eigen::MatrixXd> gain_;      // A_k = Σ^OI Σ^II⁻¹ (D_out × D_in)
  std::vector<Eigen::MatrixXd> cond_cov_;  // Eq. (9), or Σ^OO of a copy (frame, state)
  std::vector<char> copy_;                 // per (frame, state): regression is a copy
  std::vector<double> cond_max_eig_;
  std::vector<Eigen::VectorXd> m_, g_;  // per query: conditional mean, −Σ^II⁻¹ (x − μ^I)
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_frame_;  // of Σ̃_t^{O j}
  Eigen::MatrixXd relevance_;                           // w_kj (K × P), when weighted
  const Eigen::VectorXd* external_ = nullptr;           // given responsibilities of this query
  Eigen::VectorXd external_h_;
  Eigen::MatrixXd frame_dw_;  // ∇w_j per frame (D_in × P)
  Eigen::VectorXd x_, r_, logw_, gbar_, v_, tmp_out_, eta_, phase_;
  Eigen::MatrixXd M_, sum_precision_, lambda_block_, tmp_oo_, tmp_oi_;
  Eigen::LLT<Eigen::MatrixXd> llt_sum_;
  Eigen::Vector4d previous_q_ = Eigen::Vector4d::Zero();
  bool have_previous_ = false;
};

}  // namespace teleassist::hsmm
