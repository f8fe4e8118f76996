#pragma once
/// @file
/// Infinite-horizon discrete LQR: the discrete algebraic Riccati equation (DARE)
///   X = AᵀXA − AᵀXB (R + BᵀXB)⁻¹ BᵀXA + Q,   K = (R + BᵀXB)⁻¹ BᵀXA,   u = −K x,
/// solved by the structure-preserving doubling algorithm (SDA) of E. K.-W. Chu, H.-Y. Fan, W.-W.
/// Lin, C.-S. Wang, "Structure-preserving algorithms for periodic discrete-time algebraic Riccati
/// equations", Int. J. Control 77(8), 2004; convergence in W.-W. Lin, S.-F. Xu, SIAM J. Matrix
/// Anal. Appl. 28(1), 2006. With A_0 = A, G_0 = B R⁻¹ Bᵀ, H_0 = Q and W_k = I + G_k H_k:
///   A_{k+1} = A_k W_k⁻¹ A_k
///   G_{k+1} = G_k + A_k W_k⁻¹ G_k A_kᵀ
///   H_{k+1} = H_k + A_kᵀ H_k W_k⁻¹ A_k
/// H_k → X quadratically (error ∝ ρ(A − BK)^(2^k)) when (A, B) is stabilisable and (A, Q)
/// detectable. Chosen over the Schur method because Eigen's RealSchur has no eigenvalue reordering,
/// because SDA needs no invertible A, and because it is a handful of small LU solves per iteration.
/// See also double_integrator_lqr.hpp for the closed form used per tick in shared control.

#include <Eigen/Core>

namespace teleassist::control {

struct DareOptions {
  int max_iterations = 100;  ///< doubling steps (each squares the error factor)
  double tolerance = 1e-14;  ///< stop when ‖H_{k+1} − H_k‖_F <= tolerance·‖H_{k+1}‖_F
};

struct DareResult {
  Eigen::MatrixXd X;             ///< stabilising solution (n×n, symmetric PSD)
  Eigen::MatrixXd K;             ///< gain (m×n), u = −K x
  int iterations = 0;            ///< doubling steps taken
  double residual = 0.0;         ///< DareResidual() of X
  double spectral_radius = 0.0;  ///< max |eig(A − BK)|, < 1 for a stabilising solution
};

/// Solves the DARE for A (n×n), B (n×m), Q (n×n, symmetric PSD), R (m×m, symmetric PD).
/// @throws std::invalid_argument on inconsistent sizes, R not positive definite, non-finite
/// entries,
///   or no convergence within max_iterations (then (A, B) is likely not stabilisable or (A, Q) not
///   detectable; the message says so and gives the last relative change).
DareResult SolveDare(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q,
                     const Eigen::Ref<const Eigen::MatrixXd>& R, const DareOptions& options = {});

/// Relative residual ‖AᵀXA − X − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q‖_F / max(‖X‖_F, ‖Q‖_F) of a candidate X.
double DareResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                    const Eigen::Ref<const Eigen::MatrixXd>& R,
                    const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace teleassist::control
