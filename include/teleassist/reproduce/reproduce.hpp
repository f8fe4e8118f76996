#pragma once
/// @file
/// `teleassist reproduce`: the paper's experiments (Sec. IV-B) end to end in simulation.
///
///  1. Demonstrations by the scripted operator (experiments::RecordDemonstrations) for every task
///     configuration, split into train and test sets as the paper does.
///  2. Learning on the training set: per task one or more model variants (the paper's K and the
///     testbed's), each with its phase-input twin for virtual fixtures; N_p printed.
///  3. Table I: every demonstration d replayed by the recorded operator while the remote scene is
///     in configuration c, in every mode, through the full simulation; the remote end-effector path
///     against the demonstration recorded for c (errors.hpp: what exactly is computed).
///  4. Table II: closed-loop scripted operators perform each task per mode from `repeats`
///     different initial conditions under a stated delay: every member of a population of
///     operators (docs/OPERATOR.md), once per behaviour family (accepting, insisting), or the mode
///     configs' single operator; completion time and success rate.
///  5. Tables (Markdown and CSV) beside the paper's figures and ratios to DC, with 95 % intervals
///     (module stats: bootstrap means and medians, Wilson success rates, each mode's paired ratio
///     to DC and its Wilcoxon p-value), plots (gnuplot), one video per task and mode, and a README
///     that says what ran and what came out.
///
/// The trials run through sweep::RunSweep (parallel child processes, each finished trial renamed
/// into place), so an interrupted reproduce resumes where it stopped. The options file is
/// configs/reproduce.yaml (docs/FORMATS.md).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/hsmm/relevance.hpp"
#include "teleassist/operators/population.hpp"
#include "teleassist/stats/resample.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::reproduce {

/// One learned model of a task: K states (the phase twin has K as well).
struct ModelVariant {
  std::string name;  ///< e.g. `paper`, `testbed`
  int states = 7;
  /// The task frames it learns with, by name (e.g. the paper's `[handle_initial, open]`); empty:
  /// every frame the demonstrations recorded.
  std::vector<std::string> frames;
  /// How its trials and its offline paths fuse the frames (assistance.frame_weighting).
  hsmm::FrameWeighting weighting = hsmm::FrameWeighting::kRelevance;
};

struct TaskPlan {
  std::string name;  ///< `target` or `valve`
  teleop::TaskKind task = teleop::TaskKind::kValve;
  std::filesystem::path demos_config;  ///< a `teleassist demos` config (its configurations)
  std::vector<int> train, test;        ///< 1-based configuration numbers
  /// Folder of the per-mode trial configs `<name>_<mode>.yaml` (their operator, delay-free
  /// assistance options); Table II starts from them.
  std::filesystem::path trial_configs;
  std::vector<ModelVariant> models;
};

struct Table2Options {
  int repeats = 5;       ///< initial conditions per operator, task and mode
  double delay_s = 1.0;  ///< one-way delay of both links
  double time_limit_s = 60;
  /// The operators: a population (operators::PopulationOptions; size, seed and any range), each
  /// member from every initial condition, once per behaviour family. Disabled: the operator of
  /// each `<task>_<mode>.yaml`, `repeats` times.
  operators::PopulationOptions population;
  std::vector<operators::Family> families = {operators::Family::kAccepting,
                                             operators::Family::kInsisting};
};

struct ReproduceOptions {
  std::filesystem::path file;      ///< the options file (for messages)
  std::vector<std::string> modes;  ///< assistance modes, `dc` first
  std::vector<TaskPlan> tasks;
  Table2Options table2;
  /// Table I offline on the real Baxter valve recordings (data/baxter_valve; skipped with a note
  /// when the plan's folder is absent), with the valve task's split and K.
  std::filesystem::path real_valve_data;
  int real_valve_states = 7;
  /// Table I in simulation on the same recordings (`real_valve_data.trial_config`; empty: none):
  /// the trial config every replay starts from (configs/replay_real_demo.yaml: the real
  /// placement, the derived gripper, the path's posture), each recording replayed in each test
  /// configuration (its frame 1's valve angle) and mode, with the model learned on the split.
  std::filesystem::path real_valve_trial_config;
  int video_width = 480, video_height = 360;
  bool videos = true;
  // what the quick default runs (full: everything)
  std::vector<std::string> quick_models;  ///< model variants
  int quick_table1_demos = 2;             ///< demonstrations d per configuration c (test c only)
  int quick_table2_repeats = 2;
  int quick_table2_population = 4;  ///< operators of the population in the quick plan
};

/// Reads configs/reproduce.yaml. `quick` narrows the plan as its `quick:` section says.
/// @throws core::ConfigError (65) naming the file, the place and the problem;
///         core::MissingInputError (66) for a missing file.
ReproduceOptions LoadReproduceOptions(const std::filesystem::path& file, bool quick);

struct RunOptions {
  std::filesystem::path out_dir;     ///< results/reproduce
  std::filesystem::path program;     ///< the `teleassist` executable (trials run as children)
  std::filesystem::path source_dir;  ///< the project (defaults, trial IDs)
  int jobs = 0;                      ///< parallel trials; <= 0: every core
  bool quick = true;
  bool progress = true;
  /// Seed of the tables' bootstrap resampling (`--resampling-seed`); one stream per table cell.
  std::uint64_t resampling_seed = stats::kDefaultSeed;
};

struct Summary {
  int trials = 0, failed = 0;
  int ran = 0;  ///< trials run by this call (the others were complete from an earlier run)
  bool interrupted = false;
  double wall_time_s = 0.0;
};

/// Runs the whole pipeline into options.out_dir (resuming what a previous run finished).
/// @throws the errors of its inputs (config 65, missing files 66), core::IoError (74),
///         core::InternalError (70) when demonstrations fail.
Summary Reproduce(const ReproduceOptions& plan, const RunOptions& options);

}  // namespace teleassist::reproduce
