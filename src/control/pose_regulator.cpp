#include "teleassist/control/pose_regulator.hpp"

#include <cmath>
#include <cstring>

#include "checks.hpp"

namespace teleassist::control {

PoseRegulator::PoseRegulator(double dt, double r) { Reset(dt, r); }

void PoseRegulator::Reset(double dt, double r) {
  lqr_.Reset(6, dt, r);  // checks dt and r
  reset_ = true;
  cache_valid_ = false;
}

// bit for bit (memcmp: −0 differs from +0, as it may in the gains' computation)
bool PoseRegulator::Cached(const PoseRegulatorInput& input) const {
  return cache_valid_ && std::memcmp(input.mu.data(), cached_mu_.data(), sizeof(double) * 7) == 0 &&
         std::memcmp(input.Sigma.data(), cached_Sigma_.data(), sizeof(double) * 49) == 0;
}

// W = Σ̂_6⁻¹ and K for (μ̂, Σ̂), remembered for the next step
core::Status PoseRegulator::Gains(const PoseRegulatorInput& input, const core::Quat4& q,
                                  double norm, PoseRegulatorOutput* output) {
  cache_valid_ = false;
  // tangent-space covariance at the target orientation: G = blkdiag(I, H(q̂)/|q|) (J_l⁻¹(0) = I)
  Eigen::Matrix<double, 6, 7> G = Eigen::Matrix<double, 6, 7>::Zero();
  G.topLeftCorner<3, 3>().setIdentity();
  G.bottomRightCorner<3, 4>() = QuatTangentProjection(q) / norm;
  Matrix6d Sigma6;
  Sigma6.noalias() = G * input.Sigma * G.transpose();
  const Matrix6d Sigma6_sym = 0.5 * (Sigma6 + Sigma6.transpose());
  // W = Σ_6⁻¹ by Cholesky
  llt_.compute(Sigma6_sym);
  if (llt_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
  output->W.setIdentity();
  llt_.solveInPlace(output->W);
  const Matrix6d W = output->W;
  output->W = 0.5 * (W + W.transpose());
  const core::Status status = lqr_.Update(output->W);
  if (status != core::Status::kOk) return status;
  output->K = lqr_.gain();
  cached_mu_ = input.mu;
  cached_Sigma_ = input.Sigma;
  cached_W_ = output->W;
  cached_K_ = output->K;
  cache_valid_ = true;
  return core::Status::kOk;
}

core::Status PoseRegulator::Step(const PoseRegulatorInput& input, PoseRegulatorOutput* output) {
  if (!reset_) return core::Status::kNotReset;
  output->a_d.setZero();
  if (!input.mu.allFinite() || !input.Sigma.allFinite() || !input.X_WE.p.allFinite() ||
      !input.X_WE.q.allFinite() || !input.V_WE.allFinite()) {
    return core::Status::kNotFinite;
  }
  const double norm = input.mu.tail<4>().norm();
  if (!(norm > 0.0)) return core::Status::kNotFinite;
  core::Pose target;
  target.p = input.mu.head<3>();
  target.q = input.mu.tail<4>() / norm;
  if (Cached(input)) {
    output->W = cached_W_;
    output->K = cached_K_;
  } else {
    const core::Status status = Gains(input, target.q, norm, output);
    if (status != core::Status::kOk) return status;
  }
  // e = [p − p̂; Log(q ⊗ q̂*)], a_d = −K_p e − K_v V (Sec. II-E, infinite horizon)
  output->error = -PoseError(target, input.X_WE);
  output->a_d.noalias() = -output->K.leftCols<6>() * output->error;
  output->a_d.noalias() -= output->K.rightCols<6>() * input.V_WE;
  return core::Status::kOk;
}

}  // namespace teleassist::control
