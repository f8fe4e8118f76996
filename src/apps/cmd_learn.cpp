// `teleassist learn`: learns a TP-HSMM from demonstrations (a folder of demo_<N>.csv + frames.csv,
// or a list of files with --frames) and writes the model file. Progress (the log-likelihood of
// every EM iteration) goes to stderr, the summary to stdout.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::apps {
namespace {

namespace fs = std::filesystem;

struct LearnArgs {
  std::vector<std::string> demos;
  std::string frames;
  int states = 0;
  // k-bins by default: on the valve data k-means (the paper's choice) leaves a state that no
  // demonstration visits and ends with a lower log-likelihood (docs/FORMATS.md, learning)
  std::string init = "kbins";
  unsigned seed = 0;
  int max_iter = 100;
  double tol = 1e-6;
  double reg = 1e-4;
  double reg_relative = 0.0;
  std::string s_max = "auto";
  bool phase = false;
  bool quiet = false;
  std::string out;
  std::vector<std::string> frame_names, use_frames;
};

/// The 0-based indices of `use` among `names` (--use-frames among --frame-names).
std::vector<int> FrameIndices(const std::vector<std::string>& names,
                              const std::vector<std::string>& use) {
  if (!use.empty() && names.empty()) {
    throw core::UsageError("--use-frames needs --frame-names (the names of the data's frames)");
  }
  std::vector<int> indices;
  for (const std::string& u : use) {
    const auto it = std::find(names.begin(), names.end(), u);
    if (it == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw core::UsageError("--use-frames: '" + u + "' is not one of --frame-names (" + known +
                             ")");
    }
    indices.push_back(static_cast<int>(it - names.begin()));
  }
  return indices;
}

/// A number for a human summary: 6 significant digits (the file keeps every digit).
std::string Short(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

/// "auto" → 0 (derived from the data), else a positive integer.
int ParseSmax(const std::string& text) {
  if (text == "auto") return 0;
  int value = 0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || value < 1) {
    throw core::UsageError("--s-max: expected a positive number of steps or 'auto', got '" + text +
                           "'");
  }
  return value;
}

/// Loads the demonstrations and lists the files read (for the model's provenance).
std::vector<hsmm::Demonstration> LoadDemos(const LearnArgs& args,
                                           std::vector<std::string>* data_files) {
  std::error_code ec;
  for (const std::string& d : args.demos) {
    if (!fs::exists(d, ec)) throw core::MissingInputError(d, "no such file or folder");
  }
  const bool folder = args.demos.size() == 1 && fs::is_directory(args.demos[0], ec);
  std::vector<fs::path> files;
  if (folder) {
    files = hsmm::DemoFilesInFolder(args.demos[0]);
  } else {
    for (const std::string& d : args.demos) {
      if (fs::is_directory(d, ec)) {
        throw core::UsageError("--demos: '" + d +
                               "' is a folder; give one folder, or a list of demo files");
      }
      files.emplace_back(d);
    }
    if (args.frames.empty()) {
      throw core::UsageError(
          "--frames is required when --demos lists files (a folder uses its own frames.csv)");
    }
  }
  const fs::path frames =
      args.frames.empty() ? fs::path(args.demos[0]) / "frames.csv" : fs::path(args.frames);
  for (const fs::path& f : files) data_files->push_back(f.string());
  data_files->push_back(frames.string());
  // a folder with its own frames.csv must match it exactly; an explicit frames file may hold more
  if (folder && args.frames.empty()) return hsmm::LoadDemonstrationFolder(args.demos[0]);
  return hsmm::LoadDemonstrations(files, frames);
}

void RunLearn(const LearnArgs& args) {
  hsmm::LearnOptions options;
  options.num_states = args.states;
  options.init = args.init == "kbins" ? hsmm::InitMethod::kKBins : hsmm::InitMethod::kKMeans;
  options.seed = args.seed;
  options.max_iterations = args.max_iter;
  options.tolerance = args.tol;
  options.reg_absolute = args.reg;
  options.reg_relative = args.reg_relative;
  options.s_max = ParseSmax(args.s_max);
  options.phase_input = args.phase;

  std::vector<hsmm::Demonstration> demos = LoadDemos(args, &options.data_files);
  if (!args.frame_names.empty() && args.frame_names.size() != demos.front().frames.size()) {
    throw core::UsageError("--frame-names: " + std::to_string(args.frame_names.size()) +
                           " names for the data's " + std::to_string(demos.front().frames.size()) +
                           " task frames");
  }
  options.frame_names = args.frame_names;
  if (!args.use_frames.empty()) {
    const std::vector<int> keep = FrameIndices(args.frame_names, args.use_frames);
    demos = hsmm::SelectFrames(demos, keep);
    options.frame_names = args.use_frames;
  }
  long samples = 0;
  for (const hsmm::Demonstration& d : demos) samples += d.size();
  if (!args.quiet) {
    std::fprintf(stderr, "learning K = %d states from %zu demonstrations (%ld samples)\n",
                 args.states, demos.size(), samples);
    options.progress = [](int iteration, double log_likelihood) {
      std::fprintf(stderr, "EM iteration %d: log-likelihood %s\n", iteration,
                   core::FormatNumber(log_likelihood).c_str());
    };
  }

  hsmm::LearnReport report;
  hsmm::TpHsmm model;
  try {
    model = hsmm::LearnTpHsmm(demos, options, &report);
  } catch (const std::invalid_argument& e) {
    // the options were checked above, so what is left is the data (e.g. fewer samples than K)
    throw core::Error(core::ExitCode::kDataError,
                      std::string("cannot learn from these demonstrations: ") + e.what());
  }
  if (report.stop == hsmm::EmStop::kLikelihoodDecreased) {
    std::fprintf(stderr,
                 "warning: EM log-likelihood decreased by %s at iteration %d (beyond round-off); "
                 "the model of the last M-step is saved, but learning did not converge\n",
                 core::FormatNumber(report.likelihood_decrease).c_str(), report.iterations);
  }
  hsmm::SaveModel(args.out, model);

  std::printf("learned TP-HSMM: K = %d states, P = %d frames, D = %d (input %d, output %d)\n",
              model.num_states, model.num_frames, model.dim, model.input_dim, model.output_dim());
  std::printf("data: %zu demonstrations, %ld samples, dt = %s s\n", demos.size(), samples,
              Short(model.dt).c_str());
  std::printf("EM: %d iterations, %s, final log-likelihood %s\n", report.iterations,
              report.stop == hsmm::EmStop::kConverged ? "converged"
              : report.stop == hsmm::EmStop::kLikelihoodDecreased
                  ? "STOPPED: log-likelihood decreased"
                  : "stopped at --max-iter",
              core::FormatNumber(model.training.log_likelihood).c_str());
  std::printf("s_max = %d steps (%s s)\n", model.s_max, Short(model.s_max * model.dt).c_str());
  if (!report.states_without_segments.empty()) {
    std::string list;
    for (int i : report.states_without_segments)
      list += (list.empty() ? "" : ", ") + std::to_string(i);
    std::printf("warning: no Viterbi segment for state(s) %s (default durations used)\n",
                list.c_str());
  }
  std::printf("parameters: N_p = %ld\n", model.ParameterCount());
  std::printf("wrote %s\n", args.out.c_str());
}

const CommandRegistrar kLearn("learn", [](CLI::App& program) {
  auto args = std::make_shared<LearnArgs>();
  CLI::App* cmd = program.add_subcommand(
      "learn", "Learn a TP-HSMM from demonstrations and write the model file (docs/FORMATS.md)");
  cmd->add_option("--demos", args->demos,
                  "A folder of demo_<N>.csv files with its frames.csv, or a list of demo files")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--frames", args->frames,
                  "Frames file (demo,frame,x,y,z,qw,qx,qy,qz); default: frames.csv of the folder");
  cmd->add_option("--states", args->states, "Number of states K")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--init", args->init,
                  "Initialisation: kbins (time-based, default) or kmeans (seeded k-means++)")
      ->check(CLI::IsMember({"kmeans", "kbins"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of k-means++")->capture_default_str();
  cmd->add_option("--max-iter", args->max_iter, "EM iterations at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--tol", args->tol, "Stop when the log-likelihood rises by less than tol·|LL|")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--reg", args->reg, "Absolute covariance regularisation λ (λI, > 0)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--reg-relative", args->reg_relative,
                  "Plus this factor times each dimension's data variance")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--s-max", args->s_max, "Longest duration in steps, or auto (from the data)")
      ->capture_default_str();
  cmd->add_flag(
      "--phase", args->phase,
      "Use a logistic phase variable as the input (virtual fixtures) instead of the pose");
  cmd->add_option("--frame-names", args->frame_names,
                  "Names of the data's task frames in order (e.g. handle_initial,handle,open): "
                  "the engine adapts each to the task frame of that name")
      ->delimiter(',');
  cmd->add_option("--use-frames", args->use_frames,
                  "Learn on these of the named frames only (e.g. handle_initial,open)")
      ->delimiter(',');
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--out", args->out, "Model file to write (JSON)")->required();
  cmd->callback([args] { RunLearn(*args); });
});

}  // namespace
}  // namespace teleassist::apps
