#pragma once
/// @file
/// Persistent sweep workers (docs/ARCHITECTURE.md, section Sweeps). A worker is a child process,
/// `<program> sweep-worker --out <sweep folder>`, that runs one trial after another: the runner
/// writes a request (the trial's config and the folder to write it into) to the worker's fd 3, the
/// worker runs the trial exactly as `teleassist trial <config> --out <folder> --quiet` would (its
/// stdout and stderr in `<folder>/trial.log`) and, when the trial succeeded, answers on its fd 4
/// with one line `0 <cpu s> <rss kB>` (the trial's CPU time and the worker's resident memory after
/// it). A trial that fails in any way ends its worker instead: the error goes to trial.log and the
/// worker exits with the trial's exit code (70 for a divergence, whose outputs are kept marked
/// incomplete), or dies by its signal, so the runner sees exactly what a one-process-per-trial run
/// gave, and starts a fresh worker for the next trial. Between trials a worker keeps only its
/// experiments::TrialCache (compiled scenes, model files, recordings); every trial gets a fresh
/// copy of the model and fresh data.
///
/// A worker exits 0 when its request pipe closes, and dies with the runner (PR_SET_PDEATHSIG).

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>

namespace teleassist::sweep {

/// What a worker answers after a trial that succeeded.
struct WorkerReply {
  double cpu_s = 0.0;  ///< user + system CPU time of the trial in the worker
  long rss_kb = 0;     ///< the worker's resident memory after the trial
};

/// The runner's handle on one worker process.
class WorkerProcess {
 public:
  /// Starts `program sweep-worker --out out_dir`: stdin and stdout /dev/null, stderr the runner's
  /// (until the first trial), requests on its fd 3, replies on its fd 4.
  /// @throws core::IoError when the pipes or the process cannot be created.
  WorkerProcess(const std::filesystem::path& program, const std::filesystem::path& out_dir);
  ~WorkerProcess();
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// The descriptor to poll for replies (readable on a reply and at the worker's end).
  int reply_fd() const { return reply_fd_; }
  int trials() const { return trials_; }

  /// Sends a trial. Returns false when the worker is gone (its pipe is closed).
  bool Send(const std::filesystem::path& config, const std::filesystem::path& out);

  enum class Received { kNothing, kReply, kClosed };
  /// Reads what the worker wrote, without blocking: kReply with `reply` filled when a whole reply
  /// arrived, kClosed when the worker closed its end (it exited or died).
  Received Receive(WorkerReply* reply);

  /// Closes the request pipe: an idle worker then exits 0.
  void Retire();
  /// SIGKILL (a trial past its time-out).
  void Kill();
  /// Waits for the process to end and returns its waitpid status.
  int Wait();

 private:
  pid_t pid_ = -1;
  int request_fd_ = -1, reply_fd_ = -1;
  int trials_ = 0;
  bool waited_ = false;
  std::string buffer_;
};

/// The worker's side (`teleassist sweep-worker`): serves requests from fd 3 until it closes,
/// calling `run_trial(config, out)` for each with stdout and stderr redirected to out/trial.log,
/// and answering on fd 4 after each that returned. An exception from `run_trial` leaves the
/// redirection in place and propagates (the program prints it into trial.log and exits with its
/// code). @throws core::IoError when a request is malformed or trial.log cannot be created.
void ServeTrials(const std::function<void(const std::filesystem::path& config,
                                          const std::filesystem::path& out)>& run_trial);

}  // namespace teleassist::sweep
