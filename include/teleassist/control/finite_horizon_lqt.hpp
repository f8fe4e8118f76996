#pragma once
/// @file
/// Finite-horizon linear quadratic tracking on the discrete double integrator (paper Sec. II-E):
/// the autonomous-control tracker of a stepwise reference N(μ̂_t, Σ̂_t) (Eq. 11).
///
/// Problem, for reference steps t = 0..T−1 and the n-D double integrator x = [position; velocity]:
///   minimise  Σ_{t=0}^{T−1} (x_t − μ̄_t)ᵀ Q_t (x_t − μ̄_t) + Σ_{t=0}^{T−2} u_tᵀ R u_t
///   s.t.      x_{t+1} = A x_t + B u_t,
/// with μ̄_t = [μ̂_t; 0], Q_t = blkdiag(Σ̂_t⁻¹, 0) and R = r·I. The last input u_{T−1} affects no cost
/// term, so K_{T−1} = 0 and k_{T−1} = 0: gain(t) and feedforward(t) exist for every reference step.
///
/// Backward recursion (exact for the sampled system, cost-to-go xᵀP_t x − 2xᵀp_t + c_t):
///   P_{T−1} = Q_{T−1},  p_{T−1} = Q_{T−1} μ̄_{T−1}
///   S_t = R + Bᵀ P_{t+1} B,  K_t = S_t⁻¹ Bᵀ P_{t+1} A,  k_t = S_t⁻¹ Bᵀ p_{t+1}
///   P_t = Q_t + Aᵀ P_{t+1} (A − B K_t),  p_t = Q_t μ̄_t + (A − B K_t)ᵀ p_{t+1}
/// and the optimal policy is u_t = −K_t x_t + k_t. (The authors' code integrates a continuous-time
/// Riccati equation with Euler steps instead, first-order inaccurate at their Δt = 0.1 s.)
///
/// Receding-horizon use: Reset() once with the horizon; at every re-plan call SetReference() for
/// each step (pad past the end of a trajectory with its last step) and Solve(); neither allocates.
/// Pose references (7-D, quaternion) go through a PoseChart centred at the current orientation
/// (pose_space.hpp): n = 6, position and world-frame rotation vector. RecedingHorizonTracker
/// (receding_horizon_tracker.hpp) does all of this for a stepwise plan on the model's grid.
///
/// Cost: for n = 1, 2, 3, 6 the recursion runs on fixed-size blocks stored in whole SSE2 packets
/// (S_t⁻¹ by an unrolled, square-root-free L D Lᵀ inverse, then five n×n products per step); 200
/// steps in 6-D take about 0.77 M instructions, 5.8x fewer than the dynamic-size pass kept for
/// other n (tests/bench).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "teleassist/control/double_integrator.hpp"

namespace teleassist::control {

class FiniteHorizonLqt {
 public:
  FiniteHorizonLqt() = default;
  /// Same as Reset(horizon, dim, dt, r).
  FiniteHorizonLqt(int horizon, int dim, double dt, double r);

  /// Preallocates every buffer for `horizon` = T >= 2 steps of an n = `dim`-D reference, period dt
  /// (s) and R = r·I (r > 0). References start at N(0, I).
  /// @throws std::invalid_argument on T < 2, dim < 1, dt or r not positive and finite.
  void Reset(int horizon, int dim, double dt, double r);

  /// Step t's reference N(mu, Sigma) on the position part (n, n×n, symmetric positive definite):
  /// stores μ̄_t and Q_t = blkdiag(Σ⁻¹, 0), with Σ⁻¹ from a Cholesky factorisation. No allocation.
  /// @throws std::invalid_argument on a bad t or size, a non-finite mean, or Sigma not positive
  /// definite (the message names the step).
  void SetReference(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                    const Eigen::Ref<const Eigen::MatrixXd>& Sigma);
  /// As SetReference() but with the precision Λ = Σ⁻¹ (n×n, symmetric positive semi-definite) given
  /// directly; Λ = 0 leaves step t unconstrained. @throws std::invalid_argument on bad t or sizes.
  void SetReferencePrecision(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                             const Eigen::Ref<const Eigen::MatrixXd>& Lambda);

  /// Runs the backward recursion over the current references. No allocation.
  void Solve();

  /// u = −K_t x + k_t (n) for state x (2n) at step t. No allocation. @pre Solve() was called.
  void Control(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
               Eigen::Ref<Eigen::VectorXd> u) const;

  /// Simulates the closed loop on the double integrator from x0 (2n): states (2n×T, column t is
  /// x_t) and inputs (n×T, column t is u_t; the last one is zero). Resizes its outputs.
  void Rollout(const Eigen::Ref<const Eigen::VectorXd>& x0, Eigen::MatrixXd* states,
               Eigen::MatrixXd* inputs) const;

  /// The problem's cost of a trajectory (states 2n×T, inputs n×T or n×(T−1)).
  double Cost(const Eigen::Ref<const Eigen::MatrixXd>& states,
              const Eigen::Ref<const Eigen::MatrixXd>& inputs) const;

  int horizon() const { return horizon_; }
  int dim() const { return dim_; }
  double dt() const { return dt_; }
  double r() const { return r_; }
  const DoubleIntegrator& system() const { return sys_; }
  /// K_t (n×2n) and k_t (n) of step t.
  const Eigen::MatrixXd& gain(int t) const { return K_[t]; }
  const Eigen::VectorXd& feedforward(int t) const { return k_[t]; }
  /// The position precision Σ̂_t⁻¹ (n×n) and mean μ̂_t (n) of step t.
  const Eigen::MatrixXd& precision(int t) const { return Lambda_[t]; }
  const Eigen::VectorXd& mean(int t) const { return mu_[t]; }

 private:
  template <int N>
  void SolveFixed();    // n = N on fixed-size blocks (n = 1, 2, 3, 6)
  void SolveDynamic();  // any n
  // Λ_t = Σ⁻¹ on fixed-size blocks for n = 1, 2, 3, 6 (false for other n); throws when Σ is not
  // positive definite.
  template <int N>
  bool SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma);
  bool SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma);

  int horizon_ = 0, dim_ = 0;
  double dt_ = 0.0, r_ = 0.0;
  DoubleIntegrator sys_;
  std::vector<Eigen::VectorXd> mu_;
  std::vector<Eigen::MatrixXd> Lambda_;
  std::vector<Eigen::MatrixXd> K_;
  std::vector<Eigen::VectorXd> k_;
  // workspace
  Eigen::MatrixXd P_, P_next_, PB_, S_, BtPA_;
  Eigen::VectorXd p_, p_next_, k_tmp_;
  Eigen::LLT<Eigen::MatrixXd> llt_n_;
};

}  // namespace teleassist::control
