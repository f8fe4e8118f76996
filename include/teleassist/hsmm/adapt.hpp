#pragma once
/// @file
/// Model adaptation to new task frames (paper Sec. II-C, Eq. 2–3): every state's Gaussian of every
/// frame is mapped to the global frame, N(Ã_j μ_i^(j) + b̃_j, Ã_j Σ_i^(j) Ã_jᵀ), and the P images
/// are fused by a product of Gaussians. The workspace is allocated once, so re-adapting every tick
/// (the object moves) does not allocate.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/task_frame.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

/// Checks the sizes and basic invariants of a model (K, P, D ≥ 1, D = D_in + 7, vectors of the
/// right length, covariances symmetric PD, s_max ≥ 1).
/// @throws std::invalid_argument naming the first offending field, e.g.
///         `TpHsmm: sigma[1][3] is not positive definite`.
void ValidateModel(const TpHsmm& model);

/// The observation ξ that a model's emissions take for a global 7-D pose: [pose; pose] when the
/// input is the global pose (D_in = 7), [phase; pose] when it is a phase variable (D_in = 1).
/// @param out D entries (written in place, no allocation).
/// @throws std::invalid_argument on sizes or an input layout other than these two.
void AugmentedObservation(const TpHsmm& model, const Eigen::Ref<const Eigen::VectorXd>& pose7,
                          double phase, Eigen::Ref<Eigen::VectorXd> out);

/// A TP-HSMM adapted to one set of task frames: per-state, per-frame global Gaussians (Eq. 2) and
/// their product (Eq. 3), with Cholesky factors ready for emissions.
///
/// Holds a reference to the model: @pre the TpHsmm outlives this object and is not modified.
/// Not thread-safe (emission evaluation uses an internal scratch vector).
class AdaptedModel {
 public:
  /// Validates the model and allocates the workspace. Adapted to identity frames until Adapt().
  /// @throws std::invalid_argument from ValidateModel().
  explicit AdaptedModel(const TpHsmm& model);

  /// Eq. (2)–(3) for frames given as poses in the global frame (P of them).
  /// @throws std::invalid_argument when the count differs from P (no allocation otherwise).
  void Adapt(const std::vector<core::Pose>& frames);
  /// Same, for frames already built by MakeTaskFrame (each D×D).
  void Adapt(const std::vector<TaskFrame>& frames);

  const TpHsmm& model() const { return model_; }
  int num_states() const { return model_.num_states; }
  int num_frames() const { return model_.num_frames; }
  int dim() const { return model_.dim; }

  /// μ̃_i (D) and Σ̃_i (D×D) of the product, Eq. (3).
  const Eigen::VectorXd& mean(int i) const { return mean_[i]; }
  const Eigen::MatrixXd& covariance(int i) const { return covariance_[i]; }
  /// μ̃_i^(j) and Σ̃_i^(j) of frame j, Eq. (2).
  const Eigen::VectorXd& frame_mean(int j, int i) const { return frame_mean_[j][i]; }
  const Eigen::MatrixXd& frame_covariance(int j, int i) const { return frame_covariance_[j][i]; }
  /// Current frames.
  const TaskFrame& frame(int j) const { return frames_[j]; }

  /// log N(ξ | μ̃_i, Σ̃_i) for i = 1..K into `out` (K), over the full D-dimensional observation
  /// (see AugmentedObservation). No allocation.
  void LogEmission(const Eigen::Ref<const Eigen::VectorXd>& xi,
                   Eigen::Ref<Eigen::VectorXd> out) const;
  /// log N(x | μ̃_i^I, Σ̃_i^II) of the input marginal (D_in entries) for i = 1..K into `out` (K).
  void LogEmissionInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  void AdaptFrames();

  const TpHsmm& model_;
  std::vector<TaskFrame> frames_;
  // learned precisions Λ_i^(j) = Σ_i^(j)⁻¹ and Λ_i^(j) μ_i^(j), computed once
  std::vector<std::vector<Eigen::MatrixXd>> precision_;
  std::vector<std::vector<Eigen::VectorXd>> eta_;
  std::vector<std::vector<Eigen::VectorXd>> frame_mean_;
  std::vector<std::vector<Eigen::MatrixXd>> frame_covariance_;
  std::vector<Eigen::VectorXd> mean_;
  std::vector<Eigen::MatrixXd> covariance_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_;        // of Σ̃_i
  std::vector<double> log_det_;                         // log|Σ̃_i|
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_input_;  // of Σ̃_i^II
  std::vector<double> log_det_input_;
  // scratch
  Eigen::MatrixXd tmp_dd_, sum_precision_;
  Eigen::VectorXd sum_eta_, tmp_d_;
  mutable Eigen::VectorXd residual_, residual_input_;
};

}  // namespace teleassist::hsmm
