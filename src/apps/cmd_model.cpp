// `teleassist model inspect|condition|plan`: reads a model file and prints a summary, the GMR
// output for given inputs and task frames (paper Eq. 4–9), or the planned state sequence and
// stepwise reference for autonomous control (Eq. 10–11), as CSV.
#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/core/status.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/model_file.hpp"
#include "teleassist/hsmm/plan.hpp"
#include "teleassist/hsmm/support.hpp"

namespace teleassist::apps {
namespace {

namespace fs = std::filesystem;
using core::FormatNumber;

// ------------------------------------------------------------------------------------------------
// shared argument handling

/// Task frames given on the command line: --frame (repeated) or --frames FILE [--demo N].
struct FrameArgs {
  std::vector<std::string> frame;
  std::string frames_file;
  int demo = 0;
};

void AddFrameOptions(CLI::App* cmd, FrameArgs* args) {
  cmd->add_option("--frame", args->frame,
                  "A task frame as \"x y z qw qx qy qz\", once per frame of the model, in order");
  cmd->add_option("--frames", args->frames_file,
                  "Frames file (demo,frame,x,y,z,qw,qx,qy,qz), with --demo choosing its rows");
  cmd->add_option("--demo", args->demo, "Which demo's frames of --frames to use")
      ->check(CLI::PositiveNumber);
}

/// Numbers separated by spaces and/or commas.
std::vector<double> ParseNumbers(const std::string& text, const std::string& option) {
  std::vector<double> values;
  size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && (text[k] == ' ' || text[k] == ',' || text[k] == '\t')) ++k;
    if (k == text.size()) break;
    size_t end = k;
    while (end < text.size() && text[end] != ' ' && text[end] != ',' && text[end] != '\t') ++end;
    double value = 0.0;
    const std::from_chars_result r = std::from_chars(text.data() + k, text.data() + end, value);
    if (r.ec != std::errc() || r.ptr != text.data() + end || !std::isfinite(value)) {
      throw core::UsageError(option + ": '" + text.substr(k, end - k) + "' is not a number (in '" +
                             text + "')");
    }
    values.push_back(value);
    k = end;
  }
  return values;
}

/// A pose "x y z qw qx qy qz" with a unit quaternion (renormalised within kQuatNormTolerance).
core::Pose ParsePose(const std::string& text, const std::string& option) {
  const std::vector<double> v = ParseNumbers(text, option);
  if (v.size() != 7) {
    throw core::UsageError(option + ": expected 7 numbers \"x y z qw qx qy qz\", got " +
                           std::to_string(v.size()) + " ('" + text + "')");
  }
  core::Pose pose;
  pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
  const core::Quat4 q(v[3], v[4], v[5], v[6]);
  if (!(std::abs(q.norm() - 1.0) <= hsmm::kQuatNormTolerance)) {
    throw core::UsageError(option + ": quaternion (qw, qx, qy, qz) has norm " +
                           FormatNumber(q.norm()) + ", expected 1 (within " +
                           FormatNumber(hsmm::kQuatNormTolerance) + ") in '" + text + "'");
  }
  pose.q = hsmm::RenormaliseQuaternion(q);
  return pose;
}

std::vector<core::Pose> ResolveFrames(const FrameArgs& args, const hsmm::TpHsmm& model) {
  std::vector<core::Pose> frames;
  if (!args.frame.empty() && !args.frames_file.empty()) {
    throw core::UsageError("give the task frames either with --frame or with --frames, not both");
  }
  if (!args.frames_file.empty()) {
    const hsmm::FramesTable table = hsmm::ReadFramesCsv(args.frames_file);
    int demo = args.demo;
    if (demo == 0) {
      if (table.poses.size() != 1) {
        throw core::UsageError(args.frames_file + " has the frames of " +
                               std::to_string(table.poses.size()) +
                               " demos: choose one with --demo N");
      }
      demo = table.poses.begin()->first;
    }
    const auto found = table.poses.find(demo);
    if (found == table.poses.end()) {
      std::string have;
      for (const auto& entry : table.poses)
        have += (have.empty() ? "" : ", ") + std::to_string(entry.first);
      throw core::UsageError("--demo " + std::to_string(demo) + ": " + args.frames_file +
                             " has no frames for it (it has demos " + have + ")");
    }
    frames = found->second;
  } else {
    if (args.demo != 0) throw core::UsageError("--demo needs --frames");
    for (const std::string& f : args.frame) frames.push_back(ParsePose(f, "--frame"));
  }
  if (static_cast<int>(frames.size()) != model.num_frames) {
    throw core::UsageError("the model has " + std::to_string(model.num_frames) +
                           " task frames, got " + std::to_string(frames.size()) +
                           (args.frames_file.empty() ? " --frame options" : " from --frames"));
  }
  return frames;
}

/// Loads a model file and checks that the inference code can use it (D = D_in + 7).
hsmm::TpHsmm LoadUsableModel(const std::string& path) {
  hsmm::TpHsmm model = hsmm::LoadModel(path);
  try {
    hsmm::ValidateModel(model);
  } catch (const std::invalid_argument& e) {
    throw core::FileFormatError(path, "", std::string("cannot be used for inference: ") + e.what());
  }
  return model;
}

/// An adaptation that fails is a property of the model for these frames: bad data (exit 65).
void CheckAdapted(core::Status status, const hsmm::AdaptedModel& adapted,
                  const std::string& model_path) {
  if (status == core::Status::kOk) return;
  std::string where;
  if (adapted.failed_state() >= 0) {
    where = " at state " + std::to_string(adapted.failed_state()) +
            (adapted.failed_frame() >= 0 ? ", frame " + std::to_string(adapted.failed_frame())
                                         : std::string(", product of the frames"));
  }
  throw core::FileFormatError(
      model_path, "",
      "cannot be adapted to these frames (" + std::string(core::StatusName(status)) + where + ")");
}

/// Writes CSV to a file (atomically) or to stdout.
class CsvOutput {
 public:
  explicit CsvOutput(const std::string& path) {
    if (!path.empty()) file_ = std::make_unique<core::AtomicFile>(path);
  }
  std::ostream& stream() { return file_ ? file_->stream() : std::cout; }
  void Finish() {
    if (file_) {
      file_->Commit();
    } else {
      std::cout.flush();
      if (!std::cout) throw core::IoError("stdout", "write failed");
    }
  }

 private:
  std::unique_ptr<core::AtomicFile> file_;
};

std::vector<std::string> InputNames(const hsmm::TpHsmm& m) {
  return {m.variable_names.begin(), m.variable_names.begin() + m.input_dim};
}
std::vector<std::string> OutputNames(const hsmm::TpHsmm& m) {
  return {m.variable_names.begin() + m.input_dim, m.variable_names.end()};
}

/// A number for a human summary: 6 significant digits (the file keeps every digit).
std::string Short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

/// Counts the inputs outside the model's support (hsmm/support.hpp) and warns once per run on
/// stderr, naming the first such row: GMR and the planner extrapolate there. The exit code is
/// not changed (the outputs are computed as asked).
class SupportWarning {
 public:
  SupportWarning(const hsmm::AdaptedModel& adapted, std::string source)
      : support_(adapted), source_(std::move(source)) {}
  /// Checks input row `row` (1-based).
  void Check(const Eigen::Ref<const Eigen::VectorXd>& input, long row) {
    ++rows_;
    hsmm::SupportCheck check;
    if (support_.Step(input, &check) != core::Status::kOk || check.inside) return;
    if (outside_++ == 0) {
      first_row_ = row;
      first_distance_ = check.min_mahalanobis;
    }
  }
  void Report() const {
    if (outside_ == 0) return;
    std::string counts;
    if (rows_ > 1) {
      counts = " (" + std::to_string(outside_) + " of " + std::to_string(rows_) +
               " input rows are outside)";
    }
    std::fprintf(stderr,
                 "warning: %s: input row %ld is outside the model's support (Mahalanobis "
                 "distance %s > bound %s)%s\n",
                 source_.c_str(), first_row_, Short(first_distance_).c_str(),
                 Short(support_.bound()).c_str(), counts.c_str());
  }

 private:
  hsmm::SupportChecker support_;
  std::string source_;
  long rows_ = 0, outside_ = 0, first_row_ = 0;
  double first_distance_ = 0.0;
};

// ------------------------------------------------------------------------------------------------
// inspect

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

void RunInspect(const std::string& path) {
  const hsmm::TpHsmm m = hsmm::LoadModel(path);
  const int K = m.num_states;
  std::printf("%s: TP-HSMM (%s, format_version %d)\n", path.c_str(), hsmm::kModelFormatName,
              hsmm::kModelFormatVersion);
  std::string in, out;
  for (const std::string& n : InputNames(m)) in += " " + n;
  for (const std::string& n : OutputNames(m)) out += " " + n;
  std::printf("dimensions: K = %d states, P = %d frames, D = %d (input %d:%s; output %d:%s)\n", K,
              m.num_frames, m.dim, m.input_dim, in.c_str(), m.output_dim(), out.c_str());
  std::printf("dt = %s s, s_max = %d steps (%s s)\n", Short(m.dt).c_str(), m.s_max,
              Short(m.s_max * m.dt).c_str());
  std::printf("parameters: N_p = %ld\n", m.ParameterCount());
  std::printf("states (0-based, as in the file's /states/<i>):\n");
  std::printf("  %5s %8s %8s %22s %20s  %s\n", "state", "initial", "mixing", "duration (steps)",
              "duration (s)", "most likely successor");
  for (int i = 0; i < K; ++i) {
    Eigen::Index next = 0;
    const double a = m.transition.row(i).maxCoeff(&next);
    const std::string successor =
        a > 0.0 ? std::to_string(next) + " (a = " + Fixed(a, 3) + ")" : "none (final state)";
    const std::string steps = Fixed(m.duration_mean(i), 1) + " ± " + Fixed(m.duration_std(i), 1);
    const std::string seconds =
        Fixed(m.duration_mean(i) * m.dt, 2) + " ± " + Fixed(m.duration_std(i) * m.dt, 2);
    std::printf("  %5d %8s %8s %22s %20s  %s\n", i, Fixed(m.initial(i), 3).c_str(),
                Fixed(m.mixing(i), 3).c_str(), steps.c_str(), seconds.c_str(), successor.c_str());
  }
  const hsmm::TrainingInfo& t = m.training;
  std::printf("training: init %s, seed %u, %d EM iterations, log-likelihood %s\n", t.init.c_str(),
              t.seed, t.iterations, FormatNumber(t.log_likelihood).c_str());
  std::printf("  regularisation: absolute %s, relative %s; input: %s\n",
              FormatNumber(t.reg_absolute).c_str(), FormatNumber(t.reg_relative).c_str(),
              t.phase_input ? "phase variable" : "global pose");
  std::printf("  data files (%zu):\n", t.data_files.size());
  for (const std::string& f : t.data_files) std::printf("    %s\n", f.c_str());
}

// ------------------------------------------------------------------------------------------------
// condition

struct ConditionArgs {
  std::string model;
  FrameArgs frames;
  std::vector<std::string> input;
  std::string input_csv;
  bool variance = false;
  std::string out;
};

/// The inputs, one row each (D_in columns), and the time column of --input-csv when it has one.
Eigen::MatrixXd ResolveInputs(const ConditionArgs& args, const hsmm::TpHsmm& m,
                              std::optional<Eigen::VectorXd>* time) {
  const std::vector<std::string> names = InputNames(m);
  const int din = m.input_dim;
  if (args.input.empty() == args.input_csv.empty()) {
    throw core::UsageError("give the inputs either with --input (repeatable) or with --input-csv");
  }
  Eigen::MatrixXd inputs;
  std::vector<int> lines;
  std::string source;
  if (!args.input_csv.empty()) {
    const core::CsvTable table = core::ReadCsv(args.input_csv);
    inputs.resize(table.values.rows(), din);
    for (int c = 0; c < din; ++c) inputs.col(c) = table.Column(names[c]);
    if (table.HasColumn("t")) *time = table.Column("t");
    lines = table.line_of_row;
    source = args.input_csv;
  } else {
    inputs.resize(static_cast<Eigen::Index>(args.input.size()), din);
    for (size_t r = 0; r < args.input.size(); ++r) {
      const std::vector<double> v = ParseNumbers(args.input[r], "--input");
      if (static_cast<int>(v.size()) != din) {
        std::string expected;
        for (const std::string& n : names) expected += (expected.empty() ? "" : " ") + n;
        throw core::UsageError("--input: expected " + std::to_string(din) + " numbers \"" +
                               expected + "\", got " + std::to_string(v.size()) + " ('" +
                               args.input[r] + "')");
      }
      inputs.row(static_cast<Eigen::Index>(r)) = Eigen::RowVectorXd::Map(v.data(), din);
    }
  }
  if (inputs.rows() == 0) throw core::UsageError("--input-csv: " + args.input_csv + " has no rows");
  // a pose input must carry a unit quaternion
  if (din == hsmm::kPoseDim) {
    for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
      const core::Quat4 q = inputs.row(r).tail<4>().transpose();
      const double norm = q.norm();
      if (!(std::abs(norm - 1.0) <= hsmm::kQuatNormTolerance)) {
        const std::string where =
            source.empty() ? "--input '" + args.input[static_cast<size_t>(r)] + "'"
                           : source + ":" + std::to_string(lines[static_cast<size_t>(r)]);
        throw core::FileFormatError(where, "",
                                    "quaternion (qw, qx, qy, qz) has norm " + FormatNumber(norm) +
                                        ", expected 1 (within " +
                                        FormatNumber(hsmm::kQuatNormTolerance) + ")");
      }
      inputs.row(r).tail<4>() = hsmm::RenormaliseQuaternion(q).transpose();
    }
  }
  return inputs;
}

void RunCondition(const ConditionArgs& args) {
  const hsmm::TpHsmm m = LoadUsableModel(args.model);
  const std::vector<core::Pose> frames = ResolveFrames(args.frames, m);
  std::optional<Eigen::VectorXd> time;
  const Eigen::MatrixXd inputs = ResolveInputs(args, m, &time);

  // Eq. (2)-(3) for these frames, then GMR (Eq. 4-9) per input
  hsmm::AdaptedModel adapted(m);
  CheckAdapted(adapted.Adapt(frames), adapted, args.model);
  hsmm::GmrOptions options;
  options.compute_jacobian = false;
  hsmm::Gmr gmr(adapted, options);
  hsmm::GmrResult result = gmr.MakeResult();
  SupportWarning support(adapted, args.input_csv.empty() ? "--input" : args.input_csv);

  std::vector<std::string> columns;
  if (time) columns.emplace_back("t");
  for (const std::string& n : InputNames(m)) columns.push_back(n);
  for (const std::string& n : OutputNames(m)) columns.push_back("mu_" + n);
  if (args.variance) {
    for (const std::string& n : OutputNames(m)) columns.push_back("var_" + n);
  }
  CsvOutput out(args.out);
  core::WriteCsvHeader(out.stream(), columns);
  const int din = m.input_dim, dout = m.output_dim();
  Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
    const core::Status status = gmr.Step(inputs.row(r).transpose(), &result);
    if (status != core::Status::kOk) {
      // the inputs were checked above, so what fails is the model's covariances for these frames
      throw core::FileFormatError(args.model, "",
                                  "GMR gives no result for input row " + std::to_string(r + 1) +
                                      " (" + std::string(core::StatusName(status)) + ")");
    }
    support.Check(inputs.row(r).transpose(), r + 1);
    int c = 0;
    if (time) row(c++) = (*time)(r);
    row.segment(c, din) = inputs.row(r).transpose();
    c += din;
    row.segment(c, dout) = result.mean;
    c += dout;
    if (args.variance) row.segment(c, dout) = result.covariance.diagonal();
    core::WriteCsvRow(out.stream(), row);
  }
  out.Finish();
  support.Report();
}

// ------------------------------------------------------------------------------------------------
// plan

struct PlanArgs {
  std::string model;
  FrameArgs frames;
  std::string start;
  double phase = 0.0;
  int steps = 0;
  std::string out;
};

void RunPlan(const PlanArgs& args) {
  const hsmm::TpHsmm m = LoadUsableModel(args.model);
  const std::vector<core::Pose> frames = ResolveFrames(args.frames, m);
  const core::Pose start = ParsePose(args.start, "--start");

  hsmm::AdaptedModel adapted(m);
  CheckAdapted(adapted.Adapt(frames), adapted, args.model);
  Eigen::VectorXd xi(m.dim);
  if (hsmm::AugmentedObservation(m, start.AsVector(), args.phase, xi) != core::Status::kOk) {
    throw core::FileFormatError(args.model, "/dims",
                                "input_dim " + std::to_string(m.input_dim) +
                                    " is neither 7 (pose), 1 (phase) nor 0: cannot plan");
  }
  if (m.input_dim > 0) {
    SupportWarning support(adapted, "--start");
    support.Check(xi.head(m.input_dim), 1);
    support.Report();
  }
  hsmm::Planner planner(adapted, args.steps);
  hsmm::PlanResult plan = planner.MakeResult();
  const core::Status status = planner.Step(xi, &plan);
  if (status == core::Status::kNoSupport) {
    // bad data (exit 65): the start is outside every state of the model for these frames
    throw core::FileFormatError("--start", "",
                                "no state of the model explains the start pose (zero emission "
                                "for every state); is it in the task's workspace?");
  }
  if (status != core::Status::kOk) {
    throw core::InternalError(std::string("planner: ") + std::string(core::StatusName(status)));
  }

  std::vector<std::string> columns = {"t", "state"};
  for (const std::string& n : OutputNames(m)) columns.push_back("mu_" + n);
  for (const std::string& n : OutputNames(m)) columns.push_back("var_" + n);
  CsvOutput out(args.out);
  core::WriteCsvHeader(out.stream(), columns);
  const int dout = m.output_dim();
  Eigen::VectorXd row(2 + 2 * dout);
  for (int k = 0; k < args.steps; ++k) {
    row(0) = k * m.dt;
    row(1) = plan.states(k);
    row.segment(2, dout) = plan.means.row(k).transpose();
    row.segment(2 + dout, dout) = plan.covariances[static_cast<size_t>(k)].diagonal();
    core::WriteCsvRow(out.stream(), row);
  }
  out.Finish();
}

// ------------------------------------------------------------------------------------------------

const CommandRegistrar kModel("model", [](CLI::App& program) {
  CLI::App* cmd = program.add_subcommand("model", "Inspect and query a learned TP-HSMM model file");
  cmd->require_subcommand(1);

  auto inspect_path = std::make_shared<std::string>();
  CLI::App* inspect = cmd->add_subcommand(
      "inspect", "Print dimensions, states (priors, durations, successors) and training metadata");
  inspect->add_option("model", *inspect_path, "Model file (JSON)")->required();
  inspect->callback([inspect_path] { RunInspect(*inspect_path); });

  auto cond = std::make_shared<ConditionArgs>();
  CLI::App* condition = cmd->add_subcommand(
      "condition",
      "GMR (Eq. 4-9): the output's mean (and variance) for given inputs and task frames, as CSV");
  condition->add_option("model", cond->model, "Model file (JSON)")->required();
  AddFrameOptions(condition, &cond->frames);
  condition->add_option("--input", cond->input,
                        "An input, e.g. \"x y z qw qx qy qz\" (repeatable; one CSV row each)");
  condition->add_option("--input-csv", cond->input_csv,
                        "CSV with the model's input columns (e.g. a demo file); t is passed on");
  condition->add_flag("--variance", cond->variance, "Add the covariance diagonal (var_*)");
  condition->add_option("--out", cond->out, "CSV file to write (default: stdout)");
  condition->callback([cond] { RunCondition(*cond); });

  auto plan = std::make_shared<PlanArgs>();
  CLI::App* plan_cmd = cmd->add_subcommand(
      "plan",
      "Autonomous plan (Eq. 10-11): state sequence and stepwise reference from a start pose, CSV");
  plan_cmd->add_option("model", plan->model, "Model file (JSON)")->required();
  AddFrameOptions(plan_cmd, &plan->frames);
  plan_cmd->add_option("--start", plan->start, "Start pose \"x y z qw qx qy qz\"")->required();
  plan_cmd->add_option("--phase", plan->phase, "Start phase s for a phase-input model")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  plan_cmd->add_option("--steps", plan->steps, "Horizon T (steps of dt)")
      ->required()
      ->check(CLI::PositiveNumber);
  plan_cmd->add_option("--out", plan->out, "CSV file to write (default: stdout)");
  plan_cmd->callback([plan] { RunPlan(*plan); });
});

}  // namespace
}  // namespace teleassist::apps
