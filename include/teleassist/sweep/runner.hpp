#pragma once
/// @file
/// Runs a sweep's trials in parallel on persistent worker processes (worker.hpp: `<program>
/// sweep-worker`, one per job), each of which runs one trial after another with its compiled
/// scenes and model files cached (experiments::TrialCache), exactly as `<program> trial
/// <configs/ID.yaml> --out <ID>.tmp-<pid> --quiet` would run it. A trial that crashes, fails or
/// diverges ends its worker (its exit code or signal is the trial's, as with one process per
/// trial) and the next trial gets a fresh one; a trial past `timeout_s` is killed (SIGKILL). A
/// trial's folder appears under its ID only when the trial has finished: the worker writes into
/// `ID.tmp-<pid>`, the runner adds `run.json` and renames the folder to `ID` (one atomic rename).
/// The output folder (docs/FORMATS.md):
///
///   sweep.json       the manifest: every trial's index, ID and swept values
///   configs/ID.yaml  each trial's resolved config (absolute paths; `teleassist trial` reruns it)
///   ID/              a finished trial: the trial folder, trial.log (its stdout/stderr), run.json
///   failed/ID.log    a trial that exited with an error: its exit code and output
///
/// Complete means the folder `ID/` passes experiments::OutputsProblem(): its outputs.json (written
/// last by the trial) lists every output with its size and hash, and every listed file is there
/// with that size (and, with `verify`, that hash). A diverged simulation (exit 70) is complete: its
/// metrics say `complete: false`. `resume` skips complete trials and reruns the others, damaged
/// ones included (named on stderr); any `ID.tmp-*` of this shard's trials (left by a killed run) is
/// removed first, and a trial that succeeds removes its failed/ID.log of an earlier run. SIGINT
/// and SIGTERM stop the workers (SIGTERM), remove their unfinished folders and return with
/// `interrupted` set. Workers die with the runner (PR_SET_PDEATHSIG), so a SIGKILLed sweep leaves
/// only `*.tmp-*` folders, which are never read as results.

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
  bool verify = false;  ///< completeness also checks every output's hash (reads every file)
  Shard shard;
  bool progress = true;    ///< progress line with count, failures and ETA on stderr
  double timeout_s = 0.0;  ///< > 0: a trial running longer (wall clock) is killed, a failure
  int trials_per_worker =
      0;  ///< > 0: a worker retires after this many trials (1: one process each)
};

struct RunSummary {
  int in_shard = 0;  ///< trials of this shard
  int skipped = 0;   ///< already complete (resume)
  int ran = 0;       ///< finished and renamed into place in this run
  int failed = 0;    ///< exited with an error (failed/ID.log)
  bool interrupted = false;
  std::vector<std::string> ran_ids, failed_ids;
  std::vector<int> failed_codes;      ///< each failure's exit code; -1: a signal or the time-out
  std::vector<std::string> failures;  ///< "ID (trial i): exit N: last line of its output"
  std::vector<std::string> damaged;   ///< "ID (trial i): problem": folders found incomplete, rerun
  double wall_time_s = 0.0;
};

/// True when `out_dir/id` is a complete trial folder (experiments::OutputsProblem is empty).
bool TrialComplete(const std::filesystem::path& out_dir, const std::string& id,
                   bool check_hashes = false);

/// The exit code of a sweep whose trials failed: their common exit code when every failure had
/// the same one of 65 (bad data), 66 (missing input) or 74 (I/O, e.g. a full disk); otherwise 70.
/// 0 without failures.
int FailureExitCode(const RunSummary& summary);

/// Writes the manifest and the configs and runs the shard's trials.
/// @throws core::UsageError when the folder holds another sweep's manifest, or complete trials of
///         this shard without `resume`; core::IoError (74) when the folder cannot be written.
RunSummary RunSweep(const Sweep& sweep, const RunOptions& options);

/// Number of online cores (at least 1).
int CoreCount();

}  // namespace teleassist::sweep
