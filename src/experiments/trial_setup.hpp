#pragma once
// The set-up of a teleoperation trial (trial.cpp's runner): the trial's model from its scene
// (composed and compiled, or taken from a sweep worker's cache), the task objects in it, the
// operator, and the checks and constants the runner derives from the options.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <filesystem>
#include <memory>

#include "teleassist/experiments/trial.hpp"
#include "teleassist/operators/gripper_derivation.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments::internal {

// where the task objects are in the composed model
struct ObjectIds {
  int valve_qpos = -1, valve_base = -1, handle_site = -1, target_site = -1, weld = -1;
  int weld_body1 = -1, weld_body2 = -1;

  explicit ObjectIds(const mjModel* m) {
    valve_qpos = m->jnt_qposadr[sim::ObjectId(m, mjOBJ_JOINT, "valve_hinge")];
    valve_base = sim::ObjectId(m, mjOBJ_BODY, "valve_base");
    handle_site = sim::ObjectId(m, mjOBJ_SITE, "valve_handle");
    target_site = sim::ObjectId(m, mjOBJ_SITE, "target_site");
    weld = sim::ObjectId(m, mjOBJ_EQUALITY, "grasp_weld");
    weld_body1 = m->eq_obj1id[weld];
    weld_body2 = m->eq_obj2id[weld];
  }

  // the objects as the remote side senses them (true poses)
  teleop::TaskObjects Sense(const mjData* d) const {
    teleop::TaskObjects o;
    o.valve_angle = d->qpos[valve_qpos];
    o.X_valve = sim::BodyPose(d, valve_base);
    o.X_handle = sim::SitePose(d, handle_site);
    o.X_target = sim::SitePose(d, target_site);
    return o;
  }
};

/// The grasp weld, engaged at the current relative pose so that nothing jumps.
void EngageWeld(mjModel* m, const mjData* d, const ObjectIds& ids);

/// The config's operator: the scripted one (a population's member: its seed mixes the trial's
/// seed with the member), or the recorded one (its recording read through
/// `cache` when there is one and no gripper is derived; the derived grasp into *grip).
std::unique_ptr<operators::Operator> MakeOperator(const TrialOptions& o, const core::Pose& X_start,
                                                  operators::DerivedGrip* grip, TrialCache* cache);

/// What the engine needs from the scene: the task, the rates, direct control's covariance (the
/// trial's tracking_std), where the two task sites sit on the remote hand relative to the tracked
/// one (X_tracked, after sim::Forward), and the cache's model files when there is a cache.
assist::EngineSetup EngineSetupFor(const TrialOptions& o, const mjModel* m, const mjData* d,
                                   const core::Pose& X_tracked, double control_dt,
                                   TrialCache* cache);

/// max |τ_i| / τ_max,i.
double TorqueFraction(const Eigen::VectorXd& tau, const core::ArmLimits& limits);
/// max_i |q̇_i| / q̇_max,i (0 when the limits give no speeds)
double SpeedFraction(const Eigen::VectorXd& qd, const core::ArmLimits& limits);

/// A start pose outside the arm's limits is a config error (the limits come from the model).
/// @throws core::ConfigError naming `key`.
void CheckStartPose(const TrialOptions& o, const char* key, const Eigen::VectorXd& q0,
                    const sim::Arm& arm);

/// The trial's own model: a working copy of its compiled scene (the grasp writes eq_data and
/// toggles eq_active, which live in mjModel in MuJoCo 2.2.2), with out_dir/scene.xml written
/// first so that the compiler's errors name it. With a cache (a sweep worker) composition and
/// compilation happen once per scene; without, every time.
/// @throws the composer's and the compiler's errors, core::IoError.
sim::Model LoadScene(const robot::ComposeOptions& compose, const std::filesystem::path& out_dir,
                     TrialCache* cache);

}  // namespace teleassist::experiments::internal
