#pragma once
/// @file
/// The remote side's tracking stage between the engine and the operational-space tracker: it
/// turns the engine's reference into the desired end-effector acceleration a_d (Sec. II-E).
///
/// - a pose reference N(μ, Σ) + twist feed-forward V_ff: the infinite-horizon LQR of the double
///   integrator with Q = Σ⁻¹ (control::PoseRegulator), a_d = −K_p e − K_v (V − V_ff): low variance,
///   strong correction;
/// - a plan: the finite-horizon LQT over the plan's stepwise reference, receding horizon
///   (control::RecedingHorizonTracker), taking a new plan whenever the policy makes one.
///
/// During a mode blend the engine gives two references; both are tracked and the accelerations
/// mixed, a_d = β a_new + (1 − β) a_old with β = smoothstep(blend): a_d, hence the torque, changes
/// continuously across a switch (no step beyond what one tick of either reference gives).
#include <limits>

#include "teleassist/assist/engine.hpp"
#include "teleassist/control/pose_regulator.hpp"
#include "teleassist/control/receding_horizon_tracker.hpp"

namespace teleassist::assist {

struct RemoteControllerOptions {
  double control_dt = 1e-3;
  double lqr_r = 1.0;                    ///< pose LQR: R = r·I
  control::RecedingHorizonOptions plan;  ///< plan tracking (model_dt set from the model)
  /// Bounds on the desired acceleration's linear and angular parts toward a model's reference
  /// (PolicyOutput::bounded; m/s², rad/s²; each part is scaled down as a whole, so its direction
  /// is kept): a plan's next state lies far from the arm and asks for more than the torque limits
  /// give, and clamping torques joint by joint instead bends the motion off its task-space
  /// direction. The operator's own pose (direct control, the fallback) is not bounded.
  double max_linear_acceleration = std::numeric_limits<double>::infinity();
  double max_angular_acceleration = std::numeric_limits<double>::infinity();
};

class Engine;
struct AssistOptions;

/// The controller's options for an engine built from `assistance`, at `control_dt`, with the
/// direct-control LQR's R = lqr_r·I: the LQT's weight, horizon and re-solve period from the
/// assistance options, the plan's model step from the engine's first task model.
RemoteControllerOptions ControllerOptionsFor(const AssistOptions& assistance, const Engine& engine,
                                             double control_dt, double lqr_r);

struct RemoteControllerOutput {
  Vector6d a_d = Vector6d::Zero();        ///< desired acceleration [a; α] (W)
  core::Pose X_ref;                       ///< the reference pose of this tick (the blend's target)
  Matrix6d precision = Matrix6d::Zero();  ///< tangent-space precision of the pose reference
  int plan_step = -1;                     ///< plan tracking: the plan step of this tick
  bool limited = false;                   ///< the acceleration bound was active this tick
};

class RemoteController {
 public:
  /// @throws std::invalid_argument on bad periods or weights.
  void Reset(const RemoteControllerOptions& options);
  /// One tick. No allocation, no throw. @return the first non-kOk status of a stage (a_d from the
  /// stages that succeeded; zero when none did).
  core::Status Step(const EngineOutput& engine, const core::ArmState& arm,
                    RemoteControllerOutput* output);

 private:
  core::Status Mix(const EngineOutput& engine, const core::ArmState& arm,
                   RemoteControllerOutput* output);
  core::Status Track(const PolicyOutput& reference, double time, const core::ArmState& arm,
                     Vector6d* a_d, RemoteControllerOutput* output);
  RemoteControllerOptions options_;
  control::PoseRegulator regulator_;
  control::RecedingHorizonTracker planner_;
  control::PoseRegulatorInput reg_in_;
  control::PoseRegulatorOutput reg_out_;
  control::RecedingHorizonOutput plan_out_;
  double time_ = 0.0;
};

}  // namespace teleassist::assist
