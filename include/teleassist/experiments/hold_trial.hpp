#pragma once
/// @file
/// The passive-hold trial: both arms start in a comfortable pose and are held there by gravity
/// compensation alone (joint torques = bias forces), while the valve and the target sit still. It
/// checks the whole foundation end to end (composition, physics, torque access, logging, video) and
/// is the default job of scripts/run.sh.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

#include "teleassist/render/renderer.hpp"
#include "teleassist/render/video_writer.hpp"
#include "teleassist/robot/workcell.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::experiments {

/// Video output of a trial (opt-in: rendering dominates any trial that writes frames).
struct TrialVideo {
  render::RenderOptions render;  ///< size, camera (default `overview`), quality
  render::VideoOptions video;    ///< fps, codec
};

struct HoldTrialOptions {
  robot::ComposeOptions compose;  ///< stage, arm URDF, tool, task-object placement
  double duration_s = 2.0;        ///< simulated time
  double log_period_s = 0.01;     ///< one row of state.csv every this much simulated time
  /// Start poses (rad), 7 each. Defaults: the comfortable pose of BAXTER.md, mirrored for the left
  /// arm.
  Eigen::VectorXd master_q0, remote_q0;
  std::optional<TrialVideo> video;  ///< write hold.mp4 when set
  std::filesystem::path out_dir;    ///< created if missing; outputs are written atomically
  bool quiet = false;               ///< no progress on stderr

  /// Defaults for the project's files under `source_dir`.
  static HoldTrialOptions Defaults(const std::filesystem::path& source_dir);
};

/// What the trial measured (also written to metrics.json).
struct HoldTrialResult {
  long steps = 0;                  ///< physics steps
  double sim_time_s = 0.0;         ///< simulated time reached
  double wall_time_s = 0.0;        ///< wall-clock time of the loop (video included when written)
  double master_drift_m = 0;       ///< largest distance of the master hand from its start position
  double remote_drift_m = 0;       ///< same for the remote tool tip
  double max_torque_fraction = 0;  ///< max over joints and steps of |τ_i| / τ_max,i
  long saturated_steps = 0;        ///< steps in which some commanded torque exceeded its limit
  long mujoco_warnings = 0;        ///< MuJoCo warnings raised during the trial
  int video_frames = 0;
};

/// Runs the trial and writes into `out_dir`: scene.xml (the composed model), state.csv (time, both
/// arms' joint positions and hand positions), metrics.json, and hold.mp4 when video is requested.
/// @throws the composer's and the simulator's errors (bad inputs: 65/66; divergence: 70); IoError.
HoldTrialResult RunHoldTrial(const HoldTrialOptions& options);

}  // namespace teleassist::experiments
