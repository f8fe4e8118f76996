#pragma once
/// @file
/// The extension point of the assistance engine: one assistance mode is one Policy, a per-tick
/// stage with the project's Step(input, &output) -> core::Status contract, its own options
/// section in the trial config (`assistance.<name>:`) and one registration line
/// (src/assist/policies/policies.def; docs/EXTENDING.md walks through adding one).
///
/// A policy sees what the remote side knows in a tick (PolicyInput): the operator's newest
/// command and its age, the remote arm, the task objects it senses itself, and the task model the
/// engine holds for the most likely task, already adapted to the sensed frames, with the online
/// filter's belief over its states. It answers with a reference for the remote tracker
/// (PolicyOutput): a pose Gaussian N(μ, Σ) tracked by the infinite-horizon LQR with Q = Σ⁻¹ (plus a
/// twist feed-forward), or a stepwise plan tracked by the finite-horizon LQT; and, optionally, a
/// gripper command of its own.
///
/// Contract: a policy is built once per trial (the factory may allocate and throw on bad options
/// or an unusable model); Activate() and Step() never allocate and never throw. A policy may be
/// stepped while it is not the active mode (during a blend out of it).
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "teleassist/core/arm_state.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/core/status.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "teleassist/hsmm/relevance.hpp"
#include "teleassist/hsmm/support.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"
#include "teleassist/teleop/packets.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::core {
class ConfigNode;
class YamlWriter;
}  // namespace teleassist::core

namespace teleassist::assist {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One task the engine can assist, as a per-trial workspace of const models: the pose-input model
/// (D_in = 7: shared control, autonomous control, recognition) and optionally the phase-input model
/// (D_in = 1: virtual fixtures), both adapted to the frames the remote side senses, and the online
/// occupancy filter that runs on the observation stream all along. Owned by the engine; policies
/// read it.
struct TaskModel {
  teleop::TaskKind kind = teleop::TaskKind::kValve;
  std::shared_ptr<const hsmm::TpHsmm> model;        ///< pose input (may be null: DC only)
  std::shared_ptr<const hsmm::TpHsmm> phase_model;  ///< phase input (may be null)
  std::unique_ptr<hsmm::AdaptedModel> adapted, adapted_phase;
  std::unique_ptr<hsmm::OccupancyFilter> filter;
  std::unique_ptr<hsmm::OccupancyFilter> predictor;  ///< scratch copy of the filter (delay-aware)
  std::unique_ptr<hsmm::SupportChecker> support;     ///< the out-of-support test of the pose model
  hsmm::FilterOutput belief;                         ///< the filter's output of the last tick
  bool filter_started = false;
  /// The task frame each model frame is adapted to (by the model's frame names; the paper's frames
  /// for a model file without names), for the pose model and the phase model.
  std::vector<teleop::TaskFrameId> frames, phase_frames;
  /// Pose of this model's end-effector site in the tracked site's frame (identity when the trial
  /// tracks the site the model was learned on; the grasp point vs the tool tip otherwise).
  core::Pose site_offset;
  /// Recent log-likelihood of the observations (exponential forgetting; task recognition).
  double recent_log_likelihood = 0.0;
};

/// The operator's command as the remote side has it: the newest uplink packet.
///
/// Frames and units throughout the assist module: W is the world frame (the robot base frame),
/// positions in m, quaternions [w, x, y, z] (unit), twists V = [v; ω] in W with v the linear
/// velocity of the site's origin (m/s) and ω the angular velocity (rad/s), times in s.
struct OperatorCommand {
  bool valid = false;  ///< false until the first packet arrives (X is then the arm's own pose)
  core::Pose X;        ///< commanded pose of the tracked site in W (m, unit quaternion)
  Vector6d V = Vector6d::Zero();  ///< its twist [v; ω] in W (m/s, rad/s) at the tracked site
  bool gripper_closed = false;
  double age_s = 0.0;  ///< how old the packet is (s)
};

/// What a policy sees in one tick.
struct PolicyInput {
  double time = 0.0;                    ///< simulated time of the tick (s; EngineInput::time)
  double dt = 1e-3;                     ///< control period (s)
  OperatorCommand command;              ///< as received (or predicted to the present, when enabled)
  const core::ArmState* arm = nullptr;  ///< remote arm, measured
  const teleop::TaskObjects* objects = nullptr;  ///< sensed by the remote side (no delay)
  const TaskModel* task = nullptr;               ///< the model of the most likely task
  int task_index = 0;                            ///< its index in the engine's list
  double open_angle_rad = 0.0;                   ///< valve: the angle at which it is open
  double angle_tolerance_rad = 0.0873;           ///< valve: open within this
};

enum class ReferenceKind {
  kPose,  ///< N(mu, Sigma) + V_ff, tracked by the infinite-horizon LQR (Q = Σ⁻¹)
  kPlan,  ///< stepwise plan (plan), tracked by the finite-horizon LQT
};

/// What a policy answers in one tick. Every pose and twist is of the tracked site in W (a policy
/// that works at the model's site maps its answer back: policy_support.hpp, ToTrackedSite).
struct PolicyOutput {
  ReferenceKind kind = ReferenceKind::kPose;
  /// Reference pose [p; q] of the tracked site in W: p in m, q a quaternion [w, x, y, z] (a
  /// policy's q may be slightly off the unit sphere; the tracker's chart normalises it,
  /// control/pose_space.hpp).
  Vector7d mu = (Vector7d() << 0, 0, 0, 1, 0, 0, 0).finished();
  /// Its covariance (7×7, over [p; q]: m² in the position block, unit² in the quaternion block,
  /// m·unit across); the LQR tracks with Q = Σ⁻¹, so a small Σ tracks stiffly.
  Matrix7d Sigma = Matrix7d::Identity() * 1e-4;
  /// Reference twist [v; ω] of the tracked site in W (m/s, rad/s): the tracker's feed-forward.
  Vector6d V_ff = Vector6d::Zero();
  /// kPlan: the plan (owned by the policy) and whether this tick made a new one (the tracker
  /// then takes it, starting at plan_start_s).
  const hsmm::PlanResult* plan = nullptr;
  bool plan_new = false;
  double plan_start_s = 0.0;
  int gripper = -1;  ///< -1: the operator's command; 0: open; 1: close
  /// The remote controller bounds the desired acceleration toward this reference (a model's
  /// reference may jump: a plan's next state, a change of the responsible states); false for the
  /// operator's own pose (direct control, the fallback), whose motion is continuous.
  bool bounded = true;
  double phase =
      std::numeric_limits<double>::quiet_NaN();  ///< phase variable, when the policy has one
  double alpha = std::numeric_limits<double>::quiet_NaN();  ///< arbitration weight, when it has one
};

/// What the task filter observes while a policy is active (Policy::observation()).
enum class Observation {
  kCommand,     ///< the operator's command (the operator does the task)
  kArm,         ///< the remote arm
  kPrediction,  ///< nothing: the filter advances on the durations alone (Eq. 10 with emission 1),
                ///< as while the policy executes its own plan: observing the arm that tracks the
                ///< plan would only echo the plan back, and a state whose spread holds the arm
                ///< would stretch its duration to the longest the model allows
};

/// One assistance mode.
class Policy {
 public:
  virtual ~Policy() = default;
  /// Called when the engine switches into this mode (and at the start when it is the first),
  /// before the first Step() of the stint: e.g. autonomous control takes the filter's belief here.
  virtual core::Status Activate(const PolicyInput& input) {
    (void)input;
    return core::Status::kOk;
  }
  /// One control tick. No allocation, no throw. On a status that is not usable the engine falls
  /// back to direct control for the tick.
  virtual core::Status Step(const PolicyInput& input, PolicyOutput* output) = 0;
  /// What the task filter observes while this mode is active (autonomous control: it acts by
  /// itself, so not the operator's command). Anything but kCommand also skips the support test
  /// and the delay-aware prediction of the command, which guard policies that follow the operator.
  virtual Observation observation() const { return Observation::kCommand; }
};

/// Base of every policy's options (its `assistance.<name>:` section), so that the trial's resolved
/// config can write them back.
class PolicyOptions {
 public:
  virtual ~PolicyOptions() = default;
  /// Every key of the section with its value (and a comment when the writer wants them).
  virtual void Emit(core::YamlWriter& writer) const = 0;
};

/// What a policy factory gets besides its options.
struct PolicyContext {
  std::vector<TaskModel*>
      tasks;  ///< every task model of the engine (a policy may keep per-task workspaces)
  double control_dt = 1e-3;  ///< control period (s)
  /// Direct control's reference covariance (the trial's tracking σ), for policies that pass the
  /// operator through.
  Matrix7d direct_covariance = Matrix7d::Identity() * 1e-4;
  /// How a model's frames are fused (assistance.frame_weighting).
  hsmm::FrameWeighting frame_weighting = hsmm::FrameWeighting::kRelevance;
};

/// `X ⊗ offset` as a 7-vector [p; q] (the pose of a site at `offset` in X's frame).
Vector7d PoseTimes(const core::Pose& X, const core::Pose& offset);
/// Twist of the mean μ(x) when the input pose x = [p; q] moves with twist V = [v; ω] (W), from
/// the 7×7 Jacobian J = ∂μ/∂x of a GMR: ẋ = [v; ½ [0; ω] ⊗ q], μ̇ = J ẋ, and the output twist
/// [μ̇_p; 2 vec(μ̇_q ⊗ μ_q*)].
Vector6d MeanTwist(const Eigen::Ref<const Eigen::MatrixXd>& J, const core::Quat4& q_in,
                   const Vector6d& V, const Eigen::Ref<const Vector7d>& mu);
/// X⁻¹ (X ⊗ X⁻¹ = identity): back from a model's site to the tracked one.
core::Pose PoseInverse(const core::Pose& X);
/// True when the offset is the identity pose.
bool IsIdentity(const core::Pose& offset);
/// The state whose output position in frame `frame` lies nearest that frame's origin, −1 for a
/// model without states. On the valve: frame 0 gives the grasp state (the handle at the initial
/// angle), frame 1 the final one (the handle at the open angle).
int StateNearestFrameOrigin(const hsmm::TpHsmm& model, int frame);

/// The joint of the object the remote hand holds, when the model has a moving frame on it.
///
/// A moving frame (TpHsmm::frames, e.g. the valve's `handle`) moves with its object; while the
/// remote gripper holds that object (TaskObjects::held), the object and the frame move with the
/// hand. Seen from that frame the held hand stands still, so the frame says where the hand holds
/// the object, not where to take it: its Gaussians would pin the reference to wherever the hand
/// already is (the valve never turns). What it does say is the constraint: the hand moves on the
/// object's joint (a circle about the valve's axis). The model-based policies therefore, while
/// holding, take the reference to be the hand carried along that joint toward where the other
/// information goes (the operator's command in shared control and virtual fixtures, the plan in
/// autonomous control), which needs no knowledge of the task beyond the model's frames.
struct HeldJoint {
  bool held = false;         ///< the hand holds the object of a moving frame with a joint
  teleop::FrameJoint joint;  ///< how that object moves
};
/// HeldJoint of `frames` (a model's task frames) with the sensed objects.
HeldJoint FindHeldJoint(const std::vector<teleop::TaskFrameId>& frames,
                        const teleop::TaskObjects& objects);

/// The operator's turn of a held object (shared control and virtual fixtures while holding): the
/// reference is the hand carried about the joint by the command's turn since the hold began (the
/// signed angle about the joint from the hand to the command, less that angle when the hold
/// began, so a command held off the handle by a misperception turns from where the hand holds),
/// within ±max_lead, with direct control's covariance: the operator drives the object, its joint
/// is the constraint.
class HeldTurn {
 public:
  /// `start`: the hold begins this tick.
  void Step(const HeldJoint& held, const core::Pose& X_hand, const core::Pose& X_command,
            bool start, double max_lead_rad, const Matrix7d& covariance, PolicyOutput* out);

 private:
  double offset_ = 0.0;  // the command's angle from the hand when the hold began (rad)
};

}  // namespace teleassist::assist
