// The sweep runner: persistent worker processes (worker.hpp), each trial written under a
// temporary name and renamed into place, resume with verified completeness, shards, time-outs,
// interruption, progress.
#include "teleassist/sweep/runner.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/sweep/worker.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal) { g_stop_signal = signal; }

/// Installs the SIGINT/SIGTERM handlers for the runner's lifetime (without SA_RESTART, so a
/// blocking poll returns on the signal), restoring the previous ones on destruction.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string Duration(double s) {
  if (s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buffer[32];
  if (t >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else if (t >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lds", t);
  }
  return buffer;
}

/// The last non-empty line of a file (a failed trial's error message).
std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

void RemoveAll(const fs::path& p) {
  std::error_code ignored;
  fs::remove_all(p, ignored);
}

/// One worker and the trial it runs (none while idle).
struct Slot {
  std::unique_ptr<WorkerProcess> worker;
  const SweepTrial* trial = nullptr;
  fs::path tmp;
  Clock::time_point start;
};

/// How a trial ended: the worker's reply, or its exit status.
struct Outcome {
  bool replied = false;
  WorkerReply reply;
  int status = 0;          ///< waitpid status when !replied
  bool timed_out = false;  ///< killed at the time-out
};

class Run {
 public:
  Run(const Sweep& sweep, const RunOptions& options)
      : sweep_(sweep), o_(options), out_(options.out_dir), t0_(Clock::now()) {}

  RunSummary Go();

 private:
  void Prepare();
  void Fill();
  void Wait();
  void Collect(Slot* slot, Outcome outcome);
  void Keep(const Slot& slot, const Outcome& outcome, double wall);
  void Fail(const Slot& slot, const Outcome& outcome, double wall);
  void Stop();
  void Progress(bool final);
  bool Busy() const {
    return std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.trial; });
  }
  int Running() const {
    return static_cast<int>(
        std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.trial; }));
  }

  const Sweep& sweep_;
  const RunOptions& o_;
  const fs::path out_;
  const Clock::time_point t0_;
  RunSummary summary_;
  std::deque<const SweepTrial*> pending_;
  std::vector<Slot> slots_;
  int total_ = 0, finished_ = 0, jobs_ = 1;
  double busy_s_ = 0.0;  // wall time of the trials finished in this run
  bool tty_ = false;
};

// the folder, its manifest (absent, or the same sweep: shards share a folder and write the same
// text), the configs, which trials are complete, and the leftovers of a killed run
void Run::Prepare() {
  std::error_code ec;
  fs::create_directories(out_ / "configs", ec);
  if (ec) throw core::IoError(out_.string(), "cannot create the sweep folder: " + ec.message());
  const std::string manifest = ManifestJson(sweep_);
  const fs::path manifest_file = out_ / "sweep.json";
  if (fs::exists(manifest_file, ec)) {
    // the sweep file's own path may differ between machines: compare the trial list
    const nlohmann::json a = nlohmann::json::parse(core::ReadFile(manifest_file), nullptr, false);
    const nlohmann::json b = nlohmann::json::parse(manifest);
    if (a.is_discarded() || !a.contains("trials") || a["trials"] != b["trials"]) {
      throw core::UsageError(out_.string() +
                             " holds another sweep (its sweep.json lists other trials); use a new "
                             "--out folder");
    }
  } else {
    core::WriteFileAtomically(manifest_file, manifest);
  }
  std::vector<std::string> complete_ids;
  for (const SweepTrial& t : sweep_.trials) {
    if (!o_.shard.Contains(t.index)) continue;
    ++summary_.in_shard;
    const fs::path config = out_ / "configs" / (t.id + ".yaml");
    if (!fs::exists(config, ec)) core::WriteFileAtomically(config, t.config_yaml);
    const std::string problem =
        fs::exists(out_ / t.id, ec) ? experiments::OutputsProblem(out_ / t.id, o_.verify) : "-";
    if (problem.empty()) {
      complete_ids.push_back(t.id);
      continue;
    }
    if (problem != "-")
      summary_.damaged.push_back(t.id + " (trial " + std::to_string(t.index) + "): " + problem);
    pending_.push_back(&t);
  }
  if (!complete_ids.empty() && !o_.resume) {
    throw core::UsageError(out_.string() + " already holds " + std::to_string(complete_ids.size()) +
                           " complete trial(s) of this sweep (e.g. " + complete_ids.front() +
                           "): --resume to run only the others, or a new --out folder");
  }
  summary_.skipped = static_cast<int>(complete_ids.size());
  // unfinished folders of these trials and damaged results: never read, removed before the rerun
  for (const fs::directory_entry& e : fs::directory_iterator(out_, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t mark = name.find(".tmp-");
    if (mark == std::string::npos) continue;
    const std::string id = name.substr(0, mark);
    for (const SweepTrial* t : pending_) {
      if (t->id == id) RemoveAll(e.path());
    }
  }
  for (const SweepTrial* t : pending_) {
    if (fs::exists(out_ / t->id, ec)) RemoveAll(out_ / t->id);
  }
}

void Run::Progress(bool final) {
  if (!o_.progress) return;
  const int remaining = total_ - finished_;
  double eta = -1.0;
  if (finished_ > 0)
    eta = busy_s_ / finished_ * remaining / std::min(jobs_, std::max(remaining, 1));
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
  std::fprintf(
      stderr, "%ssweep %s: %d/%d done%s, %d failed, %d running, %s elapsed, ETA %s%s",
      tty_ ? "\r" : "", sweep_.name.c_str(), finished_, total_,
      summary_.skipped ? (" (+" + std::to_string(summary_.skipped) + " skipped)").c_str() : "",
      summary_.failed, Running(), Duration(elapsed).c_str(),
      remaining == 0 ? "0s" : Duration(eta).c_str(), tty_ && !final ? "   " : "\n");
  std::fflush(stderr);
}

// every idle slot gets the next pending trial, on a fresh worker when it has none
void Run::Fill() {
  for (Slot& slot : slots_) {
    if (slot.trial != nullptr || pending_.empty() || g_stop_signal != 0) continue;
    const SweepTrial* t = pending_.front();
    pending_.pop_front();
    slot.tmp = out_ / (t->id + ".tmp-" + std::to_string(::getpid()));
    RemoveAll(slot.tmp);
    std::error_code ec;
    fs::create_directories(slot.tmp, ec);
    if (ec) throw core::IoError(slot.tmp.string(), "cannot create folder: " + ec.message());
    const fs::path config = out_ / "configs" / (t->id + ".yaml");
    for (int attempt = 0;; ++attempt) {
      if (!slot.worker) slot.worker = std::make_unique<WorkerProcess>(o_.program, out_);
      if (slot.worker->Send(config, slot.tmp)) break;
      slot.worker.reset();  // it died while idle: a fresh one
      if (attempt == 2)
        throw core::InternalError("cannot start a sweep worker (" + o_.program.string() + ")");
    }
    slot.trial = t;
    slot.start = Clock::now();
  }
}

// waits for a reply, a worker's end, a time-out or a signal
void Run::Wait() {
  std::vector<pollfd> fds;
  std::vector<Slot*> of;
  int timeout_ms = -1;
  const Clock::time_point now = Clock::now();
  for (Slot& slot : slots_) {
    if (!slot.worker) continue;
    fds.push_back({slot.worker->reply_fd(), POLLIN, 0});
    of.push_back(&slot);
    if (slot.trial != nullptr && o_.timeout_s > 0) {
      const double left = o_.timeout_s - std::chrono::duration<double>(now - slot.start).count();
      const int ms = static_cast<int>(std::max(0.0, left) * 1e3) + 1;
      timeout_ms = timeout_ms < 0 ? ms : std::min(timeout_ms, ms);
    }
  }
  const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return;
    throw core::InternalError(std::string("sweep: poll: ") + std::strerror(errno));
  }
  for (std::size_t i = 0; i < fds.size(); ++i) {
    Slot* slot = of[i];
    if (fds[i].revents != 0) {
      Outcome outcome;
      const WorkerProcess::Received r = slot->worker->Receive(&outcome.reply);
      if (r == WorkerProcess::Received::kNothing) continue;
      outcome.replied = r == WorkerProcess::Received::kReply;
      if (!outcome.replied) outcome.status = slot->worker->Wait();
      Collect(slot, outcome);
    } else if (slot->trial != nullptr && o_.timeout_s > 0 &&
               std::chrono::duration<double>(Clock::now() - slot->start).count() >= o_.timeout_s) {
      slot->worker->Kill();
      Outcome outcome;
      outcome.status = slot->worker->Wait();
      outcome.timed_out = true;
      Collect(slot, outcome);
    }
  }
}

// a trial's end: kept as a result or as a failure; a worker that ended is dropped (replaced by
// the next Fill), one that ran its share of trials retired
void Run::Collect(Slot* slot, Outcome outcome) {
  if (!outcome.replied) slot->worker.reset();
  if (slot->trial == nullptr) return;  // an idle worker that ended
  const double wall = std::chrono::duration<double>(Clock::now() - slot->start).count();
  const int code = outcome.replied             ? 0
                   : WIFEXITED(outcome.status) ? WEXITSTATUS(outcome.status)
                                               : -1;
  std::error_code e;
  const bool has_metrics = fs::is_regular_file(slot->tmp / "metrics.json", e);
  const bool result = (code == 0 || code == 70) && has_metrics && !outcome.timed_out;
  if (g_stop_signal != 0 && !result) {
    RemoveAll(slot->tmp);  // stopped by the interruption: never a result, never a failure
  } else if (result) {
    Keep(*slot, outcome, wall);
  } else {
    Fail(*slot, outcome, wall);
  }
  slot->trial = nullptr;
  if (slot->worker && o_.trials_per_worker > 0 && slot->worker->trials() >= o_.trials_per_worker) {
    slot->worker->Retire();
    slot->worker->Wait();
    slot->worker.reset();
  }
}

// a result (exit 70 with metrics: a diverged simulation, its metrics say complete: false):
// run.json, the rename into place, and a failure log of an earlier run of it removed
void Run::Keep(const Slot& slot, const Outcome& outcome, double wall) {
  const SweepTrial& t = *slot.trial;
  nlohmann::ordered_json run;
  run["index"] = t.index;
  run["id"] = t.id;
  run["exit_code"] = outcome.replied ? 0 : WEXITSTATUS(outcome.status);
  run["wall_time_s"] = wall;
  if (outcome.replied) {
    run["cpu_time_s"] = outcome.reply.cpu_s;
    run["worker_pid"] = slot.worker->pid();
    run["worker_trial"] = slot.worker->trials();
    run["worker_rss_kb"] = outcome.reply.rss_kb;
  }
  core::WriteFileAtomically(slot.tmp / "run.json", run.dump(2) + "\n");
  std::error_code e;
  fs::rename(slot.tmp, out_ / t.id, e);
  if (e) {
    RemoveAll(slot.tmp);
    if (!experiments::OutputsProblem(out_ / t.id, false).empty()) {
      throw core::IoError((out_ / t.id).string(),
                          "cannot rename the finished trial into place: " + e.message());
    }
  }
  fs::remove(out_ / "failed" / (t.id + ".log"), e);  // stale: this trial has a result now
  ++summary_.ran;
  summary_.ran_ids.push_back(t.id);
  busy_s_ += wall;
  ++finished_;
}

// a failure: its exit code and output kept under failed/, the unfinished folder removed
void Run::Fail(const Slot& slot, const Outcome& outcome, double wall) {
  const SweepTrial& t = *slot.trial;
  const int signal = WIFSIGNALED(outcome.status) ? WTERMSIG(outcome.status) : 0;
  const int code = outcome.replied             ? 0
                   : WIFEXITED(outcome.status) ? WEXITSTATUS(outcome.status)
                                               : -1;
  std::string how =
      signal ? "killed by signal " + std::to_string(signal) : "exit " + std::to_string(code);
  if (outcome.timed_out)
    how = "timed out after " + core::FormatNumber(o_.timeout_s) + " s (killed)";
  std::error_code e;
  fs::create_directories(out_ / "failed", e);
  const fs::path log = out_ / "failed" / (t.id + ".log");
  std::string output;
  try {
    output = core::ReadFile(slot.tmp / "trial.log");
  } catch (const core::Error&) {
  }
  core::WriteFileAtomically(
      log, "trial " + std::to_string(t.index) + " " + t.id + ": " + how + "\n" + output);
  RemoveAll(slot.tmp);
  ++summary_.failed;
  summary_.failed_ids.push_back(t.id);
  summary_.failed_codes.push_back(outcome.timed_out || signal ? -1 : code);
  std::string brief = outcome.timed_out ? "timed out"
                      : signal          ? "signal " + std::to_string(signal)
                                        : "exit " + std::to_string(code);
  summary_.failures.push_back(t.id + " (trial " + std::to_string(t.index) + "): " + brief + ": " +
                              LastLine(log));
  busy_s_ += wall;
  ++finished_;
}

// the interruption: running trials get SIGTERM, idle workers their pipe closed; a trial that
// finished just before the signal is kept
void Run::Stop() {
  summary_.interrupted = true;
  for (Slot& slot : slots_) {
    if (!slot.worker) continue;
    if (slot.trial != nullptr) {
      ::kill(slot.worker->pid(), SIGTERM);
    } else {
      slot.worker->Retire();
    }
  }
  for (Slot& slot : slots_) {
    if (!slot.worker) continue;
    Outcome outcome;
    for (;;) {
      pollfd fd{slot.worker->reply_fd(), POLLIN, 0};
      ::poll(&fd, 1, -1);
      const WorkerProcess::Received r = slot.worker->Receive(&outcome.reply);
      if (r == WorkerProcess::Received::kReply) outcome.replied = true;
      if (r == WorkerProcess::Received::kClosed) break;
    }
    const int status = slot.worker->Wait();
    if (!outcome.replied) outcome.status = status;
    Collect(&slot, outcome);
    slot.worker.reset();
  }
}

RunSummary Run::Go() {
  Prepare();
  jobs_ = o_.jobs > 0 ? o_.jobs : CoreCount();
  total_ = static_cast<int>(pending_.size());
  slots_.resize(static_cast<std::size_t>(std::min(jobs_, std::max(total_, 1))));
  tty_ = ::isatty(STDERR_FILENO) != 0;
  for (const std::string& d : summary_.damaged) {
    if (o_.progress)
      std::fprintf(stderr, "sweep %s: rerunning %s\n", sweep_.name.c_str(), d.c_str());
  }
  StopSignals signals;
  if (total_ == 0) Progress(false);  // everything was complete already
  while ((!pending_.empty() || Busy()) && g_stop_signal == 0) {
    Fill();
    Progress(false);  // after the workers are refilled: the count running is the real one
    Wait();
    if (pending_.empty() && !Busy()) Progress(false);  // the last one
  }
  if (g_stop_signal != 0) Stop();
  for (Slot& slot : slots_) {
    if (!slot.worker) continue;
    slot.worker->Retire();
    slot.worker->Wait();
    slot.worker.reset();
  }
  if (summary_.interrupted) Progress(true);
  summary_.wall_time_s = std::chrono::duration<double>(Clock::now() - t0_).count();
  return summary_;
}

}  // namespace

int CoreCount() {
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

bool TrialComplete(const fs::path& out_dir, const std::string& id, bool check_hashes) {
  std::error_code ec;
  return fs::is_directory(out_dir / id, ec) &&
         experiments::OutputsProblem(out_dir / id, check_hashes).empty();
}

int FailureExitCode(const RunSummary& summary) {
  if (summary.failed_codes.empty()) return 0;
  const int first = summary.failed_codes.front();
  const bool same = std::all_of(summary.failed_codes.begin(), summary.failed_codes.end(),
                                [first](int c) { return c == first; });
  return same && (first == 65 || first == 66 || first == 74) ? first : 70;
}

RunSummary RunSweep(const Sweep& sweep, const RunOptions& options) {
  Run run(sweep, options);
  return run.Go();
}

}  // namespace teleassist::sweep
