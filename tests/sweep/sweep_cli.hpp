#pragma once
// What the command-line tests of sweeps share: running the built program (TELEASSIST_PROGRAM),
// in the foreground or in the background, and looking at a sweep folder.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "testing.hpp"

namespace teleassist {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using RunResult = testing::ShellResult;
using testing::RunShell;
using testing::ShellQuote;

inline std::string Command(const std::vector<std::string>& args) {
  std::string command = ShellQuote(TELEASSIST_PROGRAM);
  for (const std::string& a : args) command.append(" ").append(ShellQuote(a));
  return command;
}

inline RunResult RunCli(const std::vector<std::string>& args) { return RunShell(Command(args)); }

inline bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

inline fs::path Data() { return teleassist::testing::SourceDir() / "tests/sweep/data"; }

/// Starts the program in the background (stdout/stderr to files in `dir`).
inline pid_t Spawn(const std::vector<std::string>& args, const fs::path& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string line = "exec " + Command(args) + " >" +
                             ShellQuote((dir / "bg.out").string()) + " 2>" +
                             ShellQuote((dir / "bg.err").string());
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

inline int WaitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Folders of `out` named by a trial ID (complete or not) and the `*.tmp-*` ones.
struct Folders {
  std::vector<std::string> results, tmp;
};
inline Folders Scan(const fs::path& out) {
  Folders f;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    if (name == "configs" || name == "failed" || name == "plots") continue;
    (name.find(".tmp-") != std::string::npos ? f.tmp : f.results).push_back(name);
  }
  return f;
}

inline int CountComplete(const fs::path& out) {
  int n = 0;
  for (const std::string& id : Scan(out).results) {
    std::error_code ec;
    n += fs::is_regular_file(out / id / "metrics.json", ec) ? 1 : 0;
  }
  return n;
}

/// Waits until `predicate` holds (at most `limit`).
template <typename Predicate>
inline bool WaitFor(Predicate predicate, std::chrono::seconds limit = 120s) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (predicate()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

inline ino_t Inode(const fs::path& p) {
  struct stat s {};
  ::stat(p.c_str(), &s);
  return s.st_ino;
}

/// The processes running `sweep-worker --out <out>` (the sweep's workers).
inline std::vector<pid_t> WorkerPids(const fs::path& out) {
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const fs::directory_entry& p : fs::directory_iterator("/proc", ec)) {
    std::ifstream in(p.path() / "cmdline");
    const std::string cmdline((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    const std::string wanted =
        std::string("sweep-worker") + '\0' + "--out" + '\0' + out.string() + '\0';
    if (Contains(cmdline, wanted)) pids.push_back(std::stoi(p.path().filename().string()));
  }
  return pids;
}

}  // namespace teleassist
