#include "teleassist/experiments/hold_trial.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "start_pose.hpp"
#include "teleassist/control/saturation.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/log.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/handlers.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments {
namespace {

// BAXTER.md: a comfortable start pose for the right arm used by other simulators; the left arm
// mirrored
const double kRemoteStart[7] = {0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269};
const double kMasterStart[7] = {-0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269};

Eigen::VectorXd FromArray(const double (&values)[7]) {
  return Eigen::Map<const Eigen::VectorXd>(values, 7);
}

void CheckStartPose(const std::string& name, const Eigen::VectorXd& q0, const sim::Arm& arm) {
  const std::string problem = internal::StartPoseProblem(q0, arm);
  if (!problem.empty()) throw core::UsageError(name + ": " + problem);
}

// gravity compensation: the arm's share of qfrc_bias, clamped to the torque limits;
// returns true when a torque had to be clamped
bool HoldTorques(const mjData* d, const sim::Arm& arm, Eigen::VectorXd* tau, double* max_fraction) {
  for (int i = 0; i < arm.dof(); ++i) {
    (*tau)(i) = d->qfrc_bias[arm.dof_ids()[i]];
    *max_fraction = std::max(*max_fraction, std::abs((*tau)(i)) / arm.limits().tau_max(i));
  }
  return control::ClampTorques(arm.limits().tau_max, *tau) > 0;
}

// hand position in the world (site_xpos: current after sim::Forward or sim::Step1)
Eigen::Vector3d SitePosition(const mjData* d, const sim::Arm& arm) {
  return Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.site_id());
}

}  // namespace

HoldTrialOptions HoldTrialOptions::Defaults(const std::filesystem::path& source_dir) {
  HoldTrialOptions options;
  options.compose = robot::ComposeOptions::Defaults(source_dir);
  options.master_q0 = FromArray(kMasterStart);
  options.remote_q0 = FromArray(kRemoteStart);
  return options;
}

HoldTrialResult RunHoldTrial(const HoldTrialOptions& options) {
  if (!(options.duration_s > 0.0)) {
    throw core::UsageError(
        fmt::format("hold trial: duration {} s, expected > 0", options.duration_s));
  }
  if (!(options.log_period_s > 0.0)) {
    throw core::UsageError(
        fmt::format("hold trial: log period {} s, expected > 0", options.log_period_s));
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) throw core::IoError(options.out_dir.string(), "cannot create folder: " + ec.message());

  // compose the workcell and keep the exact model the trial ran
  const std::string mjcf = robot::ComposeWorkcell(options.compose);
  const std::filesystem::path scene_path = options.out_dir / "scene.xml";
  core::WriteFileAtomically(scene_path, mjcf);
  const sim::Model model = sim::Model::FromString(mjcf, scene_path.string());
  const mjModel* m = model.get();
  sim::Data data(model);
  mjData* d = data.get();

  const sim::Arm master(m, "master_", "master_ee");
  const sim::Arm remote(m, "remote_", "remote_tool_tip");
  CheckStartPose("master start pose", options.master_q0, master);
  CheckStartPose("remote start pose", options.remote_q0, remote);
  master.SetPositions(m, d, options.master_q0);
  remote.SetPositions(m, d, options.remote_q0);
  sim::Forward(m, d);
  const Eigen::Vector3d master_start = SitePosition(d, master);
  const Eigen::Vector3d remote_start = SitePosition(d, remote);

  const double dt = m->opt.timestep;
  const long steps = std::lround(options.duration_s / dt);
  const long log_every = std::max(1L, std::lround(options.log_period_s / dt));

  // state log
  core::AtomicFile state_file(options.out_dir / "state.csv");
  std::vector<std::string> columns = {"t"};
  for (const sim::Arm* arm : {&master, &remote}) {
    for (const std::string& joint : sim::Arm::BaxterJoints())
      columns.push_back(arm->prefix() + joint);
  }
  for (const char* axis : {"x", "y", "z"}) columns.push_back(std::string("master_ee_") + axis);
  for (const char* axis : {"x", "y", "z"}) columns.push_back(std::string("remote_tip_") + axis);
  core::WriteCsvHeader(state_file.stream(), columns);
  Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
  const auto log_row = [&] {
    row(0) = d->time;
    for (int i = 0; i < 7; ++i) row(1 + i) = d->qpos[master.qpos_ids()[i]];
    for (int i = 0; i < 7; ++i) row(8 + i) = d->qpos[remote.qpos_ids()[i]];
    row.segment<3>(15) = SitePosition(d, master);
    row.segment<3>(18) = SitePosition(d, remote);
    core::WriteCsvRow(state_file.stream(), row);
  };

  // video (opt-in)
  std::optional<render::Renderer> renderer;
  std::optional<render::VideoWriter> video;
  std::vector<std::uint8_t> frame;
  long frame_every = 0;
  if (options.video) {
    renderer.emplace(m, options.video->render);
    video.emplace(options.out_dir / "hold.mp4", renderer->width(), renderer->height(),
                  options.video->video);
    frame_every = std::max(1L, std::lround(1.0 / (options.video->video.fps * dt)));
  }

  HoldTrialResult result;
  result.steps = steps;
  Eigen::VectorXd tau_master(7), tau_remote(7);
  const long warnings_before = sim::WarningCount();
  core::Progress progress("hold trial", steps, options.quiet);
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  for (long k = 0; k <= steps; ++k) {
    // position- and velocity-dependent quantities (qfrc_bias) for this state
    sim::Step1(m, d);
    if (k % log_every == 0) log_row();
    if (video && k % frame_every == 0) {
      renderer->Render(d, &frame);
      video->AddFrame(frame);
    }
    result.master_drift_m =
        std::max(result.master_drift_m, (SitePosition(d, master) - master_start).norm());
    result.remote_drift_m =
        std::max(result.remote_drift_m, (SitePosition(d, remote) - remote_start).norm());
    if (k == steps) break;
    bool saturated = HoldTorques(d, master, &tau_master, &result.max_torque_fraction);
    saturated = HoldTorques(d, remote, &tau_remote, &result.max_torque_fraction) || saturated;
    if (saturated) ++result.saturated_steps;
    master.WriteTorques(d, tau_master);
    remote.WriteTorques(d, tau_remote);
    sim::Step2(m, d);
    progress.Update(k + 1);
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();
  result.sim_time_s = d->time;
  result.mujoco_warnings = sim::WarningCount() - warnings_before;
  state_file.Commit();
  if (video) {
    video->Close();
    result.video_frames = video->frames();
  }

  nlohmann::ordered_json metrics;
  metrics["trial"] = "hold";
  metrics["steps"] = result.steps;
  metrics["timestep_s"] = dt;
  metrics["sim_time_s"] = result.sim_time_s;
  metrics["master_drift_m"] = result.master_drift_m;
  metrics["remote_drift_m"] = result.remote_drift_m;
  metrics["max_torque_fraction"] = result.max_torque_fraction;
  metrics["saturated_steps"] = result.saturated_steps;
  metrics["mujoco_warnings"] = result.mujoco_warnings;
  metrics["video_frames"] = result.video_frames;
  // wall time differs run to run: kept out of metrics.json so that reruns are byte-identical
  core::WriteFileAtomically(options.out_dir / "metrics.json", metrics.dump(2) + "\n");
  return result;
}

}  // namespace teleassist::experiments
