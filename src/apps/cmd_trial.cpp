// `teleassist trial <trial.yaml>`: one teleoperation trial, headless and deterministic. Its folder
// is written under a temporary name beside --out and renamed into place when the trial has a
// result (it succeeded, or diverged with its outputs marked incomplete): a failed trial leaves
// nothing at --out.
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>

#include "command.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sweep/sweep.hpp"
#include "trial_command.hpp"

namespace teleassist::apps {

namespace fs = std::filesystem;

/// `--seed`: digits only (std::stoull would take "-5" as 2^64 - 5, which config.yaml then keeps).
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const std::from_chars_result r = std::from_chars(text.data(), end, seed);
  if (text.empty() || r.ec != std::errc() || r.ptr != end) {
    throw core::UsageError("trial: --seed '" + core::EchoValue(text) +
                           "' is not an integer 0..18446744073709551615");
  }
  return seed;
}

experiments::TrialOptions TrialOptionsFor(const std::string& config,
                                          const std::vector<std::string>& set,
                                          const std::string& seed, bool video, bool quiet) {
  std::vector<experiments::ConfigSetting> settings;
  for (const std::string& text : set) {
    const sweep::KeyValue kv = sweep::ParseKeyValue(text);  // 64 without '='
    settings.push_back({kv.key, kv.value});
  }
  experiments::TrialOptions options =
      experiments::LoadTrialConfig(config, TELEASSIST_SOURCE_DIR, settings);
  if (!seed.empty()) options.seed = ParseSeed(seed);
  if (video && !options.video) options.video = experiments::TrialVideo{};
  if (options.video && options.video->render.camera.empty())
    options.video->render.camera = "overview";
  options.quiet = quiet;
  return options;
}

void PrintTrialSummary(const experiments::TrialOptions& options, const experiments::TrialResult& r,
                       const std::string& out) {
  std::printf(
      "trial %s: %s%s, %.2f s simulated in %.2f s (%.1fx real time)\n"
      "  end error %.1f mm, valve angle %.1f deg, %d grasp(s), peak torque %.0f%% of its limit\n"
      "  uplink mean age %.3f s (%ld lost), downlink mean age %.3f s (%ld lost)\n"
      "  outputs in %s\n",
      options.name.c_str(), r.success ? "success" : "no success",
      r.success ? (" at " + std::to_string(r.completion_time_s) + " s").c_str() : "", r.sim_time_s,
      r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0, 1e3 * r.end_error_m,
      r.final_valve_angle_rad * 57.29577951308232, r.grasps, 100.0 * r.max_torque_fraction,
      r.uplink.mean_age_s(), r.uplink.lost, r.downlink.mean_age_s(), r.downlink.lost, out.c_str());
}

namespace {

struct TrialArgs {
  std::string config;
  std::string out;
  std::vector<std::string> set;
  bool print_defaults = false;
  bool video = false;
  bool quiet = false;
  std::string seed;
};

// A folder --out may replace: absent, empty, or holding only what trials write there (a rerun of
// a trial into its folder). Anything else is refused before the trial runs, so that `--out .` or
// `--out ~` never deletes a user's files.
void CheckReplaceable(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec))
    throw core::UsageError("trial: --out " + out.string() + " is a file, not a folder");
  static const std::set<std::string> kTrialFiles = {
      "trajectory.csv", "events.csv", "metrics.json", "config.yaml",  "manifest.json",
      "outputs.json",   "scene.xml",  "video.mp4",    "frames",       "demonstration.csv",
      "frames.csv",     "frames_moving.csv", "trial.log",  "run.json",     "operator.csv", "replay.yaml",
      "live.json",      "grabs.csv"};
  for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.front() == '.' || kTrialFiles.count(name) > 0) continue;
    throw core::UsageError("trial: --out " + out.string() + " holds '" + name +
                           "', which is not a trial's output: the folder is replaced by the "
                           "trial's, so choose another --out (or an empty folder)");
  }
}

// the finished folder `tmp` renamed to `out` (an earlier trial folder there replaced)
void Publish(const fs::path& tmp, const fs::path& out) {
  std::error_code ec;
  const fs::path old = out.string() + ".old-" + std::to_string(::getpid());
  const bool replace = fs::exists(out, ec);
  if (replace) {
    CheckReplaceable(out);
    fs::rename(out, old, ec);
    if (ec)
      throw core::IoError(out.string(),
                          "cannot move the earlier trial folder aside: " + ec.message());
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    if (replace) fs::rename(old, out);
    throw core::IoError(out.string(),
                        "cannot rename the finished trial into place: " + ec.message());
  }
  if (replace) fs::remove_all(old, ec);
}

void RunTrialCommand(const TrialArgs& args) {
  if (args.print_defaults) {
    std::cout << experiments::DefaultConfigYaml(TELEASSIST_SOURCE_DIR);
    return;
  }
  if (args.config.empty())
    throw core::UsageError("trial: a config file is required (or --print-defaults)");
  const experiments::TrialOptions options =
      TrialOptionsFor(args.config, args.set, args.seed, args.video, args.quiet);
  fs::path out =
      fs::path(args.out.empty() ? "results/trials/" + options.name : args.out).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();  // a trailing '/'
  CheckReplaceable(out);
  const fs::path tmp = out.string() + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  experiments::TrialResult r;
  try {
    r = experiments::RunTrial(options, tmp);
  } catch (const experiments::TrialDivergedError&) {
    Publish(tmp, out);  // a result, marked incomplete
    throw;
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  Publish(tmp, out);
  PrintTrialSummary(options, r, out.string());
}

const CommandRegistrar kTrial("trial", [](CLI::App& program) {
  auto args = std::make_shared<TrialArgs>();
  CLI::App* cmd = program.add_subcommand(
      "trial", "One teleoperation trial from a YAML config: trajectory, events, metrics, video");
  cmd->add_option("config", args->config, "trial config (YAML); see --print-defaults");
  cmd->add_option("--out", args->out, "output folder (default results/trials/<name>)");
  cmd->add_option("--set", args->set,
                  "key=value over the config (repeatable; dotted keys as a sweep's set:, e.g. "
                  "--set control.lqr_r=2 --set uplink.delay_s+downlink.delay_s=1)")
      ->allow_extra_args(false);  // one key=value per --set: a config after it stays positional
  cmd->add_option("--seed", args->seed, "override the config's seed");
  cmd->add_flag("--video", args->video, "render video.mp4 (overview camera unless configured)");
  cmd->add_flag("--print-defaults", args->print_defaults,
                "write a complete commented config with the defaults to stdout");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { RunTrialCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
