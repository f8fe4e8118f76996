// `teleassist trial <trial.yaml>`: one teleoperation trial, headless and deterministic.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::apps {
namespace {

struct TrialArgs {
  std::string config;
  std::string out;
  bool print_defaults = false;
  bool video = false;
  bool quiet = false;
  std::string seed;
};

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

void RunTrialCommand(const TrialArgs& args) {
  if (args.print_defaults) {
    std::cout << experiments::DefaultConfigYaml(TELEASSIST_SOURCE_DIR);
    return;
  }
  if (args.config.empty())
    throw core::UsageError("trial: a config file is required (or --print-defaults)");
  experiments::TrialOptions options =
      experiments::LoadTrialConfig(args.config, TELEASSIST_SOURCE_DIR);
  if (!args.seed.empty()) options.seed = ParseSeed(args.seed);
  if (args.video && !options.video) options.video = experiments::TrialVideo{};
  if (options.video && options.video->render.camera.empty())
    options.video->render.camera = "overview";
  options.quiet = args.quiet;
  const std::string out = args.out.empty() ? "results/trials/" + options.name : args.out;
  const experiments::TrialResult r = experiments::RunTrial(options, out);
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

const CommandRegistrar kTrial("trial", [](CLI::App& program) {
  auto args = std::make_shared<TrialArgs>();
  CLI::App* cmd = program.add_subcommand(
      "trial", "One teleoperation trial from a YAML config: trajectory, events, metrics, video");
  cmd->add_option("config", args->config, "trial config (YAML); see --print-defaults");
  cmd->add_option("--out", args->out, "output folder (default results/trials/<name>)");
  cmd->add_option("--seed", args->seed, "override the config's seed");
  cmd->add_flag("--video", args->video, "render video.mp4 (overview camera unless configured)");
  cmd->add_flag("--print-defaults", args->print_defaults,
                "write a complete commented config with the defaults to stdout");
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { RunTrialCommand(*args); });
});

}  // namespace
}  // namespace teleassist::apps
