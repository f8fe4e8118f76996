#include "teleassist/control/impedance_drive.hpp"

#include <stdexcept>
#include <string>

#include "checks.hpp"
#include "teleassist/control/saturation.hpp"

namespace teleassist::control {
namespace {

constexpr const char* kResetFn = "ImpedanceDrive::Reset()";

void ZeroOutput(ImpedanceOutput* output) {
  output->tau.setZero();
  output->F.setZero();
  output->error.setZero();
  output->saturated_joints = 0;
}

}  // namespace

void ImpedanceDrive::Reset(const core::ArmLimits& limits, const ImpedanceOptions& options,
                           ImpedanceOutput* output) {
  const Eigen::Index n = limits.tau_max.size();
  if (n < 1) throw std::invalid_argument(std::string(kResetFn) + ": limits.tau_max is empty");
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string name = "limits.tau_max(" + std::to_string(i) + ")";
    detail::RequirePositive(kResetFn, name.c_str(), limits.tau_max(i));
  }
  for (int i = 0; i < 6; ++i) {
    detail::RequireNonNegative(kResetFn, "options.stiffness(i)", options.stiffness(i));
    detail::RequireNonNegative(kResetFn, "options.damping(i)", options.damping(i));
  }
  detail::RequireNonNegative(kResetFn, "options.joint_damping", options.joint_damping);
  n_ = static_cast<int>(n);
  options_ = options;
  tau_max_ = limits.tau_max;
  saturated_ticks_ = 0;
  if (output != nullptr) {
    output->tau.setZero(n);
    ZeroOutput(output);
    output->saturated_ticks = 0;
  }
}

core::Status ImpedanceDrive::Step(const ImpedanceInput& input, ImpedanceOutput* output) {
  if (n_ == 0) return core::Status::kNotReset;
  const core::ArmState* arm = input.arm;
  if (arm == nullptr || output->tau.size() != n_ || arm->qd.size() != n_ || arm->J.rows() != 6 ||
      arm->J.cols() != n_ || arm->bias.size() != n_) {
    if (output->tau.size() == n_) ZeroOutput(output);
    return core::Status::kSizeMismatch;
  }
  if (!arm->qd.allFinite() || !arm->J.allFinite() || !arm->bias.allFinite() ||
      !arm->V_WE.allFinite() || !arm->X_WE.p.allFinite() || !arm->X_WE.q.allFinite() ||
      !input.X_hand.p.allFinite() || !input.X_hand.q.allFinite() || !input.V_hand.allFinite()) {
    ZeroOutput(output);
    return core::Status::kNotFinite;
  }
  // F = K ⊙ PoseError(X_hand, X) + D ⊙ (V_hand − V)
  output->error = PoseError(input.X_hand, arm->X_WE);
  output->F = options_.stiffness.cwiseProduct(output->error) +
              options_.damping.cwiseProduct(input.V_hand - arm->V_WE);
  // τ = Jᵀ F − d_q q̇ + bias
  output->tau = arm->bias - options_.joint_damping * arm->qd;
  output->tau.noalias() += arm->J.transpose() * output->F;
  const int saturated = ClampTorques(tau_max_, output->tau);
  output->saturated_joints = saturated;
  if (saturated > 0) ++saturated_ticks_;
  output->saturated_ticks = saturated_ticks_;
  return saturated > 0 ? core::Status::kSaturated : core::Status::kOk;
}

}  // namespace teleassist::control
