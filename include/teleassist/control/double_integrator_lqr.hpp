#pragma once
/// @file
/// Closed-form infinite-horizon discrete LQR gains of the n-D double integrator with
/// Q = blkdiag(W, 0), R = r·I: the per-tick path of shared control, where W = Σ̂_t⁻¹ changes every
/// tick (paper Eq. 4–9 then Sec. II-E).
///
/// Because A = [[I, Δt I],[0, I]] and B = [[Δt²/2 I],[Δt I]] act identically on every axis, the
/// problem decouples in the eigenbasis W = U diag(w_i) Uᵀ into n scalar double integrators with
/// Q_i = diag(w_i, 0), R = r. For one of them (ρ = w/r, h = Δt) the closed-loop poles are the
/// stable roots of the return-difference equation a(z)a(z⁻¹) + ρ b(z)b(z⁻¹) = 0 with a = (z − 1)²,
/// b = h²/2 (z + 1). With ω = z + z⁻¹ it reads (2 − ω)² + σ(2 + ω) = 0, σ = ρh⁴/4; in terms of
/// u = 2 − ω and d = 1 − z (well conditioned as z → 1, i.e. small σ):
///   u² − σu + 4σ = 0,   d² − u d + u = 0,
/// keeping for each u the root with |1 − d| < 1. Pole placement on the 2×2 closed loop then gives
///   k_p = d₁d₂ / h²,   k_v = (2(d₁ + d₂) − d₁d₂) / (2h),
/// and K = [U diag(k_p) Uᵀ, U diag(k_v) Uᵀ]. Tested against SolveDare(). A direction with w_i = 0
/// gets zero gain (the minimal, not stabilising, solution there).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "teleassist/core/status.hpp"

namespace teleassist::control {

class DoubleIntegratorLqr {
 public:
  /// Largest n: the workspace has fixed maximal size, so that Update() never allocates (Eigen's
  /// dynamic-size eigensolver allocates a Householder workspace).
  static constexpr int kMaxDim = 16;

  DoubleIntegratorLqr() = default;
  /// Same as Reset().
  DoubleIntegratorLqr(int dim, double dt, double r);

  /// Preallocates for n = dim axes, period dt (s) and R = r·I.
  /// @throws std::invalid_argument on dim outside [1, kMaxDim], or dt, r not positive and finite.
  void Reset(int dim, double dt, double r);

  /// Gains for the position weight W (n×n, symmetric positive semi-definite). No allocation.
  /// @return kOk; kSizeMismatch; kNotFinite; kNotPositiveDefinite when W has an eigenvalue below
  ///   −1e-12·‖W‖ (the gain is then zeroed).
  core::Status Update(const Eigen::Ref<const Eigen::MatrixXd>& W);

  /// K = [K_p, K_v] (n×2n): u = −K_p e − K_v ė for position error e and velocity ė.
  const Eigen::MatrixXd& gain() const { return K_; }

  /// (k_p, k_v) of the scalar problem with Q = diag(w, 0), R = r, for ρ = w / r >= 0.
  static Eigen::Vector2d ScalarGain(double rho, double dt);

  int dim() const { return dim_; }
  double dt() const { return dt_; }
  double r() const { return r_; }

 private:
  int dim_ = 0;
  double dt_ = 0.0, r_ = 0.0;
  using MatrixN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  using VectorN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;
  Eigen::MatrixXd K_;
  MatrixN W_, tmp_;
  VectorN kp_, kv_;
  Eigen::SelfAdjointEigenSolver<MatrixN> eig_;
};

}  // namespace teleassist::control
