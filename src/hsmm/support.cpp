#include "teleassist/hsmm/support.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "prepared_llt.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/adapt.hpp"

namespace teleassist::hsmm {

double SupportBound999(int dof) {
  if (dof < 1) {
    throw std::invalid_argument("SupportBound999(): dof is " + std::to_string(dof) +
                                ", expected >= 1");
  }
  // χ²_dof(0.999), dof = 1..14 (standard tables)
  static constexpr double kChi2[14] = {10.828, 13.816, 16.266, 18.467, 20.515, 22.458, 24.322,
                                       26.124, 27.877, 29.588, 31.264, 32.909, 34.528, 36.123};
  if (dof <= 14) return std::sqrt(kChi2[dof - 1]);
  // Wilson–Hilferty: χ² ≈ k (1 − 2/(9k) + z sqrt(2/(9k)))³, z = Φ⁻¹(0.999)
  constexpr double kZ999 = 3.090232306167813;
  const double k = dof;
  const double c = 1.0 - 2.0 / (9.0 * k) + kZ999 * std::sqrt(2.0 / (9.0 * k));
  return std::sqrt(k * c * c * c);
}

SupportChecker::SupportChecker(const AdaptedModel& adapted, const SupportOptions& options)
    : adapted_(&adapted),
      K_(adapted.num_states()),
      din_(adapted.model().input_dim),
      input_q_(InputQuaternionOffset(adapted.model())),
      bound_(0.0),
      marginal_(options.marginal) {
  if (din_ < 1) {
    throw std::invalid_argument(
        "SupportChecker(): the model has no input part (input_dim = 0); the support is that of "
        "the input marginal");
  }
  bound_ = options.bound == 0.0 ? SupportBound999(din_) : options.bound;
  if (!(bound_ > 0.0) || !std::isfinite(bound_)) {
    throw std::invalid_argument("SupportChecker(): bound must be finite and > 0 (0 = default)");
  }
  llt_.assign(K_, detail::PreparedLlt(din_));
  mu_.assign(K_, Eigen::VectorXd::Zero(din_));
  r_.resize(din_);
}

core::Status SupportChecker::Refresh() {
  cached_ = false;
  generation_ = adapted_->generation();
  if (!adapted_->valid()) return core::Status::kNotReset;
  for (int i = 0; i < K_; ++i) {
    if (marginal_ == SupportMarginal::kStateInput) {
      mu_[i] = adapted_->frame_mean(0, i).head(din_);
      llt_[i].compute(adapted_->frame_covariance(0, i).topLeftCorner(din_, din_));
    } else {
      mu_[i] = adapted_->mean(i).head(din_);
      llt_[i].compute(adapted_->covariance(i).topLeftCorner(din_, din_));
    }
    if (llt_[i].info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
  }
  cached_ = true;
  return core::Status::kOk;
}

core::Status SupportChecker::Step(const Eigen::Ref<const Eigen::VectorXd>& input,
                                  SupportCheck* check) {
  *check = SupportCheck{};
  if (input.size() != din_) return core::Status::kSizeMismatch;
  if (!input.allFinite()) return core::Status::kNotFinite;
  if (!cached_ || generation_ != adapted_->generation()) {
    const core::Status refreshed = Refresh();
    if (refreshed != core::Status::kOk) return refreshed;
  }
  double best = std::numeric_limits<double>::infinity();
  int nearest = -1;
  for (int i = 0; i < K_; ++i) {
    // residual with the quaternion in state i's hemisphere
    r_ = input - mu_[i];
    if (input_q_ >= 0) {
      r_.segment<4>(input_q_) =
          core::QuatSameHemisphere(input.segment<4>(input_q_), mu_[i].segment<4>(input_q_)) -
          mu_[i].segment<4>(input_q_);
    }
    llt_[i].matrixL().solveInPlace(r_);
    const double d2 = r_.squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = i;
    }
  }
  check->min_mahalanobis = std::sqrt(best);
  check->nearest_state = nearest;
  check->inside = check->min_mahalanobis <= bound_;
  return core::Status::kOk;
}

}  // namespace teleassist::hsmm
