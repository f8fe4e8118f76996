#pragma once
/// @file
/// The measured state of one serial arm, in plain Eigen types: the vocabulary between the simulator
/// (module sim fills it from MuJoCo) and the torque-level controllers (module control reads it), so
/// that the controllers never include MuJoCo and test without a simulator.

#include <Eigen/Core>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::core {

/// Fixed limits of an arm (from the URDF through the composed model).
struct ArmLimits {
  Eigen::VectorXd q_min, q_max;  ///< joint position limits (rad), n
  Eigen::VectorXd qd_max;        ///< joint speed limits (rad/s), n
  Eigen::VectorXd tau_max;       ///< symmetric torque limits (N·m), n: |τ_i| <= tau_max(i)
};

/// One arm's state at one instant. All quantities in the world frame W unless named otherwise.
struct ArmState {
  double time = 0.0;   ///< simulation time (s)
  Eigen::VectorXd q;   ///< joint positions (rad), n
  Eigen::VectorXd qd;  ///< joint velocities (rad/s), n
  Pose X_WE;           ///< end-effector (tool site) pose in W
  /// End-effector twist in W: rows 0..2 linear velocity (m/s), rows 3..5 angular velocity (rad/s).
  Eigen::Matrix<double, 6, 1> V_WE = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::MatrixXd J;  ///< 6×n site Jacobian: rows 0..2 translational, rows 3..5 rotational
  /// J̇·q̇ (6): the velocity-product acceleration of the site, so that a = J q̈ + J̇q̇.
  Eigen::Matrix<double, 6, 1> Jdot_qd = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::MatrixXd M;  ///< n×n joint-space mass matrix (including armature)
  /// n non-actuated generalized forces, so that M q̈ + bias = τ (actuator torques) away from
  /// contacts and limits: gravity + Coriolis + centrifugal minus the passive forces (joint damping,
  /// springs); from MuJoCo, qfrc_bias − qfrc_passive (sim::Arm::Read by default).
  Eigen::VectorXd bias;

  /// Sizes every member for an n-joint arm (zeros), so that Step() code never allocates.
  void Resize(int n) {
    q.setZero(n);
    qd.setZero(n);
    J.setZero(6, n);
    M.setZero(n, n);
    bias.setZero(n);
  }
  int dof() const { return static_cast<int>(q.size()); }
};

}  // namespace teleassist::core
