// `teleassist sweep <sweep.yaml>`: a grid (and seeded random samples) of trial configs, run on
// persistent worker processes with resume, shards, a progress line and a manifest; and
// `teleassist sweep-worker`, the worker (hidden: the runner starts it, worker.hpp).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial_cache.hpp"
#include "teleassist/sweep/runner.hpp"
#include "teleassist/sweep/sweep.hpp"
#include "teleassist/sweep/worker.hpp"
#include "trial_command.hpp"

namespace teleassist::apps {
namespace {

struct SweepArgs {
  std::string file;
  std::string out;
  int jobs = 0;
  bool resume = false;
  std::string shard = "1/1";
  bool dry_run = false;
  bool quiet = false;
  std::uint64_t max_trials = 0;  ///< 0: the sweep file's max_trials, else the default
  bool verify = false;
  bool process_per_trial = false;
  double timeout_s = 0.0;
};

/// This program's own executable: the workers run its `trial` command.
std::filesystem::path SelfExe() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw core::InternalError("cannot find the program's own executable: " + ec.message());
  return self;
}

void RunSweepCommand(const SweepArgs& args) {
  const sweep::Shard shard = sweep::ParseShard(args.shard);
  if (args.jobs < 0) throw core::UsageError("sweep: -j must be >= 1");
  if (!(args.timeout_s >= 0)) throw core::UsageError("sweep: --timeout must be >= 0 s");
  if (args.dry_run) {
    // streamed: one trial in memory at a time, whatever the sweep's size
    const sweep::SweepPlan plan =
        sweep::SweepPlan::Load(args.file, TELEASSIST_SOURCE_DIR, {}, args.max_trials);
    long in_shard = 0;
    sweep::ExpandSweep(
        plan,
        [&](const sweep::SweepTrial& t) {
          if (!shard.Contains(t.index)) return;
          ++in_shard;
          std::printf("%4d %s", t.index, t.id.c_str());
          for (const sweep::KeyValue& kv : t.varied) {
            std::printf("  %s=%s", kv.key.c_str(), kv.value.c_str());
          }
          std::printf("\n");
        },
        !args.quiet);
    std::printf("sweep %s: %llu trials, %ld in shard %d/%d (dry run: nothing written)\n",
                plan.name().c_str(), static_cast<unsigned long long>(plan.size()), in_shard,
                shard.index, shard.count);
    return;
  }
  const sweep::Sweep s =
      sweep::LoadSweep(args.file, TELEASSIST_SOURCE_DIR, {}, args.max_trials, !args.quiet);
  const std::filesystem::path out = args.out.empty() ? "results/sweeps/" + s.name : args.out;
  sweep::RunOptions run;
  run.program = SelfExe();
  run.out_dir = out;
  run.jobs = args.jobs;
  run.resume = args.resume;
  run.verify = args.verify;
  run.shard = shard;
  run.progress = !args.quiet;
  run.timeout_s = args.timeout_s;
  run.trials_per_worker = args.process_per_trial ? 1 : 0;
  const sweep::RunSummary r = sweep::RunSweep(s, run);
  std::printf(
      "sweep %s: %d trials in shard %d/%d: %d ran, %d skipped (complete), %d failed, "
      "%.1f s; results in %s\n",
      s.name.c_str(), r.in_shard, shard.index, shard.count, r.ran, r.skipped, r.failed,
      r.wall_time_s, out.c_str());
  if (r.interrupted) {
    throw core::Error(static_cast<core::ExitCode>(130),
                      "sweep interrupted: " + std::to_string(r.skipped + r.ran) + " of " +
                          std::to_string(r.in_shard) +
                          " trials complete, no unfinished one kept; --resume continues");
  }
  if (r.failed > 0) {
    std::string list;
    for (const std::string& f : r.failures) list += "\n  " + f;
    // 74 when every trial failed on I/O (a full disk), 65/66 alike; otherwise 70
    throw core::Error(static_cast<core::ExitCode>(sweep::FailureExitCode(r)),
                      std::to_string(r.failed) + " trial(s) failed (their output in " +
                          (out / "failed").string() + "):" + list);
  }
}

const CommandRegistrar kSweep("sweep", [](CLI::App& program) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = program.add_subcommand(
      "sweep", "Run a grid / random sweep of trial configs in parallel (resume, shards, manifest)");
  cmd->add_option("sweep", args->file, "sweep file (YAML; docs/FORMATS.md)")->required();
  cmd->add_option("--out", args->out, "output folder (default results/sweeps/<name>)");
  cmd->add_option("-j,--jobs", args->jobs, "parallel workers (default: every core)");
  cmd->add_flag("--resume", args->resume, "skip complete trials, rerun the others");
  cmd->add_option("--shard", args->shard,
                  "run slice I of N (1-based): the trials whose index mod N is I-1");
  cmd->add_flag("--dry-run", args->dry_run, "list the trials' IDs and swept values, run nothing");
  cmd->add_flag("--quiet", args->quiet, "no progress line on stderr");
  cmd->add_option("--max-trials", args->max_trials,
                  "refuse a sweep of more trials (default: the sweep file's max_trials, else " +
                      std::to_string(sweep::kDefaultMaxTrials) + ")")
      ->check(CLI::Range(std::uint64_t{1}, sweep::kMaxTrialsCeiling));
  cmd->add_flag("--verify", args->verify,
                "with --resume: check every finished trial's outputs against the hashes in its "
                "outputs.json (reads every file; sizes are always checked)");
  cmd->add_option("--timeout", args->timeout_s,
                  "kill a trial running longer than this (wall-clock seconds; a failure)");
  cmd->add_flag("--process-per-trial", args->process_per_trial,
                "a fresh worker process for every trial (no compiled scene or model reused)");
  cmd->callback([args] { RunSweepCommand(*args); });
});

// the worker: trials from the runner, one after another, with one cache
const CommandRegistrar kSweepWorker("sweep-worker", [](CLI::App& program) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd =
      program.add_subcommand("sweep-worker", "a sweep's trial worker (started by sweep)");
  cmd->group("");  // hidden from --help
  cmd->add_option("--out", *out, "the sweep folder it works for (shown by ps)");
  cmd->callback([out] {  // `out` lives as long as the option that writes it
    experiments::TrialCache cache;
    sweep::ServeTrials(
        [&cache](const std::filesystem::path& config, const std::filesystem::path& trial_out) {
          // what `teleassist trial <config> --out <trial_out> --quiet` runs, with the cache
          const experiments::TrialOptions options =
              TrialOptionsFor(config.string(), {}, "", false, true);
          const experiments::TrialResult r = experiments::RunTrial(options, trial_out, cache);
          PrintTrialSummary(options, r, trial_out.string());
        });
  });
});

}  // namespace
}  // namespace teleassist::apps
