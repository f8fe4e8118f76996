#include "teleassist/hsmm/adapt.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "prepared_llt.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// Negates the 4 quaternion entries at `offset` of a mean and the matching rows and columns of its
/// covariance: the image of the same Gaussian under q → −q (S μ, S Σ S with S = diag(±1)).
void FlipQuaternion(int offset, Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd> cov) {
  mean.segment<4>(offset) *= -1.0;
  cov.middleRows<4>(offset) *= -1.0;
  cov.middleCols<4>(offset) *= -1.0;  // the diagonal block is negated twice: unchanged
}

/// 2 Σ log L_kk of a successful factorisation; NaN or −∞ when a pivot is not positive.
double LogDet(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

/// A factorisation usable for densities: succeeded and every pivot positive and finite.
bool Usable(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  return llt.info() == Eigen::Success && std::isfinite(LogDet(llt));
}

}  // namespace

void ValidateModel(const TpHsmm& m) {
  if (const std::optional<ModelProblem> p = FindModelProblem(m)) {
    throw std::invalid_argument("TpHsmm: " + p->place + ": " + p->problem);
  }
  if (m.dim != m.input_dim + kPoseDim) {
    throw std::invalid_argument("TpHsmm: /dims: dim is " + std::to_string(m.dim) +
                                " with input_dim " + std::to_string(m.input_dim) +
                                ", inference expects dim = input_dim + 7 (an input part, then "
                                "the pose x y z qw qx qy qz)");
  }
}

int OutputQuaternionOffset(const TpHsmm& model) {
  return model.dim == model.input_dim + kPoseDim ? model.input_dim + 3 : -1;
}

int InputQuaternionOffset(const TpHsmm& model) { return model.input_dim == kPoseDim ? 3 : -1; }

core::Status AugmentedObservation(const TpHsmm& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& pose7, double phase,
                                  Eigen::Ref<Eigen::VectorXd> out) {
  const int din = model.input_dim;
  if (pose7.size() != kPoseDim || out.size() != model.dim || model.dim != din + kPoseDim ||
      !(din == kPoseDim || din == 1 || din == 0)) {
    return core::Status::kSizeMismatch;
  }
  if (din == kPoseDim) {
    out.head<kPoseDim>() = pose7;
  } else if (din == 1) {
    out(0) = phase;
  }
  out.tail<kPoseDim>() = pose7;
  return core::Status::kOk;
}

AdaptedModel::AdaptedModel(const TpHsmm& model) : model_(&model) {
  ValidateModel(*model_);
  const int K = model_->num_states, P = model_->num_frames, D = model_->dim;
  const int din = model_->input_dim;
  input_q_ = InputQuaternionOffset(*model_);
  output_q_ = OutputQuaternionOffset(*model_);
  frames_.resize(P);
  frame_mean_.assign(P, std::vector<Eigen::VectorXd>(K, Eigen::VectorXd::Zero(D)));
  frame_covariance_.assign(P, std::vector<Eigen::MatrixXd>(K, Eigen::MatrixXd::Zero(D, D)));
  for (int j = 0; j < P; ++j) MakeTaskFrameInto(core::Pose(), din, &frames_[j]);
  mean_.assign(K, Eigen::VectorXd::Zero(D));
  covariance_.assign(K, Eigen::MatrixXd::Identity(D, D));
  llt_.assign(K, detail::PreparedLlt(D));
  log_det_.assign(K, 0.0);
  llt_input_.assign(K, detail::PreparedLlt(din));
  log_det_input_.assign(K, 0.0);
  llt_frame_ = detail::PreparedLlt(D);
  tmp_dd_.resize(D, D);
  sum_precision_.resize(D, D);
  sum_eta_.resize(D);
  tmp_d_.resize(D);
  residual_.resize(D);
  residual_input_.resize(din);
  if (AdaptFrames() != core::Status::kOk) {
    throw std::invalid_argument(
        "AdaptedModel(): the model's own Gaussians (identity frames) give "
        "a covariance that is not positive definite at state " +
        std::to_string(failed_state_));
  }
}

core::Status AdaptedModel::Adapt(const std::vector<core::Pose>& frames) {
  ++generation_;
  valid_ = false;
  if (static_cast<int>(frames.size()) != model_->num_frames) return core::Status::kSizeMismatch;
  for (const core::Pose& X : frames) {
    const double n = X.q.norm();
    if (!X.p.allFinite() || !X.q.allFinite() || !(n > 0.0)) return core::Status::kNotFinite;
  }
  for (int j = 0; j < model_->num_frames; ++j) {
    MakeTaskFrameInto(frames[j], model_->input_dim, &frames_[j]);  // cannot throw now
  }
  return AdaptFrames();
}

core::Status AdaptedModel::Adapt(const std::vector<TaskFrame>& frames) {
  ++generation_;
  valid_ = false;
  const int D = model_->dim;
  if (static_cast<int>(frames.size()) != model_->num_frames) return core::Status::kSizeMismatch;
  for (const TaskFrame& f : frames) {
    if (f.dim() != D || f.A.rows() != D || f.A.cols() != D) return core::Status::kSizeMismatch;
    if (!f.A.allFinite() || !f.b.allFinite()) return core::Status::kNotFinite;
  }
  for (int j = 0; j < model_->num_frames; ++j) {
    frames_[j].A = frames[j].A;
    frames_[j].b = frames[j].b;
  }
  return AdaptFrames();
}

core::Status AdaptedModel::AdaptFrames() {
  const TpHsmm& m = *model_;
  const int K = m.num_states, P = m.num_frames, din = m.input_dim;
  const int qo = output_q_;
  // generation_ was advanced by the caller (or is 0 in the constructor)
  valid_ = false;
  failed_state_ = failed_frame_ = -1;
  for (int i = 0; i < K; ++i) {
    sum_precision_.setZero();
    sum_eta_.setZero();
    for (int j = 0; j < P; ++j) {
      const Eigen::MatrixXd& A = frames_[j].A;
      Eigen::VectorXd& mu = frame_mean_[j][i];
      Eigen::MatrixXd& S = frame_covariance_[j][i];
      // Eq. (2): μ̃ = A μ + b, Σ̃ = A Σ Aᵀ
      mu = frames_[j].b;
      mu.noalias() += A * m.mu[j][i];
      tmp_dd_.noalias() = A * m.sigma[j][i];
      S.noalias() = tmp_dd_ * A.transpose();
      gauss::Symmetrize(S);
      // one hemisphere per state: the input quaternion (D_in = 7); otherwise frame 0's image,
      // which follows the previous state's (state 0: its canonical sign), so that neighbouring
      // states of a path (a phase model's states, in phase order) blend without crossing q = 0:
      // a canonical sign per state split the target's path, whose w passes 0 (the tool pointing
      // down), and its GMR orientation swung by 140° over s = 0.42..0.50
      core::Quat4 reference;
      if (input_q_ >= 0) {
        reference = m.mu[0][i].segment<4>(input_q_);
      } else if (j > 0) {
        reference = frame_mean_[0][i].segment<4>(qo);
      } else {
        reference = i == 0 ? core::QuatCanonical(mu.segment<4>(qo))
                           : core::Quat4(frame_mean_[0][i - 1].segment<4>(qo));
      }
      if (core::QuatSameHemisphere(mu.segment<4>(qo), reference) != mu.segment<4>(qo)) {
        FlipQuaternion(qo, mu, S);
      }
      // Σ̃_j⁻¹ and Σ̃_j⁻¹ μ̃_j through the image's own factorisation
      llt_frame_.compute(S);
      if (!Usable(llt_frame_)) {
        failed_state_ = i;
        failed_frame_ = j;
        return core::Status::kNotPositiveDefinite;
      }
      tmp_dd_.setIdentity();
      llt_frame_.solveInPlace(tmp_dd_);
      sum_precision_ += tmp_dd_;
      tmp_d_ = mu;
      llt_frame_.solveInPlace(tmp_d_);
      sum_eta_ += tmp_d_;
    }
    // Eq. (3): Σ̃ = (Σ_j Σ̃_j⁻¹)⁻¹, μ̃ = Σ̃ Σ_j Σ̃_j⁻¹ μ̃_j
    gauss::Symmetrize(sum_precision_);
    llt_[i].compute(sum_precision_);
    if (!Usable(llt_[i])) {
      failed_state_ = i;
      return core::Status::kNotPositiveDefinite;
    }
    covariance_[i].setIdentity();
    llt_[i].solveInPlace(covariance_[i]);
    gauss::Symmetrize(covariance_[i]);
    mean_[i] = sum_eta_;
    llt_[i].solveInPlace(mean_[i]);
    llt_[i].compute(covariance_[i]);
    if (!Usable(llt_[i]) || !mean_[i].allFinite()) {
      failed_state_ = i;
      return core::Status::kNotPositiveDefinite;
    }
    log_det_[i] = LogDet(llt_[i]);
    if (din > 0) {
      llt_input_[i].compute(covariance_[i].topLeftCorner(din, din));
      if (!Usable(llt_input_[i])) {
        failed_state_ = i;
        return core::Status::kNotPositiveDefinite;
      }
      log_det_input_[i] = LogDet(llt_input_[i]);
    }
  }
  valid_ = true;
  return core::Status::kOk;
}

void AdaptedModel::LogEmission(const Eigen::Ref<const Eigen::VectorXd>& xi,
                               Eigen::Ref<Eigen::VectorXd> out) const {
  if (!valid_) {
    out.setConstant(kNegInf);
    return;
  }
  const double c = gauss::LogNormalizer(model_->dim);
  for (int i = 0; i < model_->num_states; ++i) {
    residual_ = xi - mean_[i];
    // q and −q are the same rotation: use the sign nearer to the state's
    if (input_q_ >= 0) {
      residual_.segment<4>(input_q_) =
          core::QuatSameHemisphere(xi.segment<4>(input_q_), mean_[i].segment<4>(input_q_)) -
          mean_[i].segment<4>(input_q_);
    }
    residual_.segment<4>(output_q_) =
        core::QuatSameHemisphere(xi.segment<4>(output_q_), mean_[i].segment<4>(output_q_)) -
        mean_[i].segment<4>(output_q_);
    llt_[i].matrixL().solveInPlace(residual_);
    out(i) = c - 0.5 * (log_det_[i] + residual_.squaredNorm());
  }
}

void AdaptedModel::LogEmissionInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> out) const {
  const int din = model_->input_dim;
  if (!valid_ || din == 0) {
    out.setConstant(valid_ ? 0.0 : kNegInf);  // the marginal of no entries has density 1
    return;
  }
  const double c = gauss::LogNormalizer(din);
  for (int i = 0; i < model_->num_states; ++i) {
    residual_input_ = x - mean_[i].head(din);
    if (input_q_ >= 0) {
      residual_input_.segment<4>(input_q_) =
          core::QuatSameHemisphere(x.segment<4>(input_q_), mean_[i].segment<4>(input_q_)) -
          mean_[i].segment<4>(input_q_);
    }
    llt_input_[i].matrixL().solveInPlace(residual_input_);
    out(i) = c - 0.5 * (log_det_input_[i] + residual_input_.squaredNorm());
  }
}

}  // namespace teleassist::hsmm
