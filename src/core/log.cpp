#include "teleassist/core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "teleassist/core/error.hpp"

namespace teleassist::core {

void InitLogging(const std::string& level) {
  spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw UsageError("--log-level: unknown level '" + level +
                     "' (expected one of: trace, debug, info, warn, error, off)");
  }
  std::shared_ptr<spdlog::logger> logger = spdlog::stderr_color_mt("teleassist");
  logger->set_pattern("[%l] %v");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

Progress::Progress(std::string label, long total, bool quiet, std::chrono::milliseconds interval)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      interval_(interval),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::Update(long done) {
  done_ = done;
  if (quiet_) return;
  const std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now();
  if (now - last_ < interval_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction =
      total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s: %ld/%ld (%.0f%%), %.1f s elapsed, ~%.1f s left\n", label_.c_str(), done,
               total_, 100.0 * fraction, elapsed, eta);
}

void Progress::Finish() {
  if (quiet_ || finished_) return;
  finished_ = true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s: %ld/%ld done in %.2f s\n", label_.c_str(), done_, total_, elapsed);
}

}  // namespace teleassist::core
