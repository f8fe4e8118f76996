#pragma once
/// @file
/// Logging (spdlog, to stderr) and progress reports for long work.

#include <chrono>
#include <string>

namespace teleassist::core {

/// Sets up the process-wide logger on stderr. `level` is one of trace, debug, info, warn, error.
/// @throws UsageError on an unknown level.
void InitLogging(const std::string& level);

/// Prints `label: done/total (percent), elapsed, eta` to stderr at most every `interval`,
/// and a final line on Finish() with the last `done` given (work may end early, e.g. a trial at
/// success). Silent when stderr is not wanted (quiet = true).
class Progress {
 public:
  Progress(std::string label, long total, bool quiet = false,
           std::chrono::milliseconds interval = std::chrono::milliseconds(1000));
  void Update(long done);
  void Finish();

 private:
  std::string label_;
  long total_;
  long done_ = 0;
  bool quiet_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool finished_ = false;
};

}  // namespace teleassist::core
