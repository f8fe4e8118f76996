#pragma once
/// @file
/// Model adaptation to new task frames (paper Sec. II-C, Eq. 2–3): every state's Gaussian of every
/// frame is mapped to the global frame, N(Ã_j μ_i^(j) + b̃_j, Ã_j Σ_i^(j) Ã_jᵀ), and the P images
/// are fused by a product of Gaussians. The workspace is allocated once, so re-adapting every tick
/// (the object moves) does not allocate.
///
/// Quaternion signs (docs/FORMATS.md): a frame given as q_j or −q_j is the same frame. The image
/// of state i in frame j is flipped (its quaternion entries, with the matching rows and columns of
/// the covariance) into the hemisphere of the state's reference quaternion before the product, so
/// the product never averages +q and −q and the adapted model does not depend on the signs of the
/// frame quaternions. The reference is the state's input quaternion when the input is the global
/// pose (D_in = 7: the learner's own hemisphere), otherwise the canonical sign
/// (core::QuatCanonical) of the state's image in frame 0. Emissions flip the observed quaternions
/// into each state's hemisphere, so q and −q of an operator pose give the same log-emission.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/core/status.hpp"
#include "teleassist/hsmm/task_frame.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

/// The one check of a model for inference: every invariant of the model file (FindModelProblem(),
/// model_file.hpp) plus the observation layout inference needs, D = D_in + 7 (an input part of
/// D_in >= 0 entries, then the pose). D_in = 0 (no input: recognition and planning only) is valid
/// here as in the file; GMR, which conditions on the input, refuses it when built.
/// @throws std::invalid_argument naming the place and the problem, e.g.
///         `TpHsmm: /states/3/frames/1/covariance: not positive definite (...)`.
void ValidateModel(const TpHsmm& model);

/// Offsets of the quaternion entries (w x y z) in an observation ξ of `model`: the output pose's
/// at D_in + 3, and the input pose's at 3 when D_in = 7; −1 when absent.
int OutputQuaternionOffset(const TpHsmm& model);
int InputQuaternionOffset(const TpHsmm& model);

/// The observation ξ that a model's emissions take for a global 7-D pose: [pose; pose] when the
/// input is the global pose (D_in = 7), [phase; pose] when it is a phase variable (D_in = 1), the
/// pose alone when there is no input (D_in = 0). No allocation, no throw.
/// @param out D entries (written in place).
/// @return kSizeMismatch (out untouched) on sizes or another input layout, else kOk.
core::Status AugmentedObservation(const TpHsmm& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& pose7, double phase,
                                  Eigen::Ref<Eigen::VectorXd> out);

/// A TP-HSMM adapted to one set of task frames: per-state, per-frame global Gaussians (Eq. 2) and
/// their product (Eq. 3), with Cholesky factors ready for emissions. A per-trial workspace of a
/// const model (MuJoCo's model/data split): many AdaptedModels may share one TpHsmm.
///
/// Holds a pointer to the model: @pre the TpHsmm outlives this object and is not modified (it
/// cannot bind to a temporary). Not thread-safe (emission evaluation uses a scratch vector).
class AdaptedModel {
 public:
  /// Validates the model and allocates the workspace. Adapted to identity frames.
  /// @throws std::invalid_argument from ValidateModel(), or when identity frames already fail.
  explicit AdaptedModel(const TpHsmm& model);
  explicit AdaptedModel(const TpHsmm&& model) = delete;

  /// Eq. (2)–(3) for frames given as poses in the global frame (P of them); either sign of each
  /// frame quaternion gives the same result (the file comment). No allocation, no throw.
  /// @return kOk; kSizeMismatch (count differs from P), kNotFinite (a pose is not finite or has a
  ///         zero quaternion), kNotPositiveDefinite (an image or the product is not PD; see
  ///         failed_state()/failed_frame()). After a failure the adaptation is invalid (valid()
  ///         false, emissions −∞) until an Adapt() succeeds.
  core::Status Adapt(const std::vector<core::Pose>& frames);
  /// Same, for frames already built by MakeTaskFrame (each D×D, A block-orthonormal as in Eq. 1).
  core::Status Adapt(const std::vector<TaskFrame>& frames);

  /// True after a successful adaptation (the constructor's identity frames count).
  bool valid() const { return valid_; }
  /// Incremented by every Adapt() call, successful or not; workspaces derived from this object
  /// (Gmr, Planner) compare it to detect a stale cache.
  std::uint64_t generation() const { return generation_; }
  /// Where the last failed Adapt() stopped: state i and frame j of a non-PD image, frame −1 for
  /// the product; both −1 otherwise.
  int failed_state() const { return failed_state_; }
  int failed_frame() const { return failed_frame_; }

  const TpHsmm& model() const { return *model_; }
  int num_states() const { return model_->num_states; }
  int num_frames() const { return model_->num_frames; }
  int dim() const { return model_->dim; }

  /// μ̃_i (D) and Σ̃_i (D×D) of the product, Eq. (3).
  const Eigen::VectorXd& mean(int i) const { return mean_[i]; }
  const Eigen::MatrixXd& covariance(int i) const { return covariance_[i]; }
  /// μ̃_i^(j) and Σ̃_i^(j) of frame j, Eq. (2), in the state's hemisphere (see the file comment).
  const Eigen::VectorXd& frame_mean(int j, int i) const { return frame_mean_[j][i]; }
  const Eigen::MatrixXd& frame_covariance(int j, int i) const { return frame_covariance_[j][i]; }
  /// Current frames.
  const TaskFrame& frame(int j) const { return frames_[j]; }

  /// log N(ξ | μ̃_i, Σ̃_i) for i = 1..K into `out` (K), over the full D-dimensional observation
  /// (see AugmentedObservation), with ξ's quaternions flipped into state i's hemisphere. −∞ for
  /// every state while the adaptation is invalid. @pre sizes D and K. No allocation.
  void LogEmission(const Eigen::Ref<const Eigen::VectorXd>& xi,
                   Eigen::Ref<Eigen::VectorXd> out) const;
  /// log N(x | μ̃_i^I, Σ̃_i^II) of the input marginal (D_in entries) for i = 1..K into `out` (K),
  /// sign-invariant likewise. @pre D_in >= 1.
  void LogEmissionInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  core::Status AdaptFrames();

  const TpHsmm* model_;
  int input_q_ = -1, output_q_ = -1;  // quaternion offsets in ξ
  std::vector<TaskFrame> frames_;
  std::vector<std::vector<Eigen::VectorXd>> frame_mean_;
  std::vector<std::vector<Eigen::MatrixXd>> frame_covariance_;
  std::vector<Eigen::VectorXd> mean_;
  std::vector<Eigen::MatrixXd> covariance_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_;        // of Σ̃_i
  std::vector<double> log_det_;                         // log|Σ̃_i|
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_input_;  // of Σ̃_i^II
  std::vector<double> log_det_input_;
  bool valid_ = false;
  std::uint64_t generation_ = 0;
  int failed_state_ = -1, failed_frame_ = -1;
  // scratch
  Eigen::LLT<Eigen::MatrixXd> llt_frame_;
  Eigen::MatrixXd tmp_dd_, sum_precision_;
  Eigen::VectorXd sum_eta_, tmp_d_;
  mutable Eigen::VectorXd residual_, residual_input_;
};

}  // namespace teleassist::hsmm
