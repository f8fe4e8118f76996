#include "teleassist/control/operational_space_tracker.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "checks.hpp"
#include "teleassist/control/saturation.hpp"

namespace teleassist::control {
namespace {

constexpr const char* kResetFn = "OperationalSpaceTracker::Reset()";

void ZeroOutput(TrackerOutput* output) {
  output->tau.setZero();
  output->a_cmd.setZero();
  output->F.setZero();
  output->saturated_joints = 0;
  output->speed_limited_joints = 0;
}

bool StateSizesMatch(const core::ArmState& arm, int n) {
  return arm.q.size() == n && arm.qd.size() == n && arm.J.rows() == 6 && arm.J.cols() == n &&
         arm.M.rows() == n && arm.M.cols() == n && arm.bias.size() == n;
}

bool StateFinite(const core::ArmState& arm) {
  return arm.q.allFinite() && arm.qd.allFinite() && arm.J.allFinite() && arm.M.allFinite() &&
         arm.bias.allFinite() && arm.Jdot_qd.allFinite() && arm.V_WE.allFinite() &&
         arm.X_WE.p.allFinite() && arm.X_WE.q.allFinite();
}

}  // namespace

void OperationalSpaceTracker::Reset(const core::ArmLimits& limits,
                                    const Eigen::Ref<const Eigen::VectorXd>& q_rest,
                                    const OperationalSpaceOptions& options, TrackerOutput* output) {
  const Eigen::Index n = limits.q_min.size();
  if (n < 1) throw std::invalid_argument(std::string(kResetFn) + ": limits.q_min is empty");
  detail::RequireShape(kResetFn, "limits.q_max", limits.q_max.rows(), 1, n, 1);
  detail::RequireShape(kResetFn, "limits.tau_max", limits.tau_max.rows(), 1, n, 1);
  detail::RequireShape(kResetFn, "q_rest", q_rest.rows(), q_rest.cols(), n, 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string name = "limits.tau_max(" + std::to_string(i) + ")";
    detail::RequirePositive(kResetFn, name.c_str(), limits.tau_max(i));
    if (!std::isfinite(limits.q_min(i)) || !std::isfinite(limits.q_max(i)) ||
        !(limits.q_min(i) < limits.q_max(i))) {
      throw std::invalid_argument(std::string(kResetFn) + ": joint " + std::to_string(i) +
                                  ": position limits [" + std::to_string(limits.q_min(i)) + ", " +
                                  std::to_string(limits.q_max(i)) +
                                  "] are not finite with q_min < q_max");
    }
  }
  if (!q_rest.allFinite())
    throw std::invalid_argument(std::string(kResetFn) + ": q_rest not finite");
  detail::RequirePositive(kResetFn, "options.sigma_min", options.sigma_min);
  detail::RequirePositive(kResetFn, "options.damping", options.damping);
  for (int i = 0; i < 6; ++i) {
    detail::RequireNonNegative(kResetFn, "options.kp(i)", options.kp(i));
    detail::RequireNonNegative(kResetFn, "options.kd(i)", options.kd(i));
  }
  detail::RequireNonNegative(kResetFn, "options.posture_frequency", options.posture_frequency);
  detail::RequireNonNegative(kResetFn, "options.posture_damping_ratio",
                             options.posture_damping_ratio);
  detail::RequireNonNegative(kResetFn, "options.limit_margin", options.limit_margin);
  detail::RequireNonNegative(kResetFn, "options.limit_stiffness", options.limit_stiffness);
  detail::RequireNonNegative(kResetFn, "options.speed_limit_fraction",
                             options.speed_limit_fraction);
  detail::RequireNonNegative(kResetFn, "options.speed_limit_gain", options.speed_limit_gain);
  if (options.speed_limit_fraction > 0.0) {
    detail::RequireShape(kResetFn, "limits.qd_max", limits.qd_max.rows(), 1, n, 1);
  }

  n_ = static_cast<int>(n);
  options_ = options;
  limits_ = limits;
  q_rest_ = q_rest;
  saturated_ticks_ = 0;
  ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(n);
  MinvJt_.setZero(n, 6);
  Lambda_inv_.setZero();
  Lambda_.setZero();
  tau0_.setZero(n);
  qacc0_.setZero(n);
  if (output != nullptr) {
    output->tau.setZero(n);
    ZeroOutput(output);
    output->saturated_ticks = 0;
  }
}

int OperationalSpaceTracker::BrakeSpeeds(const core::ArmState& arm, Eigen::VectorXd* tau) const {
  const double f = options_.speed_limit_fraction;
  if (!(f > 0.0)) return 0;
  int braked = 0;
  for (int i = 0; i < n_; ++i) {
    const double excess = std::abs(arm.qd(i)) - f * limits_.qd_max(i);
    if (!(excess > 0.0)) continue;
    (*tau)(i) -= std::copysign(arm.M(i, i) * options_.speed_limit_gain * excess, arm.qd(i));
    ++braked;
  }
  return braked;
}

core::Status OperationalSpaceTracker::Step(const TrackerInput& input, TrackerOutput* output) {
  if (n_ == 0) return core::Status::kNotReset;
  if (input.arm == nullptr || output->tau.size() != n_ || !StateSizesMatch(*input.arm, n_) ||
      (input.q_posture != nullptr && input.q_posture->size() != n_)) {
    if (output->tau.size() == n_) ZeroOutput(output);
    return core::Status::kSizeMismatch;
  }
  const core::ArmState& arm = *input.arm;
  if (!StateFinite(arm) || !input.a_d.allFinite() || !input.V_ref.allFinite() ||
      !input.X_ref.p.allFinite() || !input.X_ref.q.allFinite() ||
      (input.q_posture != nullptr && !input.q_posture->allFinite())) {
    ZeroOutput(output);
    return core::Status::kNotFinite;
  }

  // M = L D Lᵀ; M⁻¹ Jᵀ (n×6)
  ldlt_.compute(arm.M);
  if (ldlt_.info() != Eigen::Success || !(ldlt_.vectorD().minCoeff() > 0.0)) {
    ZeroOutput(output);
    return core::Status::kNotPositiveDefinite;
  }
  MinvJt_ = ldlt_.solve(arm.J.transpose());

  // Λ⁻¹ = J M⁻¹ Jᵀ = V diag(σ) Vᵀ; Λ = V diag(f(σ)) Vᵀ, damped below sigma_min
  Lambda_inv_.noalias() = arm.J * MinvJt_;
  Lambda_inv_ = 0.5 * (Lambda_inv_ + Lambda_inv_.transpose()).eval();
  eig_.compute(Lambda_inv_);
  Vector6d f;
  const double s0 = options_.sigma_min, lambda0 = options_.damping;
  for (int i = 0; i < 6; ++i) {
    const double s = std::max(eig_.eigenvalues()(i), 0.0);
    if (s >= s0) {
      f(i) = 1.0 / s;
    } else {
      const double ratio = s / s0;
      const double lambda_sq = lambda0 * lambda0 * (1.0 - ratio * ratio);
      f(i) = s / (s * s + lambda_sq);
    }
  }
  output->min_task_eigenvalue = eig_.eigenvalues()(0);
  Lambda_.noalias() = eig_.eigenvectors() * f.asDiagonal() * eig_.eigenvectors().transpose();

  // a_cmd = a_d + K_p ⊙ e + K_d ⊙ (V_ref − V)
  output->a_cmd = input.a_d;
  if (options_.kp.any() || options_.kd.any()) {
    output->a_cmd += options_.kp.cwiseProduct(PoseError(input.X_ref, arm.X_WE));
    output->a_cmd += options_.kd.cwiseProduct(input.V_ref - arm.V_WE);
  }

  // task: τ = Jᵀ Λ (a_cmd − J̇q̇) + bias
  output->F.noalias() = Lambda_ * (output->a_cmd - arm.Jdot_qd);
  output->tau = arm.bias;
  output->tau.noalias() += arm.J.transpose() * output->F;

  // null space: τ_0 = M(ω²(q_rest − q) − 2ζω q̇) + joint-limit repulsion
  const double w = options_.posture_frequency;
  const Eigen::VectorXd& q_rest = input.q_posture != nullptr ? *input.q_posture : q_rest_;
  qacc0_ = (w * w) * (q_rest - arm.q) - (2.0 * options_.posture_damping_ratio * w) * arm.qd;
  tau0_.noalias() = arm.M * qacc0_;
  const double margin = options_.limit_margin;
  for (int i = 0; i < n_; ++i) {
    const double to_min = arm.q(i) - limits_.q_min(i), to_max = limits_.q_max(i) - arm.q(i);
    if (to_min < margin) tau0_(i) += options_.limit_stiffness * (margin - to_min);
    if (to_max < margin) tau0_(i) -= options_.limit_stiffness * (margin - to_max);
  }
  // Nᵀ τ_0 = τ_0 − Jᵀ J̄ᵀ τ_0 with J̄ᵀ = Λ J M⁻¹ = Λ (M⁻¹Jᵀ)ᵀ
  Vector6d v;
  v.noalias() = MinvJt_.transpose() * tau0_;
  const Vector6d Fv = Lambda_ * v;
  output->tau += tau0_;
  output->tau.noalias() -= arm.J.transpose() * Fv;

  output->speed_limited_joints = BrakeSpeeds(arm, &output->tau);
  if (!output->tau.allFinite()) {
    ZeroOutput(output);
    return core::Status::kNotFinite;
  }
  // torque limits, counted
  const int saturated = ClampTorques(limits_.tau_max, output->tau);
  output->saturated_joints = saturated;
  if (saturated > 0) ++saturated_ticks_;
  output->saturated_ticks = saturated_ticks_;
  return saturated > 0 ? core::Status::kSaturated : core::Status::kOk;
}

}  // namespace teleassist::control
