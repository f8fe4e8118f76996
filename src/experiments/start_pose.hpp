#pragma once
// Start poses of the trial runners: the check of a start pose against an arm's joint limits, and
// the arm posture a recorded hand path implies (inverse kinematics along the path), shared by the
// trial runners; each caller turns a problem into its own error (a command-line value, a config
// key).

#include <fmt/format.h>

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/operators/gripper_derivation.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/teleop/clutch_map.hpp"

namespace teleassist::experiments::internal {

/// Empty when q0 fits the arm, else what is wrong ("joint 2 = 3 rad is outside its limits [..]").
inline std::string StartPoseProblem(const Eigen::VectorXd& q0, const sim::Arm& arm) {
  if (q0.size() != arm.dof()) {
    return fmt::format("{} joint positions given, the arm has {}", q0.size(), arm.dof());
  }
  for (int i = 0; i < arm.dof(); ++i) {
    if (q0(i) < arm.limits().q_min(i) || q0(i) > arm.limits().q_max(i)) {
      return fmt::format("joint {} = {} rad is outside its limits [{}, {}]", i + 1, q0(i),
                         arm.limits().q_min(i), arm.limits().q_max(i));
    }
  }
  return "";
}

/// An arm's joint positions along a timed path of end-effector poses (one per path sample).
struct JointPath {
  std::vector<double> t;           ///< the path's times (s), strictly increasing
  std::vector<Eigen::VectorXd> q;  ///< joint positions per sample (rad), within the limits
  double min_margin_rad = 0.0;     ///< smallest distance of any joint to a limit along the path
  int margin_joint = -1;           ///< the joint (0-based) where that distance occurs
  double worst_position_m = 0.0;   ///< largest IK residual along the path: position
  double worst_angle_rad = 0.0;    ///< and orientation
  int branches = 0;                ///< distinct IK solutions of the first pose that were tried
};

/// The posture an arm takes to follow `path` (poses of the arm's site in W at times `t`):
/// inverse kinematics of the first pose from a set of starts (`q_hint`, kPostureSeeds seeded
/// perturbations of it, and the wrist flip (w0 ± π, −w1, w2 ± π) of every distinct solution
/// found), each distinct solution continued along the path sample by sample (damped least squares
/// on the full pose, warm-started from the previous sample, joint limits by clamping); of those
/// that reach every sample (within 1 mm and 1°, else the smallest residual), the one that stays
/// farthest from the joint limits over the whole path. A 7-joint arm reaches most poses on several
/// branches that no continuous motion joins (the wrist flipped, the elbow up or down), and only
/// some of them stay within the joint limits along a given path; this is the branch a person moving
/// the arm along the path would have had to use. Deterministic (fixed seeds). Uses a scratch mjData
/// of `model`, not the trial's.
/// @throws std::invalid_argument when t and path differ in size or are empty, or q_hint does not
///   have one entry per joint.
/// `search` false: the hint's own solution continued, no other branch (what an arm started in the
/// hint's posture and moved along the path without choosing its branch does; for diagnostics).
JointPath SolveJointPath(const sim::Model& model, const sim::Arm& arm, const std::vector<double>& t,
                         const std::vector<core::Pose>& path, const Eigen::VectorXd& q_hint,
                         bool search = true);

/// How far (m) the arm's site stays from the position of X at best: the smallest residual of
/// position-only inverse kinematics (the orientation free, within the joint limits) over
/// SolveJointPath's starts around `q_hint`; at most 1 mm once a start gets within 1 mm. A lower
/// bound of how far the pose itself is out of reach. Deterministic.
double ReachResidual(const sim::Model& model, const sim::Arm& arm, const core::Pose& X,
                     const Eigen::VectorXd& q_hint);

/// ReachResidual() with one inverse-kinematics workspace (its mjData) for all calls: the same
/// results, one mj_makeData per checker instead of one per call (the engine asks once per model
/// state). `model` and `arm` must outlive it.
class ReachChecker {
 public:
  ReachChecker(const sim::Model& model, const sim::Arm& arm);
  ~ReachChecker();
  ReachChecker(const ReachChecker&) = delete;
  ReachChecker& operator=(const ReachChecker&) = delete;
  double Distance(const core::Pose& X, const Eigen::VectorXd& q_hint);  ///< ReachResidual()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The joint positions of `path` at time `time` (linear between samples, held before the first
/// and after the last) into *q (sized dof(); no allocation).
void JointPathAt(const JointPath& path, double time, Eigen::VectorXd* q);

/// Both arms along a recorded operator's path (`operator.recorded.posture: path`): the remote's
/// posture on the recording (its grasp site), the master's on the recording's clutch image,
/// each from SolveJointPath with the configured start pose as the hint.
/// @throws what operators::ReadRecording and SolveJointPath throw.
struct RecordedPostures {
  JointPath remote, master;
};
RecordedPostures SolveRecordedPostures(const sim::Model& model, const sim::Arm& master,
                                       const sim::Arm& remote, const teleop::ClutchMap& clutch,
                                       const std::filesystem::path& recording,
                                       const Eigen::VectorXd& master_hint,
                                       const Eigen::VectorXd& remote_hint);

/// The detail of a trial's `remote_posture` / `master_posture` event (events.csv).
std::string PostureDetail(const JointPath& path);
/// The detail of a trial's `gripper_derived` event.
std::string GripDetail(const operators::DerivedGrip& grip);

/// Starts per branch search (besides the hint and its wrist flip).
inline constexpr int kPostureSeeds = 16;

}  // namespace teleassist::experiments::internal
