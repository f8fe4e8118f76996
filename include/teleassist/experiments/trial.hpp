#pragma once
/// @file
/// One teleoperation trial (`teleassist trial <trial.yaml>`): an operator drives the master arm,
/// its hand pose crosses the uplink delay line, the remote side turns it into a reference that a
/// linear-quadratic tracker follows with joint torques, and the remote arm's state and the task
/// objects come back through the downlink to the operator. One runner owns the loop (trial.cpp);
/// every stage keeps the Reset / Step(input, &output) -> core::Status contract.
///
/// Per physics tick (1 ms; the stages run at the control rate, the packets at the stream rate):
///
///   operator.Step(downlink view, own hand)       -> desired remote end-effector pose, gripper,
///   mode clutch⁻¹ -> master hand target -> ImpedanceDrive -> master torques master end-effector ->
///   clutch -> uplink.Send (at the stream rate) uplink.Step -> newest operator packet and its age
///   remote reference (direct control: the packet's pose and twist) -> PoseRegulator (LQR on the
///   double integrator) -> OperationalSpaceTracker -> remote torques
///   grasp: gripper closed within grasp_tolerance of the handle -> weld at the current relative
///   pose mj_step; remote end-effector + task objects -> downlink.Send (at the stream rate)
///
/// Outputs, one folder per trial, all written atomically (docs/FORMATS.md): trajectory.csv,
/// events.csv, metrics.json, config.yaml (the resolved config), manifest.json, scene.xml and, on
/// request, video.mp4 and frames/*.png.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "teleassist/assist/engine.hpp"
#include "teleassist/control/impedance_drive.hpp"
#include "teleassist/control/operational_space_tracker.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/delay/delay_line.hpp"
#include "teleassist/experiments/hold_trial.hpp"
#include "teleassist/operators/population.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/operators/scripted_operator.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/teleop/clutch_map.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::experiments {

enum class OperatorKind { kScripted, kRecorded };

/// Everything a trial is run from; ParseTrialConfig() fills it from YAML, the defaults are those of
/// `teleassist trial --print-defaults`.
struct TrialOptions {
  std::string name = "trial";         ///< label in logs and the manifest
  std::string config_file = "trial";  ///< the config it was read from (for messages)
  robot::ComposeOptions compose;      ///< stage, arm, tool; compose.workcell is the ACTUAL scene
  teleop::TaskKind task = teleop::TaskKind::kValve;
  double valve_angle_rad = 1.5707963267948966;  ///< actual initial valve angle
  teleop::SuccessCriteria success;              ///< includes the open angle
  double grasp_tolerance_m =
      0.02;  ///< the weld engages when the gripper closes this near the handle
  /// The fingers' closing time: the grasp engages only if the hand is within grasp_tolerance_m of
  /// the handle during this long after the close command (a closed gripper grasps nothing).
  double grasp_window_s = 0.3;

  OperatorKind operator_kind = OperatorKind::kScripted;
  /// The scripted operator the trial runs (scripted.perception: its belief errors); with a
  /// population, member population.member's (operators::ApplyMember, applied by the parser).
  operators::ScriptedOptions scripted;
  /// A population of operators (docs/OPERATOR.md); enabled: `scripted` is its member's.
  operators::PopulationOptions population;
  operators::RecordedOptions recorded;
  teleop::ClutchOptions clutch;
  delay::ChannelOptions uplink, downlink;

  assist::AssistOptions assistance = assist::AssistOptions::Defaults();  ///< the engine, its modes

  double control_rate_hz = 1000.0;  ///< operator, drive, remote controller (≤ physics rate)
  double tracking_std_m = 0.01;     ///< direct control: reference σ on position (LQR Q = Σ⁻¹)
  double tracking_std_rad = 0.02;   ///< and on orientation (rotation vector)
  double lqr_r = 1.0;               ///< R = r·I of the remote LQR
  control::OperationalSpaceOptions remote_tracker;
  control::ImpedanceOptions master_drive;
  Eigen::VectorXd master_q0, remote_q0;  ///< start poses (rad)
  /// Null-space posture target of the remote tracker (rad, 7); empty: remote_q0.
  Eigen::VectorXd remote_posture;

  double time_limit_s = 40.0;  ///< the trial ends here at the latest
  double linger_s = 0.5;       ///< keeps running this long after success (0: stop at success)
  std::uint64_t seed = 1;
  double log_period_s = 0.01;  ///< log.period_s: a trajectory.csv row every this much sim. time
  /// log.columns: the trajectory.csv columns written, as names or patterns (`*` matches any run of
  /// characters), kept in the file's order; `t` is always written. {"*"}: every column.
  std::vector<std::string> log_columns = {"*"};
  std::optional<TrialVideo> video;  ///< video.mp4 when set
  bool png_frames = false;          ///< also frames/NNNNNN.png (with video)
  /// Optional recording (demonstration format) the remote end-effector path is compared with
  /// (metrics: trajectory_rmse_m, time-aligned).
  std::filesystem::path reference_path;
  /// When > 0, the trial also writes demonstration.csv (the remote end-effector every this much
  /// simulated time, in the demonstration format plus a gripper column) and frames.csv (its task
  /// frames): what `teleassist demos` collects.
  double demonstration_period_s = 0.0;
  /// The task frames the demonstration records (teleop::TaskFrameName; empty: the paper's, i.e.
  /// the target, or the valve's handle_initial and open): static ones into frames.csv, moving ones
  /// (the valve's `handle`) with a pose per sample into frames_moving.csv.
  std::vector<std::string> demonstration_frames;
  bool quiet = false;  ///< no progress on stderr

  /// The defaults with the project's files under `source_dir`.
  static TrialOptions Defaults(const std::filesystem::path& source_dir);
  /// Site names of the end-effector frames for the task: the tool tip (target) or the grasp point
  /// (valve), on each arm.
  std::string remote_site() const;
  std::string master_site() const;
};

/// Reads a trial config over the defaults. Relative file names are resolved against the config's
/// folder. @throws core::ConfigError naming file:line:col and the key on an unknown key or a bad
/// value; core::MissingInputError for a missing config.
TrialOptions ParseTrialConfig(const core::ConfigNode& root,
                              const std::filesystem::path& source_dir);
TrialOptions LoadTrialConfig(const std::filesystem::path& file,
                             const std::filesystem::path& source_dir);

/// One `--set key=value` of `teleassist trial`: a dotted key path from the config's root (`a+b`
/// sets both keys) and the YAML text of its value (a scalar, or flow YAML such as `[1, 2]`).
struct ConfigSetting {
  std::string key, value;
};
/// LoadTrialConfig with `settings` applied over the file, in order, with the key paths and the
/// validation of a sweep's `set:` (core::SetConfigKey, then ParseTrialConfig of the result).
/// Relative paths in values resolve against the file's folder, as the file's own do.
/// @throws as LoadTrialConfig for the file itself (its line:column); core::UsageError (64)
///         `--set KEY=VALUE: <problem>` for a setting that is not valid YAML, cannot be set, or is
///         refused (an unknown key, a bad value).
TrialOptions LoadTrialConfig(const std::filesystem::path& file,
                             const std::filesystem::path& source_dir,
                             const std::vector<ConfigSetting>& settings);
/// Applies a `task:` section (kind, valve_angle_deg, open_angle_deg, valve, target, success,
/// grasp_tolerance_m) to `options`, keeping the operator and composer in step with it.
/// @throws core::ConfigError as ParseTrialConfig.
void ApplyTaskConfig(const core::ConfigNode& task, TrialOptions* options);

/// The complete config of `options` as YAML (every key, resolved values); ParseTrialConfig() of it
/// gives `options` back.
std::string ResolvedConfigYaml(const TrialOptions& options);
/// A complete, commented config with the default values (`teleassist trial --print-defaults`).
std::string DefaultConfigYaml(const std::filesystem::path& source_dir);

/// What a trial measured (also in metrics.json).
struct TrialResult {
  bool success = false;
  bool complete = true;             ///< false when the simulation diverged
  double completion_time_s = -1.0;  ///< first success time, -1 when never
  double sim_time_s = 0.0;
  long steps = 0;
  double wall_time_s = 0.0;  ///< loop only (not in metrics.json: it varies)
  /// Target: tip–target distance; valve: hand–handle distance; at the first success (the end of
  /// the task's last required phase), or at the end of a trial without success.
  double end_error_m = 0.0;
  /// The same distance at the end of the trial (after a release and retreat that follow the
  /// success).
  double final_error_m = 0.0;
  double final_valve_angle_rad = 0.0;
  double trajectory_rmse_m = -1.0;   ///< against reference_path, -1 without one
  double max_torque_fraction = 0.0;  ///< max |τ_i| / τ_max,i over both arms and all steps
  /// max |q̇_i| / q̇_max,i of the remote arm over its joints and the control ticks (the published
  /// joint speed limits, which the tracker does not enforce), and the ticks above 1
  double max_joint_speed_fraction = 0.0;
  long over_speed_ticks = 0;
  long saturated_steps = 0;
  long mujoco_warnings = 0;
  int grasps = 0, releases = 0, mode_switches = 0;
  long fallback_ticks = 0;  ///< control ticks in the out-of-support fallback
  /// Largest change of a remote joint torque between two control ticks, relative to its limit.
  double max_torque_step_fraction = 0.0;
  int operator_corrections = 0, operator_failed_attempts = 0;
  bool operator_gave_up = false;  ///< the operator gave up (a failed state); the trial ended
  double operator_gave_up_time_s = -1.0;  ///< when, −1 when it did not
  double operator_adapted_time_s = -1.0;  ///< when it stopped correcting (adaptation), −1: never
  delay::ChannelStats uplink, downlink;
  int video_frames = 0;
  std::string divergence;  ///< the divergence message when !complete
};

/// `teleassist demos <demos.yaml>`: demonstrations recorded with the scripted operator (no delay,
/// no assistance, no perception error), one per task configuration, in the format `teleassist
/// learn` reads (docs/FORMATS.md):
///
///   trial: {...}                      # optional: any trial keys (operator imprecision, seed, ...)
///   sample_period_s: 0.1              # the demonstrations' sample period
///   configurations:                   # one demonstration each: a task section
///     - {kind: valve, valve_angle_deg: 180}
///     - {kind: valve, valve_angle_deg: 135}
///
/// Writes out_dir/demo_<i>.csv and out_dir/frames.csv (frame 1 the handle at the initial angle,
/// frame 2 at the open angle; or the target), and each trial's folder under out_dir/trials/.
/// Demonstration i uses seed + i. @throws core::ConfigError; core::InternalError naming every
/// configuration whose trial did not complete its task (the others are written first).
struct DemosResult {
  int demonstrations = 0;
  std::vector<double> completion_time_s;
};

DemosResult RecordDemonstrations(const std::filesystem::path& config,
                                 const std::filesystem::path& source_dir,
                                 const std::filesystem::path& out_dir, bool quiet);

/// The names of the task frames a demos config records, in frames.csv's order (its `frames:`, or
/// the paper's frames of `task` when it has none): the `frame_names` to learn its demonstrations
/// with (hsmm::LearnOptions). @throws core::ConfigError as RecordDemonstrations.
std::vector<std::string> DemonstrationFrameNames(const std::filesystem::path& config,
                                                 teleop::TaskKind task);

/// What the loop shows an observer after each control tick (TrialHooks::on_tick). Pointers into the
/// runner's state, valid during the call only; read-only (the loop is the batch trial's).
struct TrialTick {
  double t = 0.0;              ///< simulation time (s)
  const mjModel* m = nullptr;  ///< the composed model
  const mjData* d = nullptr;   ///< the true (undelayed) state of both arms and the objects
  /// The newest downlink packet on the operator side: what the operator perceives now.
  const delay::Received<teleop::DownlinkPacket>* downlink = nullptr;
  const operators::OperatorOutput* command = nullptr;  ///< this tick's operator output
  /// The newest uplink packet the operator side has sent (nullptr before the first send).
  const teleop::UplinkPacket* sent = nullptr;
  const assist::EngineOutput* engine = nullptr;  ///< mode, task, state, fallback
  /// What the remote engine was built with (an operator-side copy of it: live::Predictor).
  const assist::EngineSetup* engine_setup = nullptr;
  bool success = false;
};

/// Optional additions to the loop, for a caller that is not a batch run (teleassist-live): its own
/// operator in place of the config's, and an observer of every control tick. Nothing else changes.
struct TrialHooks {
  /// When set, the trial's operator (called once, with the remote end-effector's start pose).
  std::function<std::unique_ptr<operators::Operator>(const core::Pose& X_start)> make_operator;
  /// When set, called after each control tick; returning false ends the trial there (its folder
  /// is written as at the time limit).
  std::function<bool(const TrialTick&)> on_tick;
};

/// outputs.json, written last into a trial folder: every file the trial wrote (its path in the
/// folder, size in bytes and FNV-1a 64 of the content), so that a reader can tell a complete
/// folder from a damaged one (docs/FORMATS.md). Lists every regular file under `trial_dir` except
/// outputs.json itself, trial.log and run.json (a sweep's additions) and hidden temporaries.
/// @throws core::IoError.
void WriteOutputsManifest(const std::filesystem::path& trial_dir);
/// What is wrong with a trial folder: outputs.json missing or unreadable, a listed file missing or
/// of another size, or (check_hashes, which reads every file) of another content. Empty when the
/// folder is complete.
std::string OutputsProblem(const std::filesystem::path& trial_dir, bool check_hashes);

/// A simulation that diverged (exit code 70), thrown by RunTrial after it wrote every output of
/// the trial so far, with metrics.json saying `complete: false`: a result, not a lost trial.
class TrialDivergedError : public core::InternalError {
 public:
  explicit TrialDivergedError(const std::string& message) : core::InternalError(message) {}
};

class TrialCache;

/// Runs the trial and writes its folder `out_dir` (created if missing).
/// @throws the composer's errors (bad inputs: 65/66), operator file errors (65/66), a start pose
///         outside the joint limits (core::ConfigError, 65), IoError (74); TrialDivergedError (70)
///         naming the divergence after writing what the trial has, marked incomplete.
TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir);
/// The same with `hooks` (the loop, logs and outputs are those of the overload above).
TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir,
                     const TrialHooks& hooks);
/// The same with a sweep worker's cache (trial_cache.hpp): the scene, model files and recordings
/// come from it; the outputs are byte-identical to the overloads above.
TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir,
                     TrialCache& cache);

}  // namespace teleassist::experiments
