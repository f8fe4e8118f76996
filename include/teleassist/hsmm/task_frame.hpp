#pragma once
/// @file
/// Task frames of the task-parameterized model (paper Eq. 1) for the observation layout
/// ξ = [input part (D_in); pose (7) = x y z qw qx qy qz]:
/// A_j = blkdiag(I_{D_in}, R_j, E_j), b_j = [0; p_j; 0], with E_j = Q_L(q_j) the quaternion
/// left-multiplication matrix, so that the frame maps a local pose to the global one
/// (p = R_j p_local + p_j, q = q_j ⊗ q_local). A_j is block-orthonormal: A_j⁻¹ = A_jᵀ.

#include <Eigen/Core>
#include <vector>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::hsmm {

/// Dimension of the pose part of an observation (x y z qw qx qy qz).
inline constexpr int kPoseDim = 7;

/// {A_j, b_j} of one frame for D = input_dim + 7.
struct TaskFrame {
  Eigen::MatrixXd A;  ///< D×D, blkdiag(I_{D_in}, R_j, E_j)
  Eigen::VectorXd b;  ///< D, [0; p_j; 0]

  int dim() const { return static_cast<int>(b.size()); }
};

/// Eq. (1): the frame of a pose (its quaternion is normalised first).
/// @throws std::invalid_argument when input_dim < 0 or the quaternion is zero / not finite.
TaskFrame MakeTaskFrame(const core::Pose& X_WF, int input_dim);
/// Same, into existing storage (no allocation when `frame` already has the size D).
void MakeTaskFrameInto(const core::Pose& X_WF, int input_dim, TaskFrame* frame);

/// ξ^(j) = A_j⁻¹ (ξ − b_j) = A_jᵀ (ξ − b_j) for every column of `data` (D×N).
/// @throws std::invalid_argument when data has not D rows.
Eigen::MatrixXd ToLocal(const TaskFrame& frame, const Eigen::Ref<const Eigen::MatrixXd>& data);
/// A_j ξ^(j) + b_j for every column of `data` (D×N), the inverse of ToLocal.
Eigen::MatrixXd ToGlobal(const TaskFrame& frame, const Eigen::Ref<const Eigen::MatrixXd>& data);

/// Makes the quaternion rows [row, row + 4) of `data` (columns are samples) continuous: every
/// column is renormalised and flipped (q → −q) into the hemisphere of the previous column; the
/// first column into the hemisphere of `reference` when it is non-zero.
/// @throws std::invalid_argument when the rows do not fit or a quaternion is zero.
void MakeQuaternionsContinuous(Eigen::Ref<Eigen::MatrixXd> data, int row,
                               const core::Quat4& reference = core::Quat4::Zero());

}  // namespace teleassist::hsmm
