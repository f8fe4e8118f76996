#pragma once
// Internal to module reproduce: what the pipeline keeps per task, and the report it writes
// (tables, plots, README). Not installed.

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "teleassist/core/config.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/hsmm/demonstration.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"
#include "teleassist/reproduce/reproduce.hpp"

namespace teleassist::reproduce {

struct LearnedModel {
  ModelVariant variant;
  std::filesystem::path model, phase_model;
  long parameters = 0, phase_parameters = 0;  ///< N_p of the pose and the phase model
  int frames = 0;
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
  std::filesystem::path dir;  ///< its demonstrations
  int count = 0;
  std::vector<core::ConfigNode> configurations;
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
using ErrorMap = std::map<ErrorKey, std::vector<double>>;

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

/// Mean and sample standard deviation.
struct Stat {
  int n = 0;
  double mean = 0.0, std = 0.0;
};
Stat Summarise(const std::vector<double>& values);

/// Writes table1.{md,csv}, table2.{md,csv}, models.md, plots/ and README.md into r.out_dir.
void WriteReport(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                 const std::vector<OfflineTable>& offline, const std::string& offline_note,
                 const RunOptions& r, const Summary& summary);

}  // namespace teleassist::reproduce
