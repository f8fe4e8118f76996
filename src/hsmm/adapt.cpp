#include "teleassist/hsmm/adapt.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/gauss/gaussian.hpp"

namespace teleassist::hsmm {
namespace {

[[noreturn]] void Bad(const std::string& what) { throw std::invalid_argument("TpHsmm: " + what); }

std::string Index2(const char* name, int j, int i) {
  return std::string(name) + "[" + std::to_string(j) + "][" + std::to_string(i) + "]";
}

}  // namespace

void ValidateModel(const TpHsmm& m) {
  if (m.num_states < 1) Bad("num_states is " + std::to_string(m.num_states) + ", expected >= 1");
  if (m.num_frames < 1) Bad("num_frames is " + std::to_string(m.num_frames) + ", expected >= 1");
  if (m.input_dim < 1 || m.dim != m.input_dim + kPoseDim) {
    Bad("dim is " + std::to_string(m.dim) + " with input_dim " + std::to_string(m.input_dim) +
        ", expected dim = input_dim + 7 (input_dim >= 1)");
  }
  const int K = m.num_states, P = m.num_frames, D = m.dim;
  if (static_cast<int>(m.mu.size()) != P || static_cast<int>(m.sigma.size()) != P) {
    Bad("mu/sigma hold " + std::to_string(m.mu.size()) + "/" + std::to_string(m.sigma.size()) +
        " frames, expected " + std::to_string(P));
  }
  for (int j = 0; j < P; ++j) {
    if (static_cast<int>(m.mu[j].size()) != K || static_cast<int>(m.sigma[j].size()) != K) {
      Bad("mu[" + std::to_string(j) + "]/sigma[" + std::to_string(j) + "] hold " +
          std::to_string(m.mu[j].size()) + "/" + std::to_string(m.sigma[j].size()) +
          " states, expected " + std::to_string(K));
    }
    for (int i = 0; i < K; ++i) {
      if (m.mu[j][i].size() != D || !m.mu[j][i].allFinite()) {
        Bad(Index2("mu", j, i) + " has " + std::to_string(m.mu[j][i].size()) +
            " entries or a non-finite one, expected " + std::to_string(D) + " finite");
      }
      const Eigen::MatrixXd& S = m.sigma[j][i];
      if (S.rows() != D || S.cols() != D || !S.allFinite()) {
        Bad(Index2("sigma", j, i) + " is " + std::to_string(S.rows()) + "x" +
            std::to_string(S.cols()) + " or has a non-finite entry, expected " + std::to_string(D) +
            "x" + std::to_string(D) + " finite");
      }
      Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (S + S.transpose()));
      if (llt.info() != Eigen::Success) Bad(Index2("sigma", j, i) + " is not positive definite");
    }
  }
  auto check_vec = [&](const Eigen::VectorXd& v, const char* name) {
    if (v.size() != K || !v.allFinite() || (v.array() < 0.0).any()) {
      Bad(std::string(name) + " has " + std::to_string(v.size()) +
          " entries or a negative / non-finite one, expected " + std::to_string(K) +
          " non-negative");
    }
  };
  check_vec(m.initial, "initial");
  check_vec(m.mixing, "mixing");
  check_vec(m.duration_mean, "duration_mean");
  check_vec(m.duration_std, "duration_std");
  if (m.initial.sum() <= 0.0) Bad("initial sums to 0");
  if (m.mixing.sum() <= 0.0) Bad("mixing sums to 0");
  if ((m.duration_std.array() <= 0.0).any()) Bad("duration_std has an entry <= 0");
  if (m.transition.rows() != K || m.transition.cols() != K || !m.transition.allFinite() ||
      (m.transition.array() < 0.0).any()) {
    Bad("transition is " + std::to_string(m.transition.rows()) + "x" +
        std::to_string(m.transition.cols()) + " or has a negative / non-finite entry, expected " +
        std::to_string(K) + "x" + std::to_string(K) + " non-negative");
  }
  if (m.s_max < 1) Bad("s_max is " + std::to_string(m.s_max) + ", expected >= 1");
}

void AugmentedObservation(const TpHsmm& model, const Eigen::Ref<const Eigen::VectorXd>& pose7,
                          double phase, Eigen::Ref<Eigen::VectorXd> out) {
  if (pose7.size() != kPoseDim || out.size() != model.dim) {
    throw std::invalid_argument("AugmentedObservation(): pose has " + std::to_string(pose7.size()) +
                                " entries and out " + std::to_string(out.size()) +
                                ", expected 7 and D = " + std::to_string(model.dim));
  }
  if (model.input_dim == kPoseDim) {
    out.head<kPoseDim>() = pose7;
  } else if (model.input_dim == 1) {
    out(0) = phase;
  } else {
    throw std::invalid_argument("AugmentedObservation(): input_dim is " +
                                std::to_string(model.input_dim) +
                                ", expected 7 (global pose) or 1 (phase)");
  }
  out.tail<kPoseDim>() = pose7;
}

AdaptedModel::AdaptedModel(const TpHsmm& model) : model_(model) {
  ValidateModel(model_);
  const int K = model_.num_states, P = model_.num_frames, D = model_.dim;
  const int din = model_.input_dim;
  frames_.resize(P);
  precision_.assign(P, std::vector<Eigen::MatrixXd>(K));
  eta_.assign(P, std::vector<Eigen::VectorXd>(K));
  frame_mean_.assign(P, std::vector<Eigen::VectorXd>(K, Eigen::VectorXd::Zero(D)));
  frame_covariance_.assign(P, std::vector<Eigen::MatrixXd>(K, Eigen::MatrixXd::Zero(D, D)));
  for (int j = 0; j < P; ++j) {
    MakeTaskFrameInto(core::Pose(), din, &frames_[j]);
    for (int i = 0; i < K; ++i) {
      const gauss::Gaussian g(model_.mu[j][i], model_.sigma[j][i]);
      precision_[j][i] = g.Precision();
      eta_[j][i] = g.llt().solve(g.mean());
    }
  }
  mean_.assign(K, Eigen::VectorXd::Zero(D));
  covariance_.assign(K, Eigen::MatrixXd::Identity(D, D));
  llt_.assign(K, Eigen::LLT<Eigen::MatrixXd>(D));
  log_det_.assign(K, 0.0);
  llt_input_.assign(K, Eigen::LLT<Eigen::MatrixXd>(din));
  log_det_input_.assign(K, 0.0);
  tmp_dd_.resize(D, D);
  sum_precision_.resize(D, D);
  sum_eta_.resize(D);
  tmp_d_.resize(D);
  residual_.resize(D);
  residual_input_.resize(din);
  AdaptFrames();
}

void AdaptedModel::Adapt(const std::vector<core::Pose>& frames) {
  if (static_cast<int>(frames.size()) != model_.num_frames) {
    throw std::invalid_argument("AdaptedModel::Adapt(): got " + std::to_string(frames.size()) +
                                " frames, expected P = " + std::to_string(model_.num_frames));
  }
  for (int j = 0; j < model_.num_frames; ++j) {
    MakeTaskFrameInto(frames[j], model_.input_dim, &frames_[j]);
  }
  AdaptFrames();
}

void AdaptedModel::Adapt(const std::vector<TaskFrame>& frames) {
  if (static_cast<int>(frames.size()) != model_.num_frames) {
    throw std::invalid_argument("AdaptedModel::Adapt(): got " + std::to_string(frames.size()) +
                                " frames, expected P = " + std::to_string(model_.num_frames));
  }
  for (int j = 0; j < model_.num_frames; ++j) {
    if (frames[j].dim() != model_.dim || frames[j].A.rows() != model_.dim ||
        frames[j].A.cols() != model_.dim) {
      throw std::invalid_argument("AdaptedModel::Adapt(): frame " + std::to_string(j) + " is " +
                                  std::to_string(frames[j].dim()) +
                                  "-D, expected D = " + std::to_string(model_.dim));
    }
    frames_[j].A = frames[j].A;
    frames_[j].b = frames[j].b;
  }
  AdaptFrames();
}

void AdaptedModel::AdaptFrames() {
  const int K = model_.num_states, P = model_.num_frames, din = model_.input_dim;
  for (int i = 0; i < K; ++i) {
    sum_precision_.setZero();
    sum_eta_.setZero();
    for (int j = 0; j < P; ++j) {
      const Eigen::MatrixXd& A = frames_[j].A;
      // Eq. (2): μ̃ = A μ + b, Σ̃ = A Σ Aᵀ
      frame_mean_[j][i] = frames_[j].b;
      frame_mean_[j][i].noalias() += A * model_.mu[j][i];
      tmp_dd_.noalias() = A * model_.sigma[j][i];
      frame_covariance_[j][i].noalias() = tmp_dd_ * A.transpose();
      gauss::Symmetrize(frame_covariance_[j][i]);
      // Σ̃⁻¹ = A Σ⁻¹ Aᵀ (A orthonormal) and Σ̃⁻¹ μ̃ = A Σ⁻¹ μ + Σ̃⁻¹ b
      tmp_dd_.noalias() = A * precision_[j][i];
      sum_precision_.noalias() += tmp_dd_ * A.transpose();
      sum_eta_.noalias() += A * eta_[j][i];
      tmp_d_.noalias() = A.transpose() * frames_[j].b;
      sum_eta_.noalias() += tmp_dd_ * tmp_d_;
    }
    // Eq. (3): Σ̃ = (Σ_j Σ̃_j⁻¹)⁻¹, μ̃ = Σ̃ Σ_j Σ̃_j⁻¹ μ̃_j
    gauss::Symmetrize(sum_precision_);
    llt_[i].compute(sum_precision_);
    covariance_[i].setIdentity();
    llt_[i].solveInPlace(covariance_[i]);
    gauss::Symmetrize(covariance_[i]);
    mean_[i] = sum_eta_;
    llt_[i].solveInPlace(mean_[i]);
    llt_[i].compute(covariance_[i]);
    log_det_[i] = 2.0 * llt_[i].matrixLLT().diagonal().array().log().sum();
    llt_input_[i].compute(covariance_[i].topLeftCorner(din, din));
    log_det_input_[i] = 2.0 * llt_input_[i].matrixLLT().diagonal().array().log().sum();
  }
}

void AdaptedModel::LogEmission(const Eigen::Ref<const Eigen::VectorXd>& xi,
                               Eigen::Ref<Eigen::VectorXd> out) const {
  const double c = gauss::LogNormalizer(model_.dim);
  for (int i = 0; i < model_.num_states; ++i) {
    residual_ = xi - mean_[i];
    llt_[i].matrixL().solveInPlace(residual_);
    out(i) = c - 0.5 * (log_det_[i] + residual_.squaredNorm());
  }
}

void AdaptedModel::LogEmissionInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> out) const {
  const int din = model_.input_dim;
  const double c = gauss::LogNormalizer(din);
  for (int i = 0; i < model_.num_states; ++i) {
    residual_input_ = x - mean_[i].head(din);
    llt_input_[i].matrixL().solveInPlace(residual_input_);
    out(i) = c - 0.5 * (log_det_input_[i] + residual_input_.squaredNorm());
  }
}

}  // namespace teleassist::hsmm
