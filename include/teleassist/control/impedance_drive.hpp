#pragma once
/// @file
/// Master-arm drive: how a person moves a gravity-compensated arm by the hand. A Cartesian
/// spring–damper pulls the master's hand frame toward the operator's hand pose,
///   F = K ⊙ PoseError(X_hand, X_WE) + D ⊙ (V_hand − V_WE)         (6: [N; N·m])
///   τ = Jᵀ F − d_q q̇ + bias              (bias: gravity + Coriolis − passive, core::ArmState)
/// clamped to ±tau_max, so the measured master pose carries the arm's real inertia, lag and limits.
/// The bias cancels the arm's own passive damping, so d_q is the whole joint damping the master
/// shows: it stands for the operator's grip and the arm's friction, and it damps the redundant
/// (null-space) motion that the 6-D spring leaves free.

#include <Eigen/Core>

#include "teleassist/control/pose_space.hpp"
#include "teleassist/core/arm_state.hpp"
#include "teleassist/core/status.hpp"

namespace teleassist::control {

struct ImpedanceOptions {
  /// Stiffness per task axis: translation (N/m), rotation (N·m/rad).
  Vector6d stiffness = (Vector6d() << 600, 600, 600, 30, 30, 30).finished();
  /// Damping per task axis: translation (N·s/m), rotation (N·m·s/rad).
  Vector6d damping = (Vector6d() << 60, 60, 60, 2, 2, 2).finished();
  double joint_damping = 0.5;  ///< d_q (N·m·s/rad)
};

struct ImpedanceInput {
  const core::ArmState* arm = nullptr;  ///< measured master state
  core::Pose X_hand;                    ///< operator's hand pose (world frame)
  Vector6d V_hand = Vector6d::Zero();   ///< operator's hand twist [v; ω]
};

struct ImpedanceOutput {
  Eigen::VectorXd tau;                ///< joint torques (n, N·m), within ±tau_max
  Vector6d F = Vector6d::Zero();      ///< the spring–damper wrench
  Vector6d error = Vector6d::Zero();  ///< PoseError(X_hand, X_WE)
  int saturated_joints = 0;
  long saturated_ticks = 0;  ///< ticks with any clamping since Reset()
};

class ImpedanceDrive {
 public:
  ImpedanceDrive() = default;
  /// Sizes for n = limits.tau_max.size() joints and sizes `output` (may be null).
  /// @throws std::invalid_argument when tau_max is empty or not positive or an option is negative.
  void Reset(const core::ArmLimits& limits, const ImpedanceOptions& options = {},
             ImpedanceOutput* output = nullptr);
  /// One tick. No allocation, no throw. Returns kOk, kSaturated, or an error status with tau
  /// zeroed.
  core::Status Step(const ImpedanceInput& input, ImpedanceOutput* output);

  int dof() const { return n_; }
  const ImpedanceOptions& options() const { return options_; }

 private:
  int n_ = 0;
  ImpedanceOptions options_;
  Eigen::VectorXd tau_max_;
  long saturated_ticks_ = 0;
};

}  // namespace teleassist::control
