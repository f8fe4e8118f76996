#pragma once
/// @file
/// Runs a sweep's trials in parallel, each in a child process of its own (fork + exec of
/// `<program> trial <configs/ID.yaml> --out <ID>.tmp-<pid> --quiet`), so a crash or a kill costs
/// one trial. A trial's folder appears under its ID only when the trial has finished: the child
/// writes into `ID.tmp-<pid>`, the runner adds `run.json` and renames the folder to `ID` (one
/// atomic rename). The output folder (docs/FORMATS.md):
///
///   sweep.json            the manifest: every trial's index, ID and swept values
///   configs/ID.yaml       each trial's resolved config (absolute paths; `teleassist trial` reruns
///   it) ID/                   a finished trial: the trial folder, trial.log (its stdout/stderr),
///   run.json failed/ID.log         a trial that exited with an error: its exit code and output
///
/// Complete means the folder `ID/` holds metrics.json (a diverged simulation, exit 70, is complete:
/// its metrics say `complete: false`). `resume` skips complete trials and reruns the others; any
/// `ID.tmp-*` of this shard's trials (left by a killed run) is removed first. SIGINT and SIGTERM
/// stop the workers (SIGTERM), remove their unfinished folders and return with `interrupted` set.
/// Children die with the runner (PR_SET_PDEATHSIG), so a SIGKILLed sweep leaves only `*.tmp-*`
/// folders, which are never read as results.

#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/sweep/sweep.hpp"

namespace teleassist::sweep {

struct RunOptions {
  std::filesystem::path program;  ///< the `teleassist` executable (the command uses /proc/self/exe)
  std::filesystem::path out_dir;
  int jobs = 0;         ///< parallel workers; <= 0: every core
  bool resume = false;  ///< skip complete trials (otherwise complete ones are refused)
  Shard shard;
  bool progress = true;  ///< progress line with count, failures and ETA on stderr
};

struct RunSummary {
  int in_shard = 0;  ///< trials of this shard
  int skipped = 0;   ///< already complete (resume)
  int ran = 0;       ///< finished and renamed into place in this run
  int failed = 0;    ///< exited with an error (failed/ID.log)
  bool interrupted = false;
  std::vector<std::string> ran_ids, failed_ids;
  std::vector<std::string> failures;  ///< "ID (trial i): exit N: last line of its output"
  double wall_time_s = 0.0;
};

/// True when `out_dir/id/metrics.json` exists.
bool TrialComplete(const std::filesystem::path& out_dir, const std::string& id);

/// Writes the manifest and the configs and runs the shard's trials.
/// @throws core::UsageError when the folder holds another sweep's manifest, or complete trials of
///         this shard without `resume`; core::IoError (74) when the folder cannot be written.
RunSummary RunSweep(const Sweep& sweep, const RunOptions& options);

/// Number of online cores (at least 1).
int CoreCount();

}  // namespace teleassist::sweep
