#pragma once
// A synthetic 7-joint arm state for the torque-level controllers: random SPD mass matrix, random
// Jacobian, random velocities and bias, seeded, so that no simulator is needed.

#include <Eigen/Core>
#include <random>

#include "teleassist/core/arm_state.hpp"

namespace teleassist::control::synthetic {

inline Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::MatrixXd X(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) X(i, j) = n(rng);
  }
  return X;
}

inline Eigen::MatrixXd RandomSpd(int n, std::mt19937& rng, double floor = 0.1) {
  const Eigen::MatrixXd X = RandomMatrix(n, n, rng);
  Eigen::MatrixXd S = X * X.transpose() / n;
  S.diagonal().array() += floor;
  return 0.5 * (S + S.transpose());
}

inline core::Quat4 RandomUnitQuat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  core::Quat4 q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

inline core::ArmState RandomArm(std::mt19937& rng, int n = 7) {
  core::ArmState arm;
  arm.Resize(n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    arm.q(i) = u(rng);
    arm.qd(i) = u(rng);
    arm.bias(i) = 10.0 * u(rng);
  }
  arm.M = RandomSpd(n, rng);
  arm.J = RandomMatrix(6, n, rng, 0.5);
  for (int i = 0; i < 6; ++i) {
    arm.Jdot_qd(i) = u(rng);
    arm.V_WE(i) = u(rng);
  }
  arm.X_WE.p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  arm.X_WE.q = RandomUnitQuat(rng);
  return arm;
}

inline core::ArmLimits WideLimits(int n = 7, double tau_max = 1e6) {
  core::ArmLimits limits;
  limits.q_min = Eigen::VectorXd::Constant(n, -3.0);
  limits.q_max = Eigen::VectorXd::Constant(n, 3.0);
  limits.qd_max = Eigen::VectorXd::Constant(n, 2.0);
  limits.tau_max = Eigen::VectorXd::Constant(n, tau_max);
  return limits;
}

}  // namespace teleassist::control::synthetic
