#pragma once
/// @file
/// Receding-horizon tracking of a stepwise pose plan: the autonomous-control tracker of paper
/// Sec. II-E. The TP-HSMM plans the reference N(μ̂_t, Σ̂_t) of Eq. 11 on its own time grid
/// (Δt_model = 0.1 s for the valve data); this stage turns it into the desired end-effector
/// acceleration a_d that OperationalSpaceTracker makes into torques, at the control rate.
///
/// Time base. A plan of T steps starting at t_0 holds step s on [t_0 + s·Δt_model,
/// t_0 + (s+1)·Δt_model) (sample and hold, the HSMM's own semantics) and its last step after
/// t_0 + T·Δt_model (the goal is held). Control ticks lie on the grid t_0 + k·Δt_control,
/// k = round((t − t_0)/Δt_control), and tick k takes step s(k) = floor(k·Δt_control/Δt_model)
/// (evaluated with a 1e-6-tick margin, so that k = 100 at 1 kHz lands on step 1 of a 0.1 s grid
/// despite round-off), clamped to [0, T−1].
///
/// Per solve (on a new plan, and every `replan_ticks` ticks after it):
/// 1. the pose chart is re-centred at the measured orientation (PoseChart(q_WE)), so that the
///    double integrator's r̈ ≈ α holds where the arm is;
/// 2. each plan step s that the window touches is mapped into that chart once,
///    N(μ_6, Σ_6) = PoseChart::GaussianToTangent(N(μ_7, Σ_7)), and Λ_s = Σ_6⁻¹ (Cholesky);
/// 3. the finite-horizon LQT (finite_horizon_lqt.hpp) gets the window of `horizon` ticks starting
///    at the current tick, each tick j with the (μ_s, Λ_s) of its step s(k + j), and is solved.
/// Between solves, tick j after the solve applies the solution's u_j = −K_j x + k_j to the
/// measured chart state x = [ToTangent(X_WE); TwistToTangent(X_WE, V_WE)]: the feedback is on
/// every tick's measurement, the solve is reused (what "warm start" means here: the Riccati pass
/// has no iterate to start from, so nothing is recomputed that the window has not changed; a
/// solve costs one LQT pass plus one chart mapping per touched plan step, not per tick).
///
/// Plans come as 7-D poses [p; q] (quaternion w x y z, any sign: the map is sign-invariant) with
/// 7×7 covariances (the HSMM's output), or as 6-D tangent vectors [p; Log(q ⊗ q_b*)] of a chart at
/// a given base q_b with 6×6 covariances; the latter are stored as the equivalent 7-D Gaussian
/// (mean [p; Exp(r) ⊗ q_b], covariance E Σ_6 Eᵀ with E = blkdiag(I, ¼ Hᵀ(q) J_l(r)), which
/// GaussianToTangent maps back exactly in the same chart), so that every plan is re-centred alike.
///
/// Contract: Reset() allocates everything (plans of up to max_plan_steps steps, the LQT);
/// SetPlanStep(), CommitPlan(), SetPlan() and Step() never allocate and never throw.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "teleassist/control/finite_horizon_lqt.hpp"
#include "teleassist/control/pose_space.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/core/status.hpp"

namespace teleassist::control {

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;

struct RecedingHorizonOptions {
  double model_dt = 0.1;     ///< Δt_model: duration of one plan step (s)
  double control_dt = 1e-3;  ///< Δt_control: period of Step() and the LQT's sample time (s)
  int horizon = 300;         ///< LQT window in control ticks (>= 2): 0.3 s of preview at 1 kHz
  int replan_ticks = 10;  ///< re-solve every this many ticks (1 .. horizon − 1): 100 Hz at 1 kHz
  double r = 1.0;         ///< R = r·I: bandwidth ≈ (λ(Σ⁻¹)/r)^¼ rad/s per direction
  int max_plan_steps = 512;  ///< capacity (plan steps) preallocated by Reset()
  /// Step() reports kStale once t is more than this past the end of the plan (it keeps holding
  /// the last step); infinity disables the check.
  double stale_after = std::numeric_limits<double>::infinity();
};

struct RecedingHorizonInput {
  double time = 0.0;                 ///< current time (s), on the plan's clock
  core::Pose X_WE;                   ///< measured end-effector pose
  Vector6d V_WE = Vector6d::Zero();  ///< measured twist [v; ω] (world frame)
};

struct RecedingHorizonOutput {
  Vector6d a_d = Vector6d::Zero();  ///< desired acceleration [a; α] (TrackerInput::a_d)
  core::Pose X_ref;               ///< mean pose of the plan step of this tick (TrackerInput::X_ref)
  Vector6d x = Vector6d::Zero();  ///< measured pose in the current chart
  int plan_step = -1;             ///< plan step s(k) of this tick
  int lqt_step = 0;               ///< ticks since the last solve (index into its solution)
  bool solved = false;            ///< this tick solved the LQT
  long solves = 0;                ///< solves since Reset()
};

class RecedingHorizonTracker {
 public:
  RecedingHorizonTracker() = default;
  /// Same as Reset().
  explicit RecedingHorizonTracker(const RecedingHorizonOptions& options);

  /// Preallocates for `options` and drops any plan.
  /// @throws std::invalid_argument when a period or r is not positive and finite, horizon < 2,
  ///   replan_ticks is outside [1, horizon − 1], max_plan_steps < 1, or stale_after is negative.
  void Reset(const RecedingHorizonOptions& options);

  /// Stages step t of the next plan: mu (7: [p; q], or 6: [p; r] in the chart at tangent_base)
  /// and Sigma (7×7 or 6×6, symmetric; its tangent-space image must be positive definite).
  /// The active plan is untouched until CommitPlan(). No allocation, no throw.
  /// @return kOk; kNotReset; kSizeMismatch (t outside [0, max_plan_steps), other sizes);
  ///   kNotFinite (non-finite entries or a zero quaternion); kNotPositiveDefinite.
  core::Status SetPlanStep(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                           const Eigen::Ref<const Eigen::MatrixXd>& Sigma,
                           const core::Quat4& tangent_base = core::Quat4(1.0, 0.0, 0.0, 0.0));
  /// Makes staged steps 0..steps−1 the plan, starting at t_start (s); the next Step() solves.
  /// @return kOk; kNotReset; kSizeMismatch when steps is outside [1, max_plan_steps];
  ///   kNotFinite when t_start is not finite, or a staged step was rejected or never set since
  ///   the last commit (the active plan is then kept).
  core::Status CommitPlan(double t_start, int steps);
  /// SetPlanStep() for every row of `means` (T×D, D = 7 or 6, hsmm::PlanResult::means) with
  /// covariances[t] (D×D), then CommitPlan(t_start, T). Stops at the first non-kOk status, which it
  /// returns (the active plan is then kept).
  core::Status SetPlan(double t_start, const Eigen::Ref<const Eigen::MatrixXd>& means,
                       const std::vector<Eigen::MatrixXd>& covariances,
                       const core::Quat4& tangent_base = core::Quat4(1.0, 0.0, 0.0, 0.0));
  /// Drops the active plan (Step() then reports kStale with a_d = 0 until the next commit).
  void ClearPlan();

  /// One control tick. No allocation, no throw.
  /// @return kOk; kNotReset (output untouched); kStale with a_d = 0 when there is no plan, or with
  ///   the held goal's a_d when t is more than stale_after past the plan's end; kNotFinite
  ///   (non-finite input or result, a_d zeroed); kNotPositiveDefinite when a step's covariance is
  ///   not positive definite in the current chart (orientation near π away; a_d zeroed).
  core::Status Step(const RecedingHorizonInput& input, RecedingHorizonOutput* output);

  const RecedingHorizonOptions& options() const { return options_; }
  bool has_plan() const { return plan_steps_ > 0; }
  int plan_steps() const { return plan_steps_; }
  double plan_start() const { return plan_start_; }
  /// The plan step (clamped to [0, T−1]) that control tick k after the plan start falls on.
  int PlanStepOfTick(long k) const;
  /// Mean and covariance of active plan step s (7-D form).
  const Vector7d& plan_mean(int s) const { return mean_[s]; }
  const Matrix7d& plan_covariance(int s) const { return cov_[s]; }
  /// The chart of the last solve and the LQT holding its solution.
  const PoseChart& chart() const { return chart_; }
  const FiniteHorizonLqt& lqt() const { return lqt_; }

 private:
  core::Status Solve(long tick);

  RecedingHorizonOptions options_;
  bool reset_ = false;
  double ticks_per_step_ = 0.0;  // Δt_model / Δt_control
  // staged and active plans (7-D), swapped on commit
  std::vector<Vector7d> staged_mean_, mean_;
  std::vector<Matrix7d> staged_cov_, cov_;
  std::vector<char> staged_ok_;
  int plan_steps_ = 0;
  double plan_start_ = 0.0;
  bool plan_new_ = false;
  // the last solve
  PoseChart chart_;
  FiniteHorizonLqt lqt_;
  long solve_tick_ = 0;
  long solves_ = 0;
  // per plan step in the chart of the last solve (window only)
  std::vector<Vector6d> mu6_;
  std::vector<Matrix6d> Lambda6_;
  Eigen::LLT<Matrix6d> llt_;
  Eigen::Matrix<double, 12, 1> x_;
  Vector6d u_;
};

}  // namespace teleassist::control
