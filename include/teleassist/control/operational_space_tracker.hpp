#pragma once
/// @file
/// Torque-level tracker of the remote arm in operational-space form (Khatib 1987, "A unified
/// approach for motion and force control of robot manipulators: the operational space
/// formulation"): the LQT/LQR output a_d (desired end-effector acceleration, 6) becomes joint
/// torques
///   Λ = (J M⁻¹ Jᵀ)⁻¹             task-space inertia, damped near singularities
///   τ = Jᵀ Λ (a_cmd − J̇q̇) + bias + Nᵀ τ_0
///   Nᵀ = I − Jᵀ J̄ᵀ,  J̄ = M⁻¹ Jᵀ Λ
/// with a_cmd = a_d + K_p ⊙ PoseError(X_ref, X) + K_d ⊙ (V_ref − V) (optional extra feedback on a
/// reference pose) and τ_0 a null-space posture term M(ω_p²(q_rest − q) − 2ζω_p q̇) plus a
/// joint-limit repulsion (q_rest fixed at Reset() or given per tick, TrackerInput::q_posture).
/// Without saturation and with Λ undamped, J M⁻¹(τ − bias) + J̇q̇ = a_cmd exactly and τ_0 produces no
/// task-space acceleration (dynamically consistent).
///
/// Singularities: Λ⁻¹ = V diag(σ_i) Vᵀ; each σ_i >= sigma_min is inverted exactly, smaller ones get
/// damped least squares σ/(σ² + λ²) with λ² = damping²·(1 − (σ/sigma_min)²), continuous at
/// sigma_min and 0 at σ = 0, so Λ stays bounded by about 1/(2·damping). σ mixes 1/kg (translation)
/// and 1/(kg·m²) (rotation); the defaults are far below what the Baxter arm reaches away from
/// singularity.
///
/// Joint limits: within `limit_margin` of a limit, a spring limit_stiffness·(margin − distance)
/// pushes away; it is part of τ_0, so it never disturbs the task (the task has priority).
/// Joint speeds (optional, `speed_limit_fraction` > 0): a joint faster than that fraction of
/// ArmLimits::qd_max is braked in proportion to the excess, over the task; braked joints are
/// counted (TrackerOutput::speed_limited_joints).
/// Torques are clamped to ±ArmLimits::tau_max joint by joint; clamped joints are counted.
///
/// Model: `bias` is taken as every non-actuated generalized force, M q̈ + bias = τ, which is what
/// sim::Arm::Read reports by default (qfrc_bias − qfrc_passive: gravity, Coriolis and the passive
/// joint damping and springs). With MuJoCo's qfrc_bias alone (Arm::BiasTerms::kRneOnly) the
/// damping is unmodelled: in tests/control_sim the remote arm's RMS error on a 20 cm minimum-jerk
/// path is 17 µm with the complete bias and 2.1 mm without the passive part (Baxter's
/// 0.7 N·m·s/rad damping against wrist inertias of 0.01–0.04 kg·m²).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "teleassist/control/pose_space.hpp"
#include "teleassist/core/arm_state.hpp"
#include "teleassist/core/status.hpp"

namespace teleassist::control {

struct OperationalSpaceOptions {
  double sigma_min = 1e-4;             ///< eigenvalue of J M⁻¹ Jᵀ below which damping starts
  double damping = 1e-4;               ///< λ at σ = 0
  Vector6d kp = Vector6d::Zero();      ///< reference-pose stiffness per task axis (1/s²)
  Vector6d kd = Vector6d::Zero();      ///< reference-twist damping per task axis (1/s)
  double posture_frequency = 3.0;      ///< ω_p of the null-space posture PD (rad/s); 0 disables it
  double posture_damping_ratio = 1.0;  ///< ζ of the posture PD
  double limit_margin = 0.15;          ///< distance to a joint limit where repulsion starts (rad)
  double limit_stiffness = 20.0;       ///< repulsion stiffness (N·m/rad)
  /// Joint speeds: 0 (the default) leaves them free; f > 0 brakes a joint whose |q̇_i| exceeds
  /// f·q̇_max,i by M_ii·speed_limit_gain·(|q̇_i| − f·q̇_max,i) against its motion, before the
  /// torque clamp (it overrides the task: the limit has priority).
  double speed_limit_fraction = 0.0;
  double speed_limit_gain = 50.0;  ///< the brake's rate (1/s)
};

struct TrackerInput {
  const core::ArmState* arm = nullptr;  ///< measured state (sizes as given to Reset())
  Vector6d a_d = Vector6d::Zero();  ///< desired end-effector acceleration [a (m/s²); α (rad/s²)]
  core::Pose X_ref;                 ///< reference pose for the kp term (ignored when kp = 0)
  Vector6d V_ref = Vector6d::Zero();  ///< reference twist for the kd term
  /// Posture target of this tick (n; e.g. a recorded path's posture, experiments/start_pose.hpp);
  /// null: the q_rest given to Reset().
  const Eigen::VectorXd* q_posture = nullptr;
};

struct TrackerOutput {
  Eigen::VectorXd tau;                ///< joint torques to apply (n, N·m), within ±tau_max
  Vector6d a_cmd = Vector6d::Zero();  ///< commanded end-effector acceleration
  Vector6d F = Vector6d::Zero();      ///< task-space force Λ(a_cmd − J̇q̇) [N; N·m]
  int saturated_joints = 0;           ///< joints clamped this tick
  int speed_limited_joints = 0;       ///< joints braked for their speed this tick
  long saturated_ticks = 0;           ///< ticks with any clamping since Reset()
  double min_task_eigenvalue = 0.0;   ///< smallest σ of J M⁻¹ Jᵀ (singularity indicator)
};

class OperationalSpaceTracker {
 public:
  OperationalSpaceTracker() = default;

  /// Preallocates for an arm of n = limits.q_min.size() joints, sizes `output` (may be null), and
  /// sets the posture target q_rest (n).
  /// @throws std::invalid_argument when sizes of limits or q_rest disagree, a limit is not finite,
  ///   tau_max is not positive, or an option is negative.
  void Reset(const core::ArmLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& q_rest,
             const OperationalSpaceOptions& options = {}, TrackerOutput* output = nullptr);

  /// One tick. No allocation, no throw. Returns kOk, kSaturated, or an error status with
  /// output->tau zeroed (kNotReset leaves it untouched). @pre output->tau has size n (Reset sizes
  /// it).
  core::Status Step(const TrackerInput& input, TrackerOutput* output);

  int dof() const { return n_; }
  const OperationalSpaceOptions& options() const { return options_; }
  /// The task-space inertia Λ of the last Step() (6×6).
  const Matrix6d& Lambda() const { return Lambda_; }

 private:
  // the speed brake on τ (see the class comment); returns the joints braked
  int BrakeSpeeds(const core::ArmState& arm, Eigen::VectorXd* tau) const;

  int n_ = 0;
  OperationalSpaceOptions options_;
  core::ArmLimits limits_;
  Eigen::VectorXd q_rest_;
  long saturated_ticks_ = 0;
  // workspace
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> MinvJt_;
  Matrix6d Lambda_inv_, Lambda_;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig_;
  Eigen::VectorXd tau0_, qacc0_;
};

}  // namespace teleassist::control
