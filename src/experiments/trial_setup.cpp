// The set-up of a teleoperation trial (trial_setup.hpp).
#include "trial_setup.hpp"

#include "start_pose.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial_cache.hpp"

namespace teleassist::experiments::internal {

// the grasp weld, engaged at the current relative pose so that nothing jumps (MUJOCO_2_2.md: in
// 2.2.2 eq_data holds [anchor in body2 (3), pose of body2 in body1: position (3), quaternion (4)])
void EngageWeld(mjModel* m, const mjData* d, const ObjectIds& ids) {
  const core::Pose X1 = sim::BodyPose(d, ids.weld_body1);
  const core::Pose X2 = sim::BodyPose(d, ids.weld_body2);
  const Eigen::Vector3d p12 = core::QuatToRotation(X1.q).transpose() * (X2.p - X1.p);
  const core::Quat4 q12 = core::QuatMultiply(core::QuatConjugate(X1.q), X2.q);
  mjtNum* data = m->eq_data + mjNEQDATA * ids.weld;
  for (int i = 0; i < 3; ++i) data[i] = 0.0;
  for (int i = 0; i < 3; ++i) data[3 + i] = p12(i);
  for (int i = 0; i < 4; ++i) data[6 + i] = q12(i);
  m->eq_active[ids.weld] = 1;
}

namespace {

// the scripted operator's own random stream (scatter, tremor phases): the trial's seed, and for a
// population's member also the member, so that members do not share their draws
std::uint64_t OperatorSeed(const TrialOptions& o) {
  if (!o.population.enabled) return o.seed;
  return o.seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(o.population.member) + 1);
}

}  // namespace

std::unique_ptr<operators::Operator> MakeOperator(const TrialOptions& o, const core::Pose& X_start,
                                                  operators::DerivedGrip* grip, TrialCache* cache) {
  if (o.operator_kind == OperatorKind::kRecorded) {
    auto op = std::make_unique<operators::RecordedOperator>();
    if (cache != nullptr && !o.recorded.derive_gripper) {
      // without a derived gripper, LoadRecording is the file as read: read once per worker
      *grip = operators::DerivedGrip{};
      const auto recording = cache->Recording(o.recorded.file);
      operators::CheckRecordingModes(*recording, assist::PolicyModeNames());
      op->Reset(*recording, o.recorded);
    } else {
      const operators::Recording recording = operators::LoadRecording(o.recorded, grip);
      operators::CheckRecordingModes(recording, assist::PolicyModeNames());
      op->Reset(recording, o.recorded);
    }
    return op;
  }
  auto op = std::make_unique<operators::ScriptedOperator>();
  op->Reset(o.scripted, X_start, OperatorSeed(o));
  return op;
}

// direct control's reference covariance: σ_p² on position, σ_q² on the quaternion with
// σ_q = σ_rot / 2, since the tangent map G = blkdiag(I, H) has H Hᵀ = 4 I (pose_space.hpp)
namespace {

Eigen::Matrix<double, 7, 7> DirectCovariance(const TrialOptions& o) {
  Eigen::Matrix<double, 7, 1> var;
  const double sq = 0.5 * o.tracking_std_rad;
  var << Eigen::Vector3d::Constant(o.tracking_std_m * o.tracking_std_m),
      Eigen::Vector4d::Constant(sq * sq);
  return var.asDiagonal();
}

}  // namespace

assist::EngineSetup EngineSetupFor(const TrialOptions& o, const mjModel* m, const mjData* d,
                                   const core::Pose& X_tracked, double control_dt,
                                   TrialCache* cache) {
  assist::EngineSetup s;
  s.control_dt = control_dt;
  s.task = o.task;
  s.open_angle_rad = o.success.open_angle_rad;
  s.angle_tolerance_rad = o.success.angle_tolerance_rad;
  s.direct_covariance = DirectCovariance(o);
  const auto relative = [&](const char* site) {
    const core::Pose X = sim::SitePose(d, sim::ObjectId(m, mjOBJ_SITE, site));
    core::Pose r;
    r.p = core::QuatToRotation(X_tracked.q).transpose() * (X.p - X_tracked.p);
    r.q = core::QuatMultiply(core::QuatConjugate(X_tracked.q), X.q);
    return r;
  };
  s.tool_tip_offset =
      o.task == teleop::TaskKind::kTarget ? core::Pose{} : relative("remote_tool_tip");
  s.grasp_offset = o.task == teleop::TaskKind::kValve ? core::Pose{} : relative("remote_grasp");
  if (cache != nullptr) {
    s.load_model = [cache](const std::filesystem::path& file) { return cache->Model(file); };
  }
  return s;
}

double TorqueFraction(const Eigen::VectorXd& tau, const core::ArmLimits& limits) {
  return (tau.array().abs() / limits.tau_max.array()).maxCoeff();
}

double SpeedFraction(const Eigen::VectorXd& qd, const core::ArmLimits& limits) {
  if (qd.size() == 0 || limits.qd_max.size() != qd.size()) return 0.0;
  return (qd.array().abs() / limits.qd_max.array()).maxCoeff();
}

// a start pose outside the arm's limits is a config error (the limits come from the model)
void CheckStartPose(const TrialOptions& o, const char* key, const Eigen::VectorXd& q0,
                    const sim::Arm& arm) {
  const std::string problem = internal::StartPoseProblem(q0, arm);
  if (!problem.empty()) throw core::ConfigError(o.config_file, key, problem);
}

// The trial's own model: a working copy of its compiled scene (the grasp writes eq_data and
// toggles eq_active, which live in mjModel in MuJoCo 2.2.2). scene.xml is written first, so that
// the compiler's errors name it. With a cache (a sweep worker) composition and compilation happen
// once per scene; without, every time.
sim::Model LoadScene(const robot::ComposeOptions& compose, const std::filesystem::path& out_dir,
                     TrialCache* cache) {
  const std::filesystem::path scene = out_dir / "scene.xml";
  if (cache == nullptr) {
    const std::string mjcf = robot::ComposeWorkcell(compose);
    core::WriteFileAtomically(scene, mjcf);
    return sim::Model::FromString(mjcf, scene.string());
  }
  const std::shared_ptr<CachedScene> cached = cache->Compose(compose);
  core::WriteFileAtomically(scene, cached->mjcf);
  return cache->Compile(cached.get(), scene.string()).Copy();
}

}  // namespace teleassist::experiments::internal
