#include "teleassist/hsmm/gmr.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fixed_cholesky.hpp"
#include "prepared_llt.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/gauss/logsumexp.hpp"
#include "teleassist/hsmm/adapt.hpp"

namespace teleassist::hsmm {

Gmr::Gmr(const AdaptedModel& adapted, const GmrOptions& options)
    : adapted_(&adapted),
      model_(&adapted.model()),
      options_(options),
      K_(model_->num_states),
      P_(model_->num_frames),
      din_(model_->input_dim),
      dout_(model_->output_dim()) {
  if (din_ < 1) {
    throw std::invalid_argument(
        "Gmr(): the model has no input part (input_dim = 0); GMR "
        "conditions on the input");
  }
  if (dout_ < 1) throw std::invalid_argument("Gmr(): the model has no output part");
  if (!(options_.copy_floor_factor >= 0.0) || !std::isfinite(options_.copy_floor_factor) ||
      !(options_.copy_regularization >= 0.0) || !std::isfinite(options_.copy_regularization)) {
    throw std::invalid_argument(
        "Gmr(): copy_floor_factor and copy_regularization must be finite and >= 0");
  }
  const int n = K_ * P_;
  llt_in_.assign(n, detail::PreparedLlt(din_));
  resp_llt_.assign(n, detail::PreparedLlt(din_));
  resp_mu_.assign(n, Eigen::VectorXd::Zero(din_));
  resp_inv_diag_.assign(n, Eigen::VectorXd::Zero(din_));
  if (options_.responsibility == GmrOptions::Responsibility::kAdaptedOutput && din_ != dout_) {
    throw std::invalid_argument(
        "Gmr(): responsibilities under the adapted output need an input of the output's size (a "
        "pose input)");
  }
  log_norm_.assign(n, 0.0);
  mu_in_.assign(n, Eigen::VectorXd::Zero(din_));
  mu_out_.assign(n, Eigen::VectorXd::Zero(dout_));
  gain_.assign(n, Eigen::MatrixXd::Zero(dout_, din_));
  cond_cov_.assign(n, Eigen::MatrixXd::Zero(dout_, dout_));
  m_.assign(n, Eigen::VectorXd::Zero(dout_));
  g_.assign(n, Eigen::VectorXd::Zero(din_));
  llt_frame_.assign(P_, detail::PreparedLlt(dout_));
  x_.resize(din_);
  r_.resize(din_);
  logw_.resize(K_);
  gbar_.resize(din_);
  v_.resize(dout_);
  tmp_out_.resize(dout_);
  eta_.resize(dout_);
  phase_.resize(1);
  M_.resize(dout_, din_);
  sum_precision_.resize(dout_, dout_);
  lambda_block_.resize(dout_, dout_);
  tmp_oo_.resize(dout_, dout_);
  tmp_oi_.resize(dout_, din_);
  llt_sum_ = detail::PreparedLlt(dout_);
  frame_dw_ = Eigen::MatrixXd::Zero(din_, P_);
  external_h_ = Eigen::VectorXd::Zero(K_);
  if (options_.weighting == FrameWeighting::kRelevance) relevance_ = FrameRelevance(*model_);
  // copy frames (class comment): λ_max(Σ^{O|I}) of the local parameters against the floor
  copy_.assign(n, 0);
  cond_max_eig_.assign(n, 0.0);
  const double floor = options_.copy_regularization > 0.0 ? options_.copy_regularization
                                                          : model_->training.reg_absolute;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dout_);
  for (int j = 0; j < P_; ++j) {
    for (int k = 0; k < K_; ++k) {
      const Eigen::MatrixXd& S = model_->sigma[j][k];
      const Eigen::LLT<Eigen::MatrixXd> llt(S.topLeftCorner(din_, din_));
      if (llt.info() != Eigen::Success) continue;  // Refresh() reports it
      const Eigen::MatrixXd gain_t = llt.solve(S.topRightCorner(din_, dout_));
      Eigen::MatrixXd cond = S.bottomRightCorner(dout_, dout_);
      cond.noalias() -= gain_t.transpose() * S.topRightCorner(din_, dout_);
      gauss::Symmetrize(cond);
      eig.compute(cond, Eigen::EigenvaluesOnly);
      const int idx = j * K_ + k;
      cond_max_eig_[idx] = eig.eigenvalues().maxCoeff();
      copy_[idx] = floor > 0.0 && cond_max_eig_[idx] <= options_.copy_floor_factor * floor;
    }
  }
}

core::Status Gmr::Refresh() {
  cached_ = false;
  generation_ = adapted_->generation();
  if (!adapted_->valid()) return core::Status::kNotReset;
  const double mix_sum = model_->mixing.sum();
  for (int j = 0; j < P_; ++j) {
    for (int k = 0; k < K_; ++k) {
      const int n = j * K_ + k;
      const Eigen::VectorXd& mu = adapted_->frame_mean(j, k);
      const Eigen::MatrixXd& S = adapted_->frame_covariance(j, k);
      mu_in_[n] = mu.head(din_);
      mu_out_[n] = mu.tail(dout_);
      llt_in_[n].compute(S.topLeftCorner(din_, din_));
      const double log_det = 2.0 * llt_in_[n].matrixLLT().diagonal().array().log().sum();
      if (llt_in_[n].info() != Eigen::Success || !std::isfinite(log_det)) {
        return core::Status::kNotPositiveDefinite;
      }
      resp_mu_[n] = mu_in_[n];
      resp_llt_[n] = llt_in_[n];
      resp_inv_diag_[n] = llt_in_[n].matrixLLT().diagonal().cwiseInverse();
      log_norm_[n] =
          gauss::SafeLog(model_->mixing(k) / mix_sum) + gauss::LogNormalizer(din_) - 0.5 * log_det;
      if (options_.marginal_in_copy_frames && copy_[n]) {
        // a copy frame's regression carries no evidence: the output marginal (A_k = 0)
        gain_[n].setZero();
        cond_cov_[n] = S.bottomRightCorner(dout_, dout_);
        gauss::Symmetrize(cond_cov_[n]);
        continue;
      }
      // A_k = Σ^OI Σ^II⁻¹, i.e. A_kᵀ = Σ^II⁻¹ Σ^IO
      tmp_oi_.transpose() = S.topRightCorner(din_, dout_);
      gain_[n] = tmp_oi_;
      llt_in_[n].solveInPlace(gain_[n].transpose());
      // Eq. (9): Σ^OO − A_k Σ^IO
      cond_cov_[n] = S.bottomRightCorner(dout_, dout_);
      cond_cov_[n].noalias() -= gain_[n] * S.topRightCorner(din_, dout_);
      gauss::Symmetrize(cond_cov_[n]);
    }
  }
  if (options_.responsibility == GmrOptions::Responsibility::kAdaptedOutput) {
    const core::Status status = AdaptedOutputResponsibility();
    if (status != core::Status::kOk) return status;
  }
  cached_ = true;
  return core::Status::kOk;
}

// N(μ̄_k, Σ̄_k) = Π_j N(μ̃_k^{O(j)}, Σ̃_k^{OO(j)})^{w_kj} (w = 1 for the plain product): the
// precisions summed, the state's quaternion hemisphere kept (the frame images already are in it)
core::Status Gmr::AdaptedOutputResponsibility() {
  const double mix_sum = model_->mixing.sum();
  for (int k = 0; k < K_; ++k) {
    sum_precision_.setZero();
    eta_.setZero();
    for (int j = 0; j < P_; ++j) {
      const double w = relevance_.size() != 0 ? relevance_(k, j) : 1.0;
      const Eigen::MatrixXd& S = adapted_->frame_covariance(j, k);
      llt_sum_.compute(S.bottomRightCorner(dout_, dout_));
      if (llt_sum_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      lambda_block_.setIdentity();
      llt_sum_.solveInPlace(lambda_block_);
      sum_precision_ += w * lambda_block_;
      tmp_out_ = adapted_->frame_mean(j, k).tail(dout_);
      llt_sum_.solveInPlace(tmp_out_);
      eta_ += w * tmp_out_;
    }
    gauss::Symmetrize(sum_precision_);
    llt_sum_.compute(sum_precision_);
    if (llt_sum_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
    tmp_oo_.setIdentity();
    llt_sum_.solveInPlace(tmp_oo_);  // Σ̄_k
    gauss::Symmetrize(tmp_oo_);
    tmp_out_ = eta_;
    llt_sum_.solveInPlace(tmp_out_);  // μ̄_k
    for (int j = 0; j < P_; ++j) {
      const int n = j * K_ + k;
      resp_mu_[n] = tmp_out_;
      resp_llt_[n].compute(tmp_oo_);
      if (resp_llt_[n].info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      resp_inv_diag_[n] = resp_llt_[n].matrixLLT().diagonal().cwiseInverse();
      const double log_det = 2.0 * resp_llt_[n].matrixLLT().diagonal().array().log().sum();
      log_norm_[n] =
          gauss::SafeLog(model_->mixing(k) / mix_sum) + gauss::LogNormalizer(dout_) - 0.5 * log_det;
    }
  }
  return core::Status::kOk;
}

GmrResult Gmr::MakeResult() const {
  GmrResult r;
  r.mean = Eigen::VectorXd::Zero(dout_);
  r.covariance = Eigen::MatrixXd::Zero(dout_, dout_);
  r.jacobian = Eigen::MatrixXd::Zero(dout_, din_);
  r.frame_mean.assign(P_, Eigen::VectorXd::Zero(dout_));
  r.frame_covariance.assign(P_, Eigen::MatrixXd::Zero(dout_, dout_));
  r.frame_jacobian.assign(P_, Eigen::MatrixXd::Zero(dout_, din_));
  r.responsibility = Eigen::MatrixXd::Zero(K_, P_);
  r.frame_weight = Eigen::VectorXd::Ones(P_);
  return r;
}

template <int DI>
void Gmr::Responsibilities(int j) {
  using VI = Eigen::Matrix<double, DI, 1>;
  using MII = Eigen::Matrix<double, DI, DI>;
  if (external_ != nullptr) {
    const double mx = external_->maxCoeff();
    for (int k = 0; k < K_; ++k) {
      const double h = (*external_)(k);
      logw_(k) = h <= 0.0 || std::log(h / mx) < kLogNegligibleResponsibility ? 0.0 : h;
    }
    logw_ /= logw_.sum();
    return;
  }
  // Eq. (7): h_k ∝ π_k N(x | μ_k, Σ_k), in the log domain; g_[n] keeps L⁻¹ (x − μ)
  const VI x = Eigen::Map<const VI>(x_.data());
  for (int k = 0; k < K_; ++k) {
    const int n = j * K_ + k;
    Eigen::Map<VI> z(g_[n].data());
    z = x - Eigen::Map<const VI>(resp_mu_[n].data());
    detail::SolveLowerFixed<DI>(Eigen::Map<const MII>(resp_llt_[n].matrixLLT().data()),
                                Eigen::Map<const VI>(resp_inv_diag_[n].data()), z);
    logw_(k) = log_norm_[n] - 0.5 * z.squaredNorm();
  }
  const double mx = logw_.maxCoeff();
  double total = 0.0;
  for (int k = 0; k < K_; ++k) {
    const double d = logw_(k) - mx;
    logw_(k) = d < kLogNegligibleResponsibility ? 0.0 : std::exp(d);
    total += logw_(k);
  }
  logw_ /= total;
}

// The same computation as StepDynamic() with compile-time sizes (the valve layout, D_in = 7 or 1,
// D_out = 7): Eigen unrolls the 7×7 products and solves. Two savings that change nothing beyond
// round-off: a state whose responsibility is negligible (kNegligibleResponsibility) adds nothing
// to Eq. (5)–(6) nor to the Jacobian and is skipped there, and two frames take the closed form of
// the product (ProductOfTwo). Reads the dynamic caches through fixed-size maps, so both paths share
// one cache.
template <int DI, int DO>
core::Status Gmr::StepFixed(GmrResult* result) {
  using VI = Eigen::Matrix<double, DI, 1>;
  using VO = Eigen::Matrix<double, DO, 1>;
  using MII = Eigen::Matrix<double, DI, DI>;
  using MOI = Eigen::Matrix<double, DO, DI>;
  using MOO = Eigen::Matrix<double, DO, DO>;
  const bool jac = options_.compute_jacobian;
  const VI x = Eigen::Map<const VI>(x_.data());
  for (int j = 0; j < P_; ++j) {
    Responsibilities<DI>(j);
    result->responsibility.col(j) = logw_;
    // Eq. (5)–(6), and J_j = Σ_k [h_k A_k + m_k (h_k (g_k − ḡ))ᵀ], over the states that count
    VO mu_j = VO::Zero();
    MOO S_j = MOO::Zero();
    VI gbar = VI::Zero();
    for (int k = 0; k < K_; ++k) {
      const double h = logw_(k);
      if (h == 0.0) continue;
      const int n = j * K_ + k;
      // Eq. (8): m_k = μ_k^O + A_k (x − μ_k^I)
      Eigen::Map<VO> m(m_[n].data());
      m = Eigen::Map<const VO>(mu_out_[n].data());
      m.noalias() +=
          Eigen::Map<const MOI>(gain_[n].data()) * (x - Eigen::Map<const VI>(mu_in_[n].data()));
      mu_j.noalias() += h * m;
      // the lower triangle of h (Σ_k + m mᵀ); the upper one is mirrored below
      const Eigen::Map<const MOO> C(cond_cov_[n].data());
#pragma GCC unroll 8
      for (int c = 0; c < DO; ++c) {
        const double hm = h * m(c);
#pragma GCC unroll 8
        for (int r = c; r < DO; ++r) S_j(r, c) += h * C(r, c) + hm * m(r);
      }
      if (jac) {
        // g_k = −Σ^II⁻¹ (x − μ^I) = −L⁻ᵀ (L⁻¹ (x − μ^I)); 0 for given responsibilities
        Eigen::Map<VI> g(g_[n].data());
        if (external_ != nullptr) {
          g.setZero();
        } else {
          g = -g;
          detail::SolveUpperFixed<DI>(Eigen::Map<const MII>(resp_llt_[n].matrixLLT().data()),
                                      Eigen::Map<const VI>(resp_inv_diag_[n].data()), g);
        }
        gbar.noalias() += h * g;
      }
    }
#pragma GCC unroll 8
    for (int c = 0; c < DO; ++c) {
#pragma GCC unroll 8
      for (int r = c; r < DO; ++r) {
        S_j(r, c) -= mu_j(r) * mu_j(c);
        S_j(c, r) = S_j(r, c);
      }
    }
    Eigen::Map<VO>(result->frame_mean[j].data()) = mu_j;
    Eigen::Map<MOO>(result->frame_covariance[j].data()) = S_j;
    if (jac) {
      MOI J_j = MOI::Zero();
      for (int k = 0; k < K_; ++k) {
        const double h = logw_(k);
        if (h == 0.0) continue;
        const int n = j * K_ + k;
        J_j.noalias() += h * Eigen::Map<const MOI>(gain_[n].data());
        const VI r = h * (Eigen::Map<const VI>(g_[n].data()) - gbar);
        J_j.noalias() += Eigen::Map<const VO>(m_[n].data()) * r.transpose();
      }
      Eigen::Map<MOI>(result->frame_jacobian[j].data()) = J_j;
    }
    if (relevance_.size() != 0 && P_ > 1) WeighFrame(j, result);
  }
  if (P_ == 1) {
    result->mean = result->frame_mean[0];
    result->covariance = result->frame_covariance[0];
    if (jac) result->jacobian = result->frame_jacobian[0];
    return core::Status::kOk;
  }
  if (P_ == 2) return ProductOfTwo<DI, DO>(result);
  return ProductOfMany<DI, DO>(result);
}

void Gmr::WeighFrame(int j, GmrResult* result) {
  double w = 0.0;
  for (int k = 0; k < K_; ++k) w += result->responsibility(k, j) * relevance_(k, j);
  result->frame_weight(j) = w;
  result->frame_covariance[j] /= w;
  if (!options_.compute_jacobian) return;
  // ∂w_j/∂x = Σ_k ∂h_k/∂x w_kj with ∂h_k/∂x = h_k (g_k − ḡ), g_k = −Σ^II⁻¹ (x − μ^I)
  gbar_.setZero();
  for (int k = 0; k < K_; ++k) {
    const double h = result->responsibility(k, j);
    if (h != 0.0) gbar_.noalias() += h * g_[j * K_ + k];
  }
  frame_dw_.col(j).setZero();
  for (int k = 0; k < K_; ++k) {
    const double h = result->responsibility(k, j);
    if (h == 0.0) continue;
    frame_dw_.col(j).noalias() += (h * relevance_(k, j)) * (g_[j * K_ + k] - gbar_);
  }
}

template <int DI, int DO>
Eigen::Matrix<double, DO, DI> Gmr::WeightedDerivative(int j, const Eigen::Matrix<double, DO, 1>& v,
                                                      const GmrResult* result) const {
  using VI = Eigen::Matrix<double, DI, 1>;
  using VO = Eigen::Matrix<double, DO, 1>;
  using MOO = Eigen::Matrix<double, DO, DO>;
  Eigen::Matrix<double, DO, DI> M = FrameCovarianceDerivative<DI, DO>(j, v, result);
  if (relevance_.size() == 0) return M;
  // the per-frame covariance derivative above is of Σ_j = w_j Σ_j'
  const double w = result->frame_weight(j);
  const VO Sv = Eigen::Map<const MOO>(result->frame_covariance[j].data()) * v;
  M.noalias() -= Sv * Eigen::Map<const VI>(frame_dw_.col(j).data()).transpose();
  return M / w;
}

// Two frames: Σ̂ = (Λ_1 + Λ_2)⁻¹ = S_1 W S_2 and μ̂ = μ_1 + S_1 y, with W = (S_1 + S_2)⁻¹ and
// y = W (μ_2 − μ_1): one factorisation instead of three. For the Jacobian (as ProductOfMany), Σ̂ Λ_1
// = S_2 W, Σ̂ Λ_2 = S_1 W, v_1 = Λ_1 (μ_1 − μ̂) = −y and v_2 = y. S_1 W S_2 keeps the tighter
// covariance's precision when the two differ by orders of magnitude (no S_1 − S_1 W S_1).
template <int DI, int DO>
core::Status Gmr::ProductOfTwo(GmrResult* result) {
  using VO = Eigen::Matrix<double, DO, 1>;
  using MOI = Eigen::Matrix<double, DO, DI>;
  using MOO = Eigen::Matrix<double, DO, DO>;
  const Eigen::Map<const MOO> S1(result->frame_covariance[0].data());
  const Eigen::Map<const MOO> S2(result->frame_covariance[1].data());
  const Eigen::Map<const VO> mu1(result->frame_mean[0].data());
  const Eigen::Map<const VO> mu2(result->frame_mean[1].data());
  detail::FixedCholesky<DO> llt;
  // the per-frame covariances must be PD themselves (their precisions enter the product)
  if (!llt.Compute(S1) || !llt.Compute(S2)) return core::Status::kNotPositiveDefinite;
  if (!llt.Compute(S1 + S2)) return core::Status::kNotPositiveDefinite;
  // with W = L⁻ᵀ L⁻¹: S_1 W S_2 = (L⁻¹ S_1)ᵀ (L⁻¹ S_2) = Aᵀ B, symmetric
  MOO A = S1, B = S2;
  llt.SolveLowerInPlace(A);
  llt.SolveLowerInPlace(B);
  Eigen::Map<MOO> cov(result->covariance.data());
#pragma GCC unroll 8
  for (int c = 0; c < DO; ++c) {
#pragma GCC unroll 8
    for (int r = c; r < DO; ++r) {
      const double v = A.col(r).dot(B.col(c));
      cov(r, c) = v;
      cov(c, r) = v;
    }
  }
  // y = W (μ_2 − μ_1); μ̂ = μ_1 + S_1 y = μ_1 + Aᵀ (L⁻¹ (μ_2 − μ_1))
  VO z = mu2 - mu1;
  llt.SolveLowerInPlace(z);
  VO mhat = mu1;
  mhat.noalias() += A.transpose() * z;
  Eigen::Map<VO>(result->mean.data()) = mhat;
  if (!options_.compute_jacobian) return core::Status::kOk;
  VO y = z;
  llt.SolveUpperInPlace(y);
  // S_2 W T_1 + S_1 W T_2 = Bᵀ (L⁻¹ T_1) + Aᵀ (L⁻¹ T_2), T_j = J_j − M_j
  MOI total = MOI::Zero();
  for (int j = 0; j < 2; ++j) {
    const VO v = j == 0 ? VO(-y) : VO(y);
    MOI t = Eigen::Map<const MOI>(result->frame_jacobian[j].data()) -
            WeightedDerivative<DI, DO>(j, v, result);
    llt.SolveLowerInPlace(t);
    total.noalias() += (j == 0 ? B : A).transpose() * t;
  }
  Eigen::Map<MOI>(result->jacobian.data()) = total;
  return core::Status::kOk;
}

// M_j: column l is (∂Σ_j/∂x_l) v with ∂Σ_j = Σ_k [∂h_k (Σ̂_k + m_k m_kᵀ) + h_k (∂m_k m_kᵀ +
// m_k ∂m_kᵀ)] − (∂μ_j μ_jᵀ + μ_j ∂μ_jᵀ), over the states that count (h_k > 0).
template <int DI, int DO>
Eigen::Matrix<double, DO, DI> Gmr::FrameCovarianceDerivative(int j,
                                                             const Eigen::Matrix<double, DO, 1>& v,
                                                             const GmrResult* result) const {
  using VI = Eigen::Matrix<double, DI, 1>;
  using VO = Eigen::Matrix<double, DO, 1>;
  using MOI = Eigen::Matrix<double, DO, DI>;
  using MOO = Eigen::Matrix<double, DO, DO>;
  const VO mu_j = Eigen::Map<const VO>(result->frame_mean[j].data());
  const Eigen::Map<const MOI> J_j(result->frame_jacobian[j].data());
  VI gbar = VI::Zero();
  for (int k = 0; k < K_; ++k) {
    const double h = result->responsibility(k, j);
    if (h != 0.0) gbar.noalias() += h * Eigen::Map<const VI>(g_[j * K_ + k].data());
  }
  MOI M = MOI::Zero();
  for (int k = 0; k < K_; ++k) {
    const double h = result->responsibility(k, j);
    if (h == 0.0) continue;
    const int n = j * K_ + k;
    const Eigen::Map<const VO> m(m_[n].data());
    const Eigen::Map<const MOI> G(gain_[n].data());
    const double mv = m.dot(v);
    VO t = Eigen::Map<const MOO>(cond_cov_[n].data()) * v;
    t += mv * m;
    VI r = h * (Eigen::Map<const VI>(g_[n].data()) - gbar);
    M.noalias() += t * r.transpose();
    M.noalias() += (h * mv) * G;
    r.noalias() = G.transpose() * v;
    M.noalias() += (h * m) * r.transpose();
  }
  M.noalias() -= mu_j.dot(v) * J_j;
  const VI r = J_j.transpose() * v;
  M.noalias() -= mu_j * r.transpose();
  return M;
}

// More than two frames: Σ̂ = (Σ_j Λ_j)⁻¹, μ̂ = Σ̂ Σ_j Λ_j μ_j, and as StepDynamic():
// ∂μ̂/∂x_l = Σ̂ Σ_j Λ_j [J_j e_l − (∂Σ_j/∂x_l) v_j], v_j = Λ_j (μ_j − μ̂).
template <int DI, int DO>
core::Status Gmr::ProductOfMany(GmrResult* result) {
  using VO = Eigen::Matrix<double, DO, 1>;
  using MOI = Eigen::Matrix<double, DO, DI>;
  using MOO = Eigen::Matrix<double, DO, DO>;
  std::array<detail::FixedCholesky<DO>, kMaxFixedFrames> llt_frame;
  MOO sum_precision = MOO::Zero();
  VO eta = VO::Zero();
  for (int j = 0; j < P_; ++j) {
    if (!llt_frame[j].Compute(Eigen::Map<const MOO>(result->frame_covariance[j].data()))) {
      return core::Status::kNotPositiveDefinite;
    }
    MOO lambda = MOO::Identity();
    llt_frame[j].SolveInPlace(lambda);
    sum_precision += lambda;
    VO t = Eigen::Map<const VO>(result->frame_mean[j].data());
    llt_frame[j].SolveInPlace(t);
    eta += t;
  }
  gauss::Symmetrize(sum_precision);
  detail::FixedCholesky<DO> llt_sum;
  if (!llt_sum.Compute(sum_precision)) return core::Status::kNotPositiveDefinite;
  MOO c = MOO::Identity();
  llt_sum.SolveInPlace(c);
  gauss::Symmetrize(c);
  Eigen::Map<MOO>(result->covariance.data()) = c;
  VO mhat = eta;
  llt_sum.SolveInPlace(mhat);
  Eigen::Map<VO>(result->mean.data()) = mhat;
  if (!options_.compute_jacobian) return core::Status::kOk;
  MOI total = MOI::Zero();
  for (int j = 0; j < P_; ++j) {
    VO v = Eigen::Map<const VO>(result->frame_mean[j].data()) - mhat;
    llt_frame[j].SolveInPlace(v);
    MOI t = Eigen::Map<const MOI>(result->frame_jacobian[j].data()) -
            WeightedDerivative<DI, DO>(j, v, result);
    llt_frame[j].SolveInPlace(t);  // Λ_j (J_j − M_j)
    total += t;
  }
  llt_sum.SolveInPlace(total);  // Σ̂ ·
  Eigen::Map<MOI>(result->jacobian.data()) = total;
  return core::Status::kOk;
}

core::Status Gmr::StepDynamic(GmrResult* result) {
  const bool jac = options_.compute_jacobian;
  for (int j = 0; j < P_; ++j) {
    // Eq. (7): h_k ∝ π_k N(x | μ_k^I, Σ_k^II), in the log domain
    for (int k = 0; k < K_; ++k) {
      const int n = j * K_ + k;
      r_ = x_ - mu_in_[n];
      // Eq. (8): m_k = μ_k^O + A_k (x − μ_k^I)
      m_[n] = mu_out_[n];
      m_[n].noalias() += gain_[n] * r_;
      r_ = x_ - resp_mu_[n];
      resp_llt_[n].matrixL().solveInPlace(r_);
      logw_(k) = log_norm_[n] - 0.5 * r_.squaredNorm();
      if (jac) {
        // g_k = −Σ⁻¹ (x − μ) = −L⁻ᵀ (L⁻¹ (x − μ)) of the responsibility's Gaussian
        g_[n] = -r_;
        resp_llt_[n].matrixU().solveInPlace(g_[n]);
      }
    }
    if (external_ != nullptr) {
      logw_ = *external_;
      logw_ /= logw_.sum();
      for (int k = 0; k < K_; ++k) g_[j * K_ + k].setZero();
    } else {
      const double mx = logw_.maxCoeff();
      logw_ = (logw_.array() - mx).exp();
      logw_ /= logw_.sum();
    }
    result->responsibility.col(j) = logw_;
    // Eq. (5)–(6)
    Eigen::VectorXd& mu_j = result->frame_mean[j];
    Eigen::MatrixXd& S_j = result->frame_covariance[j];
    mu_j.setZero();
    S_j.setZero();
    for (int k = 0; k < K_; ++k) {
      const int n = j * K_ + k;
      const double h = logw_(k);
      mu_j.noalias() += h * m_[n];
      S_j.noalias() += h * cond_cov_[n];
      S_j.noalias() += h * m_[n] * m_[n].transpose();
    }
    S_j.noalias() -= mu_j * mu_j.transpose();
    gauss::Symmetrize(S_j);
    if (jac) {
      // J_j = Σ_k [h_k A_k + m_k (h_k (g_k − ḡ))ᵀ]
      gbar_.setZero();
      for (int k = 0; k < K_; ++k) gbar_.noalias() += logw_(k) * g_[j * K_ + k];
      Eigen::MatrixXd& J_j = result->frame_jacobian[j];
      J_j.setZero();
      for (int k = 0; k < K_; ++k) {
        const int n = j * K_ + k;
        J_j.noalias() += logw_(k) * gain_[n];
        r_ = logw_(k) * (g_[n] - gbar_);
        J_j.noalias() += m_[n] * r_.transpose();
      }
    }
    if (relevance_.size() != 0 && P_ > 1) WeighFrame(j, result);
  }
  // product over frames: Σ̂ = (Σ_j Λ_j)⁻¹, μ̂ = Σ̂ Σ_j Λ_j μ_j
  if (P_ == 1) {
    result->mean = result->frame_mean[0];
    result->covariance = result->frame_covariance[0];
    if (jac) result->jacobian = result->frame_jacobian[0];
  } else {
    sum_precision_.setZero();
    eta_.setZero();
    for (int j = 0; j < P_; ++j) {
      llt_frame_[j].compute(result->frame_covariance[j]);
      if (llt_frame_[j].info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      lambda_block_.setIdentity();
      llt_frame_[j].solveInPlace(lambda_block_);
      sum_precision_ += lambda_block_;
      tmp_out_ = result->frame_mean[j];
      llt_frame_[j].solveInPlace(tmp_out_);
      eta_ += tmp_out_;
    }
    gauss::Symmetrize(sum_precision_);
    llt_sum_.compute(sum_precision_);
    if (llt_sum_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
    result->covariance.setIdentity();
    llt_sum_.solveInPlace(result->covariance);
    gauss::Symmetrize(result->covariance);
    result->mean = eta_;
    llt_sum_.solveInPlace(result->mean);
    if (jac) {
      // ∂μ̂/∂x_l = Σ̂ Σ_j Λ_j [J_j e_l − (∂Σ_j/∂x_l) v_j], v_j = Λ_j (μ_j − μ̂); column l of M_j is
      // (∂Σ_j/∂x_l) v_j with ∂Σ_j = Σ_k [∂h_k (Σ̂_k + m_k m_kᵀ) + h_k (∂m_k m_kᵀ + m_k ∂m_kᵀ)]
      //                          − (∂μ_j μ_jᵀ + μ_j ∂μ_jᵀ)
      result->jacobian.setZero();
      for (int j = 0; j < P_; ++j) {
        const Eigen::VectorXd& mu_j = result->frame_mean[j];
        const Eigen::MatrixXd& J_j = result->frame_jacobian[j];
        v_ = mu_j - result->mean;
        llt_frame_[j].solveInPlace(v_);
        gbar_.setZero();
        for (int k = 0; k < K_; ++k) {
          gbar_.noalias() += result->responsibility(k, j) * g_[j * K_ + k];
        }
        M_.setZero();
        for (int k = 0; k < K_; ++k) {
          const int n = j * K_ + k;
          const double h = result->responsibility(k, j);
          const double mv = m_[n].dot(v_);
          tmp_out_.noalias() = cond_cov_[n] * v_;
          tmp_out_ += mv * m_[n];
          r_ = h * (g_[n] - gbar_);
          M_.noalias() += tmp_out_ * r_.transpose();
          M_.noalias() += (h * mv) * gain_[n];
          r_.noalias() = gain_[n].transpose() * v_;
          M_.noalias() += (h * m_[n]) * r_.transpose();
        }
        M_.noalias() -= mu_j.dot(v_) * J_j;
        r_.noalias() = J_j.transpose() * v_;
        M_.noalias() -= mu_j * r_.transpose();
        if (relevance_.size() != 0) {
          // of Σ_j' = Σ_j / w_j: (M_j − (Σ_j' v) ∇w_jᵀ) / w_j
          tmp_out_.noalias() = result->frame_covariance[j] * v_;
          M_.noalias() -= tmp_out_ * frame_dw_.col(j).transpose();
          M_ /= result->frame_weight(j);
        }
        tmp_oi_ = J_j - M_;
        llt_frame_[j].solveInPlace(tmp_oi_);  // Λ_j (J_j − M_j)
        result->jacobian += tmp_oi_;
      }
      llt_sum_.solveInPlace(result->jacobian);  // Σ̂ ·
    }
  }
  return core::Status::kOk;
}

core::Status Gmr::StepPhase(double s, GmrResult* result) {
  phase_(0) = s;
  return Step(phase_, result);
}

core::Status Gmr::Step(const Eigen::Ref<const Eigen::VectorXd>& input, GmrResult* result) {
  external_ = nullptr;
  return Run(input, result);
}

core::Status Gmr::Step(const Eigen::Ref<const Eigen::VectorXd>& input,
                       const Eigen::Ref<const Eigen::VectorXd>& responsibility, GmrResult* result) {
  result->valid = false;
  if (responsibility.size() != K_) return core::Status::kSizeMismatch;
  if (!responsibility.allFinite() || (responsibility.array() < 0.0).any() ||
      !(responsibility.sum() > 0.0)) {
    return core::Status::kNotFinite;
  }
  external_h_ = responsibility;
  external_ = &external_h_;
  const core::Status status = Run(input, result);
  external_ = nullptr;
  return status;
}

core::Status Gmr::Run(const Eigen::Ref<const Eigen::VectorXd>& input, GmrResult* result) {
  result->valid = false;
  if (input.size() != din_ || result->mean.size() != dout_ ||
      static_cast<int>(result->frame_mean.size()) != P_) {
    return core::Status::kSizeMismatch;
  }
  if (!input.allFinite()) return core::Status::kNotFinite;
  if (!cached_ || generation_ != adapted_->generation()) {
    const core::Status refreshed = Refresh();
    if (refreshed != core::Status::kOk) return refreshed;
  }
  x_ = input;
  double input_sign = 1.0;
  // q and −q are the same rotation: use the sign of the nearest state's input quaternion
  if (options_.align_input_quaternion && din_ == kPoseDim) {
    double best = -1.0, sign = 1.0;
    for (int n = 0; n < K_ * P_; ++n) {
      const double d = x_.tail<4>().dot(mu_in_[n].tail<4>());
      if (std::abs(d) > best) {
        best = std::abs(d);
        sign = d < 0.0 ? -1.0 : 1.0;
      }
    }
    x_.tail<4>() *= sign;
    input_sign = sign;
  }
  const bool jac = options_.compute_jacobian;
  core::Status status;
  if (din_ == kPoseDim && dout_ == kPoseDim && P_ <= kMaxFixedFrames) {
    status = StepFixed<kPoseDim, kPoseDim>(result);
  } else if (din_ == 1 && dout_ == kPoseDim && P_ <= kMaxFixedFrames) {
    status = StepFixed<1, kPoseDim>(result);
  } else {
    status = StepDynamic(result);
  }
  if (status != core::Status::kOk) return status;
  // renormalised quaternion in the hemisphere of the previous one; chain rule on the Jacobian
  const int qo = options_.quaternion_offset;
  if (options_.normalize_quaternion && qo >= 0 && qo + 4 <= dout_) {
    Eigen::Vector4d q = result->mean.segment<4>(qo);
    const double norm = q.norm();
    if (norm > 0.0) {
      q /= norm;
      const core::Quat4 unit = q;
      q = have_previous_ ? core::QuatSameHemisphere(unit, previous_q_) : core::QuatCanonical(unit);
      const double sign = q.dot(unit) < 0.0 ? -1.0 : 1.0;
      if (jac) {
        // d(q/|q|) = (I − q̂ q̂ᵀ) dq / |q|
        const Eigen::Matrix4d N = (Eigen::Matrix4d::Identity() - q * q.transpose()) * (sign / norm);
        tmp_oi_.topRows<4>().noalias() = N * result->jacobian.middleRows<4>(qo);  // no temporary
        result->jacobian.middleRows<4>(qo) = tmp_oi_.topRows<4>();
      }
      result->mean.segment<4>(qo) = q;
      previous_q_ = q;
      have_previous_ = true;
    }
  }
  // d/dx of f(S x) is J S: the quaternion columns flip with the input
  if (jac && input_sign < 0.0) {
    result->jacobian.rightCols<4>() *= -1.0;
    for (int j = 0; j < P_; ++j) result->frame_jacobian[j].rightCols<4>() *= -1.0;
  }
  result->valid = true;
  return core::Status::kOk;
}

}  // namespace teleassist::hsmm
