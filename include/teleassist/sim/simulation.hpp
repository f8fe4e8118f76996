#pragma once
/// @file
/// Stepping with divergence detection, and small model/data helpers (poses of sites and bodies,
/// mocap poses, name look-ups that fail with the model's names).

#include <mujoco/mujoco.h>

#include <string>

#include "teleassist/core/error.hpp"
#include "teleassist/core/quaternion.hpp"

namespace teleassist::sim {

/// A simulation that went unstable (exit code 70). MuJoCo 2.2.2 answers a NaN or |x| > 1e10 in
/// qpos/qvel/qacc by resetting the data to t = 0 (and a bad ctrl by zeroing all controls);
/// Step() turns that into this error instead of letting time silently jump back.
class DivergenceError : public core::InternalError {
 public:
  DivergenceError(double time, int warning, int info, const std::string& message)
      : core::InternalError(message), time_(time), warning_(warning), info_(info) {}
  /// Simulation time (s) just before the step that diverged.
  double time() const { return time_; }
  /// The mjtWarning raised (mjWARN_BADQPOS, BADQVEL, BADQACC or BADCTRL), or -1 when only the
  /// reset of the time was seen.
  int warning() const { return warning_; }
  /// MuJoCo's lastinfo for that warning (the offending dof or actuator index).
  int info() const { return info_; }

 private:
  double time_;
  int warning_;
  int info_;
};

/// Steps `n` times (mj_step), checking d->warning after every step.
/// @throws DivergenceError "simulation diverged at t = 1.234 s: BADQACC (Nan, Inf or huge value
///         in QACC at DOF 0. ...)", naming the time before the failing step;
///         MujocoError on a MuJoCo fatal error (the data is then invalid: reset it);
///         std::invalid_argument when n < 0.
void Step(const mjModel* m, mjData* d, int n);

/// The two halves of a step, for a controller that reads the state and writes torques in between:
///
///   sim::Step1(m, d);            // positions, velocities, mass matrix, bias forces of this state
///   arm.Read(m, d, &state);      // J, M, qfrc_bias are current: no extra mj_forward needed
///   arm.WriteTorques(d, tau);
///   sim::Step2(m, d);            // forces, acceleration, integration (time advances)
///
/// With the Euler integrator Step1 + Step2 is exactly one Step (MuJoCo's mj_step1/mj_step2);
/// RK4 models must use Step. Both check for divergence like Step.
/// @throws DivergenceError, MujocoError.
void Step1(const mjModel* m, mjData* d);
void Step2(const mjModel* m, mjData* d);

/// mj_forward, guarded: recomputes every derived quantity (kinematics, Jacobian inputs, mass
/// matrix, bias forces) for the current state. Unlike a bare mj_forward (which in 2.2.2
/// renormalises the quaternions of qpos in place and overwrites qacc_warmstart) it leaves the
/// trajectory bit-identical: calling it between steps, e.g. to read an Arm or render a frame,
/// changes nothing.
/// @throws MujocoError.
void Forward(const mjModel* m, mjData* d);

/// "BADQACC" etc. for an mjtWarning.
const char* WarningName(int warning);

/// "model 'name'" (the <mujoco model=...> name) for messages about a bare mjModel.
std::string ModelLabel(const mjModel* m);

/// Id of a named object of type `type` (mjOBJ_SITE, mjOBJ_BODY, ...).
/// @throws core::FileFormatError(ModelLabel(m), "", "no site 'x' (sites: a, b, ...)").
int ObjectId(const mjModel* m, mjtObj type, const std::string& name);
/// Every name of objects of `type`, comma-separated (for messages).
std::string ObjectNames(const mjModel* m, mjtObj type);
/// A named fixed camera of the model, or MuJoCo's default free camera when `name` is empty.
/// @throws core::FileFormatError (see ObjectId) when the model has no such camera.
mjvCamera ModelCamera(const mjModel* m, const std::string& name);

/// Pose of a site in the world frame (site_xpos/site_xmat: current after mj_forward or
/// mj_kinematics).
/// @throws core::FileFormatError when there is no such site.
core::Pose SitePose(const mjModel* m, const mjData* d, const std::string& site);
core::Pose SitePose(const mjData* d, int site_id);
/// Pose of a body frame in the world frame (xpos/xquat).
core::Pose BodyPose(const mjModel* m, const mjData* d, const std::string& body);
core::Pose BodyPose(const mjData* d, int body_id);

/// Sets the pose of a mocap body (mocap_pos/mocap_quat); takes effect at the next mj_forward/step.
/// @throws core::FileFormatError when there is no such body or it is not a mocap body.
void SetMocapPose(const mjModel* m, mjData* d, const std::string& body, const core::Pose& X_WB);

}  // namespace teleassist::sim
