#pragma once
// Internal to module reproduce: what the pipeline keeps per task, and the report it writes
// (tables, plots, README). Not installed.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "teleassist/core/config.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/hsmm/demonstration.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"
#include "teleassist/reproduce/reproduce.hpp"
#include "teleassist/stats/paired.hpp"
#include "teleassist/stats/proportion.hpp"

namespace teleassist::reproduce {

struct LearnedModel {
  ModelVariant variant;
  std::filesystem::path model, phase_model;
  long parameters = 0, phase_parameters = 0;  ///< N_p of the pose and the phase model
  int frames = 0;
  /// The demonstrations' frames it was learned with (indices; empty: all of them).
  std::vector<int> frame_indices;
  double log_likelihood = 0.0;
  int iterations = 0;
  int unused_states = 0;  ///< states no Viterbi path visits
};

/// One trial of a table: what it is, its options, its folder once run.
struct Job {
  std::string task, model, mode;  ///< model: a variant's name, `-` for direct control
  int c = 0;                      ///< the scene's configuration (1-based)
  int d = 0;                      ///< Table I: the replayed demonstration; 0 otherwise
  int repeat = -1;                ///< Table II: the initial condition (0-based); −1 otherwise
  /// Table II: the operators' behaviour family (`accepting`, `insisting`; `-`: the mode config's
  /// operator) and the population member (−1: none)
  std::string family = "-";
  int member = -1;
  experiments::TrialOptions options;
  std::filesystem::path dir;  ///< the trial's folder (sweep runner: out/ID)
};

struct TaskData {
  const TaskPlan* plan = nullptr;
  std::shared_ptr<const TaskPlan> owned_plan;  ///< `plan` when it is none of the plan's tasks
  std::filesystem::path dir;                   ///< its demonstrations
  int count = 0;
  std::vector<core::ConfigNode> configurations;
  std::vector<std::string> frame_names;  ///< the frames its demonstrations record, in order
  std::string plan_file;                 ///< the reproduce plan (for messages)
  std::vector<std::filesystem::path> demo_files, trial_configs;
  std::vector<double> duration_s;
  double sample_period_s = 0.1;
  std::vector<LearnedModel> models;
  std::vector<Job> table1, table2;
};

/// Table I's errors (cm²) per model (`-` for DC), mode and set (test or train).
struct ErrorKey {
  std::string model, mode;
  bool test = false;
  bool operator<(const ErrorKey& o) const {
    return std::tie(model, mode, test) < std::tie(o.model, o.mode, o.test);
  }
};
/// The valve task's segments for Table I's error per segment (table1_segments.cpp).
inline constexpr int kSegments = 4;
inline constexpr std::array<const char*, kSegments> kSegmentNames = {"reach", "grasp", "turn",
                                                                     "retreat"};
/// Half the grasp segment about the gripper's closing (s).
inline constexpr double kGraspHalf_s = 0.5;
/// One Table I pair's outcome.
struct PairResult {
  double error_cm2 = 0.0;
  /// the squared error's mean per segment (valve, offline), NaN for an empty segment or another
  /// task
  std::array<double, kSegments> segment_cm2 = {NAN, NAN, NAN, NAN};
  int success = -1;  ///< the trial's success (simulation: 0 or 1); −1 offline
  /// VFC in simulation: the largest drop of the fixture's phase below its running maximum over
  /// the trial (PhaseRunBack); NaN otherwise
  double phase_back = NAN;
};
/// Per cell, its pairs by (configuration c, demonstration d), both 1-based.
using PairMap = std::map<std::pair<int, int>, PairResult>;
using ErrorMap = std::map<ErrorKey, PairMap>;

/// Table I offline: one task's errors from the models' outputs alone.
struct OfflineTable {
  std::string name;  ///< e.g. `valve`, `valve (real Baxter recordings)`
  teleop::TaskKind task = teleop::TaskKind::kValve;
  std::vector<LearnedModel> models;
  ErrorMap errors;
};
struct OfflineModel {
  LearnedModel info;
  hsmm::TpHsmm model, phase_model;
  double phase_steepness = 8.0;
};

/// Every (configuration c, demonstration d) pair of `demos`, per mode: dc — d itself; sc — GMR on
/// every sample of d, adapted to c's frames; ac — the plan from d's first sample over c's length;
/// vfc — GMR of the phase model on d's logistic phase; against demonstration c (Table I's metrics).
/// @throws core::InternalError when a model does not adapt or a query fails.
OfflineTable OfflineErrors(const std::string& name, teleop::TaskKind task,
                           const std::vector<std::string>& modes,
                           const std::vector<hsmm::Demonstration>& demos,
                           const std::vector<int>& test, const std::vector<OfflineModel>& models);
/// A variant learned on `train` (1-based) of `demos`, with its phase twin.
OfflineModel LearnOffline(const std::vector<hsmm::Demonstration>& demos,
                          const std::vector<int>& train, const ModelVariant& variant);
/// The pipeline's learned model files, loaded.
OfflineModel LoadOffline(const LearnedModel& learned);

/// Positions (x, y, z per row) of a demonstration-format file.
/// @throws what core::ReadCsv throws; core::FileFormatError without the x, y, z columns.
Eigen::MatrixX3d ReadPositions(const std::filesystem::path& file);

/// Table I's valve metric: the mean over time-aligned samples (row k of both, k < the shorter
/// length) of the squared distance |a_k − b_k|² (m²).
double MeanSquaredPathError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b);
/// Table I's target metric: the squared distance of the last rows (m²).
double SquaredEndPointError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b);

/// Sample bounds of the valve's segments in configuration c's demonstration: reach [b0, b1),
/// grasp [b1, b2) (kGraspHalf_s either side of the gripper's closing), turn [b2, b3) (to the
/// release), retreat [b3, b4 = N). The gripper is the demonstration's column, or derived from its
/// path (operators/gripper_derivation.hpp, frame 1 the handle, frame 2 the open pose) without one.
using SegmentBounds = std::array<Eigen::Index, kSegments + 1>;
/// nullopt when the gripper never closes (or, without a column, fewer than two frames).
/// @throws what operators::DeriveGrip throws (a path that never dwells at the handle).
std::optional<SegmentBounds> ValveSegments(const hsmm::Demonstration& c, double grasp_half_s);
/// MeanSquaredPathError over each segment's samples (of those both paths have); NaN when empty.
std::array<double, kSegments> SegmentErrors(const Eigen::MatrixX3d& path,
                                            const Eigen::MatrixX3d& goal, const SegmentBounds& b);
/// The per-segment table of a valve Table I (test set) as Markdown, and CSV rows
/// `table,model,mode,segment,pairs,mse_mean_cm2,ratio_to_dc,ratio_lo,ratio_hi`; seeds
/// stats::SeedFor(seed, "table1_segments/<table>/<model>/<mode>/<segment>").
void Table1Segments(const std::string& title, const std::string& table,
                    const std::vector<LearnedModel>& models, const std::vector<std::string>& modes,
                    const ErrorMap& errors, std::uint64_t seed, std::ostream& md,
                    std::ostream& csv);

/// Mean and sample standard deviation.
struct Stat {
  int n = 0;
  double mean = 0.0, std = 0.0;
};
Stat Summarise(const std::vector<double>& values);

/// Table I's statistics of one (model, mode, set).
struct Table1Cell {
  stats::SampleSummary error;  ///< the pairs' errors (cm²)
  /// Σ error / Σ DC's error over the pairs (c, d) both have, with a paired BCa interval (pairs
  /// resampled); dc: 1 without an interval; NaN without DC's pairs
  stats::Estimate ratio;
  stats::Proportion success;        ///< simulation: successful trials / pairs (n = 0 offline)
  stats::SampleSummary phase_back;  ///< VFC in simulation: PhaseRunBack per trial (n = 0 else)
  double phase_back_max = NAN;
};
/// Per (model, mode, set): the errors' mean with a BCa interval and their median with a
/// percentile interval (stats::Summarize), seeded per cell with
/// stats::SeedFor(seed, "table1/<protocol>/<task>/<model>/<mode>/<set>"); the ratio to DC with
/// ".../ratio_to_dc", the phase's run-back with ".../vf_phase_back".
using Table1Cells = std::map<ErrorKey, Table1Cell>;
Table1Cells Table1Statistics(const std::string& protocol, const std::string& task,
                             const ErrorMap& errors, std::uint64_t seed);
/// The largest drop of column `vf_phase` below its running maximum (the virtual fixture's phase
/// running back) in a trajectory.csv, over its finite values; NaN without any.
/// @throws what core::ReadCsv throws (a missing file, a malformed line).
double PhaseRunBack(const std::filesystem::path& trajectory);

/// Table II's statistics of one (family, model, mode) of a task.
struct Table2Cell {
  stats::Proportion success;      ///< successful / run, Wilson interval
  stats::SampleSummary time;      ///< completion time of the successful trials
  bool compared = false;          ///< a mode other than dc, paired with dc
  stats::PairedComparison vs_dc;  ///< over the trials of equal operator and initial condition
  /// what the operators did, over every trial (why a mode is or is not faster): corrective
  /// strokes per trial (mean, BCa), failed attempts per trial, trials given up
  stats::SampleSummary corrections;
  double failed_attempts = NAN;
  int gave_up = 0;
};
/// Keyed by (family, model, mode): the operators' family (`-`: the mode configs' operator), the
/// model variant (`-` for direct control) and the mode.
using Table2Key = std::tuple<std::string, std::string, std::string>;
using Table2Cells = std::map<Table2Key, Table2Cell>;
/// Table II's cells from the trials' metrics: each mode's trial paired with the dc trial of the
/// same family, population member, initial condition c and repeat; seeds stats::SeedFor(seed,
/// "table2/<task>/[<family>/]<model>/<mode>/time" and ".../ratio_to_dc"; the family only with a
/// population). Trials without metrics count in `missing`.
/// @throws core::FileFormatError for a metrics.json that is not JSON.
Table2Cells Table2Statistics(const TaskData& data, std::uint64_t seed, int* missing);
/// Where Table II's time goes (table2_phases.cpp): per (family, model, mode) the mean duration of
/// each of the operator's phases (events.csv: from a phase's first start to the next phase's, the
/// last to the success) over the successful trials, with a BCa interval (seeds
/// "table2_phases/<task>/<family>/<model>/<mode>/<phase>"); rows
/// `task,family,model,mode,phase,n,mean_s,mean_lo_s,mean_hi_s` into `csv`; returns the Markdown.
std::string Table2Phases(const ReproduceOptions& plan, const TaskData& data, std::uint64_t seed,
                         std::ostream& csv);
/// The families of a task's Table II trials, in the order they ran.
std::vector<std::string> Table2Families(const TaskData& data);

/// The plots into `dir` (report_plots.cpp): per task Table I and II as bars with their 95 %
/// intervals, the paired ratios to DC beside the paper's, one Table I pair's paths, the model.
/// Returns the PNG names written.
std::vector<std::string> WritePlots(const ReproduceOptions& plan,
                                    const std::vector<TaskData>& tasks,
                                    const std::vector<Table1Cells>& table1,
                                    const std::vector<Table2Cells>& table2,
                                    const std::filesystem::path& dir);
/// The paper's Table II time (s) of a task and mode, or its ratio to DC (NaN when absent).
double PaperTable2(const std::string& task, const std::string& mode, bool ratio);
/// Table I's errors of a task's trials (cm², per model, mode and set); trials without a
/// demonstration.csv count in `missing`; every pair as a CSV row into `pairs` when given.
ErrorMap Table1Errors(const TaskData& data, int* missing, std::ostream* pairs = nullptr);
/// A gnuplot string literal.
std::string GpString(const std::string& s);

// ---- the report's text helpers (report.cpp) -----------------------------------------------------

/// The paper's Table I ratio to DC of a task and mode on the test or train set ("" if none).
std::string PaperRatio(const std::string& task, const std::string& mode, bool test);
/// A number for a CSV field: empty when NaN.
std::string Field(double v);
/// "v [lo, hi]" to `digits`, "v" without an interval, "–" without a value; " †" after a
/// bootstrap interval of fewer than stats::kFewObservations observations n (n < 0: none).
std::string WithInterval(const stats::Estimate& e, int digits, int n = -1);
/// The footnote of the † above.
std::string FewNote();
/// One task's Table I rows (Markdown and CSV, table1.cpp) from its errors under `table`
/// (the protocol); returns the statistics.
Table1Cells Table1Section(const std::string& title, const std::string& metric,
                          const std::string& task, const std::vector<LearnedModel>& models,
                          const std::vector<std::string>& modes, const ErrorMap& errors,
                          const std::string& table, std::uint64_t seed, std::ostream& md,
                          std::ostream& csv);
/// table1.csv's header line.
std::string Table1CsvHeader();
/// A trial's outcome from its metrics.json (nullopt without one).
struct Outcome {
  bool success = false;
  double time_s = 0.0;
  int corrections = 0, failed_attempts = 0;  ///< the operator's (metrics operator_*)
  bool gave_up = false;
};
/// @throws core::FileFormatError for a metrics.json that is not JSON, or a successful trial
///         without a positive completion time.
std::optional<Outcome> ReadOutcome(const std::filesystem::path& dir);

/// Writes table1.{md,csv}, table2.{md,csv}, models.md, plots/ and README.md into r.out_dir;
/// `real`: Table I in simulation on the real recordings (RealValveTable1), rows `simulation_real`.
void WriteReport(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                 const std::vector<OfflineTable>& offline, const std::string& offline_note,
                 const RunOptions& r, const Summary& summary,
                 const std::vector<TaskData>& real = {});

// ---- the pipeline's trial helpers (reproduce.cpp) ----------------------------------------------

/// Table I trials run this long past the longer of the two demonstrations (s).
inline constexpr double kTable1Settle_s = 10.0;

/// The trial config of `mode` for the task (`<trial_configs>/<task>_<mode>.yaml`).
/// @throws core::MissingInputError when it does not exist; what LoadTrialConfig throws.
experiments::TrialOptions ModeConfig(const TaskData& data, const std::string& mode,
                                     const RunOptions& r);
/// The learned model (and its phase twin) as the trial's only model of `task`.
void UseModel(const LearnedModel& m, teleop::TaskKind task, experiments::TrialOptions* o);
/// A job's identity (what the tables group by): task, model (`-` without one), mode, c.
Job MakeJob(const TaskData& data, const LearnedModel* m, const std::string& mode, int c);
/// Runs the jobs as one sweep in `trials_root/<name>_<hash of their IDs>`, resuming finished
/// trials; sets each job's dir and adds to *summary.
void RunJobs(const std::string& name, std::vector<Job>* jobs,
             const std::filesystem::path& trials_root, const RunOptions& r, Summary* summary);

// ---- Table I in simulation on the real Baxter recordings (real_valve.cpp) ----------------------

/// When the plan has real_valve_data with a trial_config and the recordings are there: a K =
/// real_valve_states model (and its phase twin) learned on `valve`'s training split of the real
/// recordings (models/valve_real_paper*.json), and Table I's trials on them: every recording d
/// (quick: the plan's first train and test ones) replayed in every test configuration c (full:
/// every configuration) of the recordings, at the real placement and c's frame-1 valve angle, in
/// every mode, no delay, through the full simulation (trial_config: the derived gripper, the
/// path's posture). The result reads as a TaskData (task name `valve_real`, its demo_files the
/// recordings) for the report; nullopt without the data (the offline table's note says so).
std::optional<TaskData> RealValveTable1(const ReproduceOptions& plan, const TaskData& valve,
                                        const RunOptions& r, Summary* summary);

}  // namespace teleassist::reproduce
