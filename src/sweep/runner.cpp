// The sweep runner: one child process per trial, atomic rename into place, resume, shards,
// interruption, progress.
#include "teleassist/sweep/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal) { g_stop_signal = signal; }

/// Installs the SIGINT/SIGTERM handlers for the runner's lifetime (without SA_RESTART, so a
/// blocking waitpid returns on the signal), restoring the previous ones on destruction.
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

struct Running {
  const SweepTrial* trial = nullptr;
  fs::path tmp;
  Clock::time_point start;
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

/// Starts `program trial config --out tmp --quiet` with stdout and stderr in tmp/trial.log.
pid_t Launch(const fs::path& program, const fs::path& config, const fs::path& tmp) {
  const std::string program_s = program.string(), config_s = config.string(), tmp_s = tmp.string();
  const std::string log_s = (tmp / "trial.log").string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw core::IoError(tmp_s, std::string("cannot start a worker: ") + std::strerror(errno));
  if (pid == 0) {
    // child: only async-signal-safe calls until exec
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const char* argv[] = {program_s.c_str(), "trial",   config_s.c_str(), "--out",
                          tmp_s.c_str(),     "--quiet", nullptr};
    ::execv(program_s.c_str(), const_cast<char* const*>(argv));
    ::_exit(127);
  }
  return pid;
}

}  // namespace

int CoreCount() {
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

bool TrialComplete(const fs::path& out_dir, const std::string& id) {
  std::error_code ec;
  return fs::is_regular_file(out_dir / id / "metrics.json", ec);
}

RunSummary RunSweep(const Sweep& sweep, const RunOptions& options) {
  const Clock::time_point t0 = Clock::now();
  const fs::path& out = options.out_dir;
  std::error_code ec;
  fs::create_directories(out / "configs", ec);
  if (ec) throw core::IoError(out.string(), "cannot create the sweep folder: " + ec.message());

  // the manifest: absent, or the same sweep (shards share a folder and write the same text)
  const std::string manifest = ManifestJson(sweep);
  const fs::path manifest_file = out / "sweep.json";
  if (fs::exists(manifest_file, ec)) {
    const std::string old = core::ReadFile(manifest_file);
    // the sweep file's own path may differ between machines: compare the trial list
    const nlohmann::json a = nlohmann::json::parse(old, nullptr, false);
    const nlohmann::json b = nlohmann::json::parse(manifest);
    if (a.is_discarded() || !a.contains("trials") || a["trials"] != b["trials"]) {
      throw core::UsageError(out.string() +
                             " holds another sweep (its sweep.json lists other trials); use a new "
                             "--out folder");
    }
  } else {
    core::WriteFileAtomically(manifest_file, manifest);
  }

  RunSummary summary;
  std::deque<const SweepTrial*> pending;
  std::vector<std::string> complete_ids;
  for (const SweepTrial& t : sweep.trials) {
    if (!options.shard.Contains(t.index)) continue;
    ++summary.in_shard;
    const fs::path config = out / "configs" / (t.id + ".yaml");
    if (!fs::exists(config, ec)) core::WriteFileAtomically(config, t.config_yaml);
    if (TrialComplete(out, t.id)) {
      complete_ids.push_back(t.id);
      continue;
    }
    pending.push_back(&t);
  }
  if (!complete_ids.empty() && !options.resume) {
    throw core::UsageError(out.string() + " already holds " + std::to_string(complete_ids.size()) +
                           " complete trial(s) of this sweep (e.g. " + complete_ids.front() +
                           "): --resume to run only the others, or a new --out folder");
  }
  summary.skipped = static_cast<int>(complete_ids.size());

  // leftovers of a killed run of these trials: unfinished folders and stale results without
  // metrics (never read as results, removed before the rerun)
  for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t mark = name.find(".tmp-");
    if (mark == std::string::npos) continue;
    const std::string id = name.substr(0, mark);
    for (const SweepTrial* t : pending) {
      if (t->id == id) RemoveAll(e.path());
    }
  }
  for (const SweepTrial* t : pending) {
    if (fs::exists(out / t->id, ec)) RemoveAll(out / t->id);  // a folder without metrics.json
  }

  const int jobs = options.jobs > 0 ? options.jobs : CoreCount();
  const int total = static_cast<int>(pending.size());
  StopSignals signals;
  std::map<pid_t, Running> running;
  double busy_s = 0.0;  // wall time of the trials finished in this run
  int finished = 0;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto progress = [&](bool final) {
    if (!options.progress) return;
    const int remaining = total - finished;
    double eta = -1.0;
    if (finished > 0) {
      eta = busy_s / finished * remaining / std::min(jobs, std::max(remaining, 1));
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::fprintf(
        stderr, "%ssweep %s: %d/%d done%s, %d failed, %zu running, %s elapsed, ETA %s%s",
        tty ? "\r" : "", sweep.name.c_str(), finished, total,
        summary.skipped ? (" (+" + std::to_string(summary.skipped) + " skipped)").c_str() : "",
        summary.failed, running.size(), Duration(elapsed).c_str(),
        remaining == 0 ? "0s" : Duration(eta).c_str(), tty && !final ? "   " : "\n");
    std::fflush(stderr);
  };

  auto finish = [&](pid_t pid, int status) {
    const auto it = running.find(pid);
    if (it == running.end()) return;
    const Running r = it->second;
    running.erase(it);
    const double wall = std::chrono::duration<double>(Clock::now() - r.start).count();
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const int signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    std::error_code e;
    const bool has_metrics = fs::is_regular_file(r.tmp / "metrics.json", e);
    if (g_stop_signal != 0 && !((code == 0 || code == 70) && has_metrics)) {
      RemoveAll(r.tmp);  // stopped by the interruption: never a result, never a failure
      return;
    }
    // exit 70 with metrics: a diverged simulation, a result (metrics say complete: false)
    if ((code == 0 || code == 70) && has_metrics) {
      nlohmann::ordered_json run;
      run["index"] = r.trial->index;
      run["id"] = r.trial->id;
      run["exit_code"] = code;
      run["wall_time_s"] = wall;
      core::WriteFileAtomically(r.tmp / "run.json", run.dump(2) + "\n");
      fs::rename(r.tmp, out / r.trial->id, e);
      if (e) {
        RemoveAll(r.tmp);
        if (!TrialComplete(out, r.trial->id)) {
          throw core::IoError((out / r.trial->id).string(),
                              "cannot rename the finished trial into place: " + e.message());
        }
      }
      ++summary.ran;
      summary.ran_ids.push_back(r.trial->id);
      busy_s += wall;
      ++finished;
      return;
    }
    // failed: keep its output under failed/, drop the unfinished folder
    fs::create_directories(out / "failed", e);
    const fs::path log = out / "failed" / (r.trial->id + ".log");
    std::string text =
        "trial " + std::to_string(r.trial->index) + " " + r.trial->id + ": " +
        (signal ? "killed by signal " + std::to_string(signal) : "exit " + std::to_string(code)) +
        "\n";
    std::string output;
    try {
      output = core::ReadFile(r.tmp / "trial.log");
    } catch (const core::Error&) {
    }
    core::WriteFileAtomically(log, text + output);
    RemoveAll(r.tmp);
    ++summary.failed;
    summary.failed_ids.push_back(r.trial->id);
    summary.failures.push_back(
        r.trial->id + " (trial " + std::to_string(r.trial->index) +
        "): " + (signal ? "signal " + std::to_string(signal) : "exit " + std::to_string(code)) +
        ": " + LastLine(log));
    busy_s += wall;
    ++finished;
  };

  if (total == 0) progress(false);  // everything was complete already
  while ((!pending.empty() || !running.empty()) && g_stop_signal == 0) {
    while (static_cast<int>(running.size()) < jobs && !pending.empty() && g_stop_signal == 0) {
      const SweepTrial* t = pending.front();
      pending.pop_front();
      const fs::path tmp = out / (t->id + ".tmp-" + std::to_string(::getpid()));
      RemoveAll(tmp);
      fs::create_directories(tmp, ec);
      if (ec) throw core::IoError(tmp.string(), "cannot create folder: " + ec.message());
      const pid_t pid = Launch(options.program, out / "configs" / (t->id + ".yaml"), tmp);
      running[pid] = {t, tmp, Clock::now()};
    }
    progress(false);  // after the workers are refilled: the count running is the real one
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // ECHILD: nothing left
    }
    finish(pid, status);
    if (pending.empty() && running.empty()) progress(false);  // the last one
  }

  if (g_stop_signal != 0) {
    summary.interrupted = true;
    for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
    while (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, 0);
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) break;
      finish(pid, status);  // a trial that finished just before the signal is kept
    }
  }
  if (summary.interrupted) progress(true);
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return summary;
}

}  // namespace teleassist::sweep
