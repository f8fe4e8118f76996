#pragma once
/// @file
/// Accessors for one prefixed arm of a composed MuJoCo model: fills core::ArmState (the vocabulary
/// of the torque controllers) and writes joint torques into ctrl.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "teleassist/core/arm_state.hpp"

namespace teleassist::sim {

/// One serial arm of a model: joints `<prefix><joint>` (1-dof hinge or slide), motor actuators of
/// the same names acting on those joints, and a site whose pose is the end-effector pose.
///
/// Not thread-safe: Read() uses scratch buffers sized at construction (so it never allocates).
/// Construct one Arm per thread; it holds indices only, no pointer to the model.
class Arm {
 public:
  /// What Read() puts into core::ArmState::bias.
  enum class BiasTerms {
    kComplete,  ///< qfrc_bias − qfrc_passive: every non-actuated force (the controllers' model)
    kRneOnly,   ///< qfrc_bias alone (gravity, Coriolis, centrifugal): passive forces left out
  };

  /// The Baxter arm's joints, in chain order: s0 s1 e0 e1 w0 w1 w2.
  static const std::vector<std::string>& BaxterJoints();

  /// The Baxter arm `prefix` (e.g. "remote_") with end-effector site `site` (e.g.
  /// "remote_tool_tip").
  /// @throws core::FileFormatError(ModelLabel(m), "", ...) naming the missing joint, actuator or
  ///         site, or an actuator that is not a joint torque motor.
  Arm(const mjModel* m, const std::string& prefix, const std::string& site);
  /// The same for any chain of joints `<prefix><joints[i]>`.
  Arm(const mjModel* m, const std::string& prefix, const std::string& site,
      const std::vector<std::string>& joints);

  int dof() const { return static_cast<int>(dof_ids_.size()); }
  /// Position limits from jnt_range (±inf when a joint is not limited); torque limits from
  /// actuator_ctrlrange × gain (and actuator_forcerange when force-limited), +inf when unlimited;
  /// speed limits from the optional custom numeric `<joint name>_qd_max` (MJCF has no velocity
  /// limits), +inf when absent.
  const core::ArmLimits& limits() const { return limits_; }
  const std::string& prefix() const { return prefix_; }
  int site_id() const { return site_id_; }
  const std::vector<int>& joint_ids() const { return joint_ids_; }
  const std::vector<int>& dof_ids() const { return dof_ids_; }
  const std::vector<int>& qpos_ids() const { return qpos_ids_; }
  const std::vector<int>& actuator_ids() const { return actuator_ids_; }

  /// Fills `state` from d: q, qd, X_WE, V_WE, J (mj_jacSite restricted to the arm's dofs),
  /// M (arm block of mj_fullM, armature included), bias, Jdot_qd, time.
  ///
  /// bias is every generalized force on the arm's dofs that is not the actuators' (BiasTerms):
  /// by default qfrc_bias − qfrc_passive (gravity, Coriolis and centrifugal forces minus joint
  /// damping, springs and fluid forces), so that M q̈ + bias = τ holds with the actuator torque τ
  /// alone (contacts and limits aside). Both are current after sim::Step1 (mj_step1 runs
  /// mj_fwdVelocity, which computes mj_passive and then qfrc_bias in MuJoCo 2.2.2) and after
  /// sim::Forward; tests/sim checks this against −damping·q̇ on a freshly set velocity.
  ///
  /// J̇q̇ (MuJoCo 2.2 has no mj_jacDot): the site's acceleration at q̈ = 0, from the velocity-product
  /// terms MuJoCo already holds after mj_forward: the spatial acceleration of the site's body is
  /// Σ over its ancestor dofs of cdof_dot·q̇ (what mj_rnePostConstraint would give with qacc = 0
  /// and no gravity); moved to the site point with mju_transformSpatial, plus ω × v to turn the
  /// spatial acceleration into the classical one (as mj_objectAcceleration does). It includes the
  /// terms of every dof of the chain, so a = J_full q̈ + J̇q̇ holds even when other dofs move.
  ///
  /// @pre mj_forward-level quantities are current (sim::Forward after the last mj_step: after
  ///      mj_step they describe the state before the step); `state` was Resize()d to dof().
  /// @throws std::invalid_argument when `state` has the wrong size or m is not the model this
  ///         arm was built for (sizes differ).
  void Read(const mjModel* m, const mjData* d, core::ArmState* state,
            BiasTerms bias_terms = BiasTerms::kComplete) const;

  /// Joint torques τ (n, N·m) into d->ctrl: ctrl = τ / (gear · gain), so that the actuator's
  /// generalized force is τ. MuJoCo clamps ctrl to ctrlrange when the actuator is ctrllimited.
  /// @throws std::invalid_argument on a wrong size.
  void WriteTorques(mjData* d, const Eigen::Ref<const Eigen::VectorXd>& tau) const;

  /// Writes joint positions (n, rad) into qpos; call sim::Forward before reading derived
  /// quantities.
  /// @throws std::invalid_argument on a wrong size.
  void SetPositions(const mjModel* m, mjData* d, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Writes joint velocities (n, rad/s) into qvel.
  void SetVelocities(const mjModel* m, mjData* d,
                     const Eigen::Ref<const Eigen::VectorXd>& qd) const;

 private:
  void CheckModel(const mjModel* m, const char* caller) const;
  int MassAddress(const mjModel* m, int a, int b) const;

  std::string prefix_;
  int site_id_ = -1;
  int nv_ = 0;
  int nbody_ = 0;
  std::vector<int> joint_ids_, dof_ids_, qpos_ids_, actuator_ids_;
  std::vector<int> mass_adr_;  // qM index of M(i, j) for the arm's dofs (column-major), −1: zero
  Eigen::VectorXd ctrl_per_torque_;  // 1 / (gear · gain) per actuator
  core::ArmLimits limits_;
  // scratch for Read(), sized for the model at construction
  mutable Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacp_, jacr_;
};

}  // namespace teleassist::sim
