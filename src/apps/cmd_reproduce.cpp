// `teleassist reproduce [configs/reproduce.yaml] [--full]`: the paper's Tables I and II in
// simulation, with plots, videos and a README (reproduce/reproduce.hpp).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "teleassist/claims/claims.hpp"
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
  bool check = false;
  std::string claims;
  int jobs = 0;
  std::uint64_t resampling_seed = stats::kDefaultSeed;
};

// the claims' sweeps, then every claim of the plan judged; exit 3 when one fails
void CheckClaims(const claims::ClaimsFile& file, const ReproduceArgs& args,
                 const reproduce::RunOptions& o) {
  const std::string plan = args.full ? "full" : "quick";
  claims::SweepRunOptions sweeps;
  sweeps.program = o.program;
  sweeps.source_dir = o.source_dir;
  sweeps.jobs = o.jobs;
  sweeps.progress = o.progress;
  sweeps.resampling_seed = o.resampling_seed;
  claims::RunClaimSweeps(file, plan, o.out_dir, sweeps);
  const claims::CheckReport report = claims::CheckClaims(file, o.out_dir, plan);
  for (const claims::Verdict& v : report.verdicts) {
    if (v.applies) std::printf("%s\n", claims::VerdictLine(v).c_str());
  }
  claims::WriteClaimsReport(report, o.out_dir);
  std::printf("claims (%s): %d passed, %d failed, %d not of this plan; see %s/claims.md\n",
              plan.c_str(), report.passed, report.failed, report.skipped, args.out.c_str());
  std::fflush(stdout);
  if (report.failed > 0) {
    throw core::Error(core::ExitCode::kClaimFailed,
                      "reproduce --check: " + std::to_string(report.failed) + " of " +
                          std::to_string(report.passed + report.failed) + " claims of " +
                          file.file.string() + " failed");
  }
}

void RunReproduceCommand(const ReproduceArgs& args) {
  const std::filesystem::path config =
      args.config.empty() ? std::filesystem::path(TELEASSIST_SOURCE_DIR) / "configs/reproduce.yaml"
                          : std::filesystem::path(args.config);
  reproduce::ReproduceOptions plan = reproduce::LoadReproduceOptions(config, !args.full);
  // the claims are read before anything runs: a bad claims file fails in a second, not after
  // the trials
  std::optional<claims::ClaimsFile> checks;
  if (args.check || !args.claims.empty()) {
    checks = claims::LoadClaims(args.claims.empty() ? config.parent_path() / "claims.yaml"
                                                    : std::filesystem::path(args.claims));
  }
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
  if (checks) CheckClaims(*checks, args, o);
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
  cmd->add_flag("--check", args->check,
                "then run the sweeps the claims name and judge every claim of docs/RESULTS.md on "
                "its interval (exit 3 when one fails; claims.md)");
  cmd->add_option("--claims", args->claims,
                  "the claims file (implies --check; default: claims.yaml beside the plan)");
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
