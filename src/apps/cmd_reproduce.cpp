// `teleassist reproduce [configs/reproduce.yaml] [--full]`: the paper's Tables I and II in
// simulation, with plots, videos and a README (reproduce/reproduce.hpp).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/reproduce/reproduce.hpp"

namespace teleassist::apps {
namespace {

struct ReproduceArgs {
  std::string config;
  std::string out = "results/reproduce";
  bool full = false;
  bool quiet = false;
  bool no_videos = false;
  int jobs = 0;
  std::uint64_t resampling_seed = stats::kDefaultSeed;
};

void RunReproduceCommand(const ReproduceArgs& args) {
  const std::filesystem::path config =
      args.config.empty() ? std::filesystem::path(TELEASSIST_SOURCE_DIR) / "configs/reproduce.yaml"
                          : std::filesystem::path(args.config);
  reproduce::ReproduceOptions plan = reproduce::LoadReproduceOptions(config, !args.full);
  if (args.no_videos) plan.videos = false;
  reproduce::RunOptions o;
  o.out_dir = args.out;
  o.program = std::filesystem::read_symlink("/proc/self/exe");
  o.source_dir = TELEASSIST_SOURCE_DIR;
  o.jobs = args.jobs;
  o.quick = !args.full;
  o.progress = !args.quiet;
  o.resampling_seed = args.resampling_seed;
  const reproduce::Summary s = reproduce::Reproduce(plan, o);
  if (s.interrupted) throw core::Error(core::ExitCode::kInternal, "reproduce: interrupted");
  std::printf(
      "reproduce (%s): %d trials (%d run now, %d complete from before), %d failed, %.0f s; "
      "see %s/README.md\n",
      args.full ? "full" : "quick", s.trials, s.ran, s.trials - s.ran - s.failed, s.failed,
      s.wall_time_s, args.out.c_str());
  if (s.failed > 0) {
    throw core::InternalError("reproduce: " + std::to_string(s.failed) +
                              " trial(s) failed (see the failed/ folders under " + args.out +
                              "/trials); rerun to retry them");
  }
}

const CommandRegistrar kReproduce("reproduce", [](CLI::App& program) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = program.add_subcommand(
      "reproduce",
      "The paper's Tables I and II in simulation: demonstrations, learning, trials, tables, plots, "
      "videos (quick by default, --full for the whole protocol)");
  cmd->add_option("config", args->config, "plan (default: configs/reproduce.yaml)");
  cmd->add_option("--out", args->out, "output folder (default results/reproduce)");
  cmd->add_flag("--full", args->full,
                "the complete protocol (every pair, every repeat, every model)");
  cmd->add_flag("--no-videos", args->no_videos, "skip the videos (they take most of the time)");
  cmd->add_option("-j,--jobs", args->jobs, "parallel trials (default: every core)");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->add_option("--resampling-seed", args->resampling_seed,
                  "seed of the tables' bootstrap resampling (default " +
                      std::to_string(stats::kDefaultSeed) +
                      "): the same seed and trials give byte-identical tables")
      ->check(CLI::Validator(
          [](std::string& text) {
            return !text.empty() && text.size() <= 19 &&
                           text.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "expected a non-negative integer below 10^19, got '" + text + "'";
          },
          "SEED"));
  cmd->callback([args] { RunReproduceCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
