#pragma once
// The files a teleoperation trial writes (docs/FORMATS.md): trajectory.csv row by row, events.csv,
// and at the end metrics.json and manifest.json. Every file goes through core::AtomicFile, so an
// interrupted trial leaves no half-written file behind.

#include <fmt/format.h>

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::experiments::internal {

/// One row of trajectory.csv (the runner fills it at every log period). The vectors are the
/// runner's own (7 entries each), pointed to so that a row costs no allocation.
struct TrajectoryRow {
  double t = 0.0;
  int mode = 0, phase = 0;
  bool gripper = false, grasped = false, success = false;
  core::Pose cmd;       ///< the operator's desired remote end-effector pose
  core::Pose sent;      ///< the master hand through the clutch map, as last sent on the uplink
  core::Pose received;  ///< the newest uplink packet on the remote side
  double uplink_age_s = -1.0, downlink_age_s = -1.0;  ///< -1 before the first packet
  core::Pose ref;                                     ///< the reference the remote tracker follows
  core::Pose ee;                                      ///< the remote end-effector
  const Eigen::VectorXd *master_q = nullptr, *master_qd = nullptr, *master_tau = nullptr;
  const Eigen::VectorXd *remote_q = nullptr, *remote_qd = nullptr, *remote_tau = nullptr;
  double valve_angle = 0.0;
  int contacts = 0;  ///< active contacts (MuJoCo ncon)
  // the assistance engine
  int task = 0, state = -1;  ///< current task, most likely state (−1 without a model)
  bool fallback = false;     ///< out-of-support fallback this tick
  double support_distance = 0.0, vf_phase = 0.0, alpha = 0.0;  ///< NaN-free: 0 when absent
  double ref_std_m = 0.0;  ///< √(mean position variance) of the pose reference (LQR Q = Σ⁻¹)
  const Eigen::VectorXd* occupancy = nullptr;         ///< P(state i), `states` entries
  const Eigen::VectorXd* task_probability = nullptr;  ///< P(task m), `tasks` entries when > 1
};

class TrialLog {
 public:
  /// `states`: the columns p_state_<i> (the engine's largest model); `tasks`: p_task_<m> when > 1;
  /// `columns`: the log.columns patterns (TrajectoryColumnSelection).
  TrialLog(const std::filesystem::path& out_dir, int states, int tasks,
           const std::vector<std::string>& columns = {"*"});
  /// Formats the row's selected columns (shortest round-trip, as core::FormatNumber) into a
  /// buffer reserved for the longest row and kept between rows, and writes it: no allocation.
  void Row(const TrajectoryRow& row);
  /// An event: `t,event,value,detail` (value numeric, detail free text without commas).
  void Event(double t, const std::string& event, double value, const std::string& detail = "");
  /// Commits trajectory.csv and events.csv.
  void Commit();

 private:
  core::AtomicFile trajectory_, events_;
  Eigen::VectorXd row_;
  std::vector<int> selected_;  // indices into row_, in file order
  fmt::memory_buffer text_;
  int states_ = 0, tasks_ = 0;
};

/// The column names of trajectory.csv, in order (before any selection).
std::vector<std::string> TrajectoryColumns(int states, int tasks);
/// Whether a log.columns pattern (a name, `*` matching any run of characters) can match a column
/// of some trial (p_state_<i> and p_task_<m> for any i, m).
bool IsTrajectoryColumnPattern(const std::string& pattern);
/// The indices of `columns` that a pattern of `patterns` matches, in order; `t` always.
std::vector<int> TrajectoryColumnSelection(const std::vector<std::string>& columns,
                                           const std::vector<std::string>& patterns);
/// Reads `log: {period_s, columns}` (and the older top-level `log_period_s`) into `o`.
/// @throws core::ConfigError at the key: a period that is not > 0, a pattern matching no column,
///         an empty list, both `log_period_s` and `log.period_s`.
void ParseLogOptions(const core::ConfigNode& root, TrialOptions* o);

/// One sample of demonstration.csv (demonstration_period_s > 0).
struct DemoSample {
  double t;
  core::Pose X;  ///< the remote end-effector
  bool gripper;
  teleop::TaskObjects objects;  ///< as sensed at the sample (the moving frames' poses)
};
/// demonstration.csv (t, pose, gripper; times from the first sample, demonstration_period_s
/// apart), frames.csv (the static task frames of options.demonstration_frames, or the paper's
/// frames when it is empty, posed with `objects` at the end of the trial, as demonstration 1) and,
/// when a frame moves, frames_moving.csv (its pose at every sample).
void WriteDemonstration(const std::filesystem::path& out_dir, const std::vector<DemoSample>& demo,
                        const TrialOptions& options, const teleop::TaskObjects& objects);

/// metrics.json of a result.
std::string MetricsJson(const TrialOptions& options, const TrialResult& result);
/// manifest.json: program version, git commit, MuJoCo version, seed, config hash.
std::string ManifestJson(const TrialOptions& options, const std::string& resolved_config);

}  // namespace teleassist::experiments::internal
