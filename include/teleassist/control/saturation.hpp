#pragma once
/// @file
/// Torque saturation shared by every torque-level controller: each joint is clamped to its own
/// symmetric limit (per-joint clamping; it does not preserve the direction of a task-space force).

#include <Eigen/Core>

namespace teleassist::control {

/// Clamps every τ_i into [−tau_max(i), tau_max(i)] in place and returns how many joints were
/// clamped.
/// @pre tau.size() == tau_max.size(); no allocation.
int ClampTorques(const Eigen::Ref<const Eigen::VectorXd>& tau_max, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace teleassist::control
