#pragma once
/// @file
/// The discrete double integrator of paper Sec. II-E, the simplified analogue of the arm that the
/// LQ tracker plans on: state x = [position; velocity] (2n), input u = acceleration (n), sampled
/// exactly with a zero-order hold on u.

#include <Eigen/Core>

namespace teleassist::control {

/// x_{t+1} = A x_t + B u_t for an n-D space and period dt.
struct DoubleIntegrator {
  Eigen::MatrixXd A;  ///< 2n×2n: [[I, Δt I], [0, I]]
  Eigen::MatrixXd B;  ///< 2n×n: [[Δt²/2 I], [Δt I]]
};

/// Builds A_d, B_d (paper Sec. II-E) for `dim` = n dimensions.
/// @throws std::invalid_argument when dim < 1 or dt is not a positive finite number.
DoubleIntegrator MakeDoubleIntegrator(int dim, double dt);

}  // namespace teleassist::control
