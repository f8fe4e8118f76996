// `teleassist hold`: the passive-hold trial (the default job of scripts/run.sh).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/hold_trial.hpp"
#include "teleassist/robot/stage.hpp"

namespace teleassist::apps {
namespace {

struct HoldArgs {
  std::string out = "results/hold";
  std::string workcell_config;
  std::string stage, arm;
  double seconds = 2.0;
  bool video = false;
  std::string camera = "overview";
  int width = 640, height = 480, fps = 30;
  bool quiet = false;
};

constexpr double kMaxHoldS = 1e6;    ///< as the longest trial
constexpr int kMaxImageSize = 8192;  ///< as `teleassist render`

/// The command line's numbers against what the loop honours (the stage's physics rate).
void CheckHoldArgs(const HoldArgs& args, const std::filesystem::path& stage) {
  if (!(args.seconds > 0.0 && args.seconds <= kMaxHoldS)) {
    throw core::UsageError("hold: --seconds " + core::FormatNumber(args.seconds) +
                           " out of range (0, " + core::FormatNumber(kMaxHoldS) + "]");
  }
  if (!args.video) return;
  const double physics_hz = 1.0 / robot::StageTimestep(stage);
  if (args.fps < 1 || args.fps > 1000 || args.fps > physics_hz) {
    throw core::UsageError("hold: --fps " + std::to_string(args.fps) + " out of range 1.." +
                           core::FormatNumber(std::min(1000.0, physics_hz)) +
                           " (frames are rendered on physics steps of " + stage.string() + ")");
  }
  if (args.width < 2 || args.width % 2 || args.width > kMaxImageSize || args.height < 2 ||
      args.height % 2 || args.height > kMaxImageSize) {
    throw core::UsageError("hold: --width/--height " + std::to_string(args.width) + "x" +
                           std::to_string(args.height) + ": even and 2.." +
                           std::to_string(kMaxImageSize) + " (H.264 yuv420p)");
  }
}

void RunHold(const HoldArgs& args) {
  experiments::HoldTrialOptions options =
      experiments::HoldTrialOptions::Defaults(TELEASSIST_SOURCE_DIR);
  if (!args.stage.empty()) options.compose.stage = args.stage;
  CheckHoldArgs(args, options.compose.stage);
  if (!args.arm.empty()) options.compose.arm_urdf = args.arm;
  if (!args.workcell_config.empty()) {
    const core::ConfigNode root = core::ConfigNode::LoadFile(args.workcell_config);
    root.ExpectKeys({"workcell"});
    options.compose.workcell = robot::ParseWorkcellOptions(root.Child("workcell"));
  }
  options.duration_s = args.seconds;
  options.out_dir = args.out;
  options.quiet = args.quiet;
  if (args.video) {
    experiments::TrialVideo video;
    video.render.camera = args.camera;
    video.render.width = args.width;
    video.render.height = args.height;
    video.video.fps = args.fps;
    options.video = video;
  }
  const experiments::HoldTrialResult r = experiments::RunHoldTrial(options);
  std::printf(
      "hold trial: %ld steps, %.3f s simulated in %.3f s (%.1fx real time)\n"
      "  master hand drift %.3g mm, remote tool-tip drift %.3g mm\n"
      "  peak torque %.0f%% of its limit, %ld saturated steps, %ld MuJoCo warnings\n"
      "  outputs in %s%s\n",
      r.steps, r.sim_time_s, r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0,
      1e3 * r.master_drift_m, 1e3 * r.remote_drift_m, 100.0 * r.max_torque_fraction,
      r.saturated_steps, r.mujoco_warnings, args.out.c_str(),
      args.video ? (" (video: " + std::to_string(r.video_frames) + " frames)").c_str() : "");
}

const CommandRegistrar kHold("hold", [](CLI::App& program) {
  auto args = std::make_shared<HoldArgs>();
  CLI::App* cmd = program.add_subcommand(
      "hold", "Passive-hold trial: both arms held by gravity compensation; logs, metrics, video");
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--seconds", args->seconds, "simulated time")->capture_default_str();
  cmd->add_option("--workcell", args->workcell_config, "YAML file with a `workcell:` section");
  cmd->add_option("--stage", args->stage, "stage MJCF (default scenes/workcell.xml)");
  cmd->add_option("--arm", args->arm, "arm URDF (default models/baxter/baxter_arm.urdf)");
  cmd->add_flag("--video", args->video, "render hold.mp4");
  cmd->add_option("--camera", args->camera, "camera of the video")->capture_default_str();
  cmd->add_option("--width", args->width, "video width (even)")->capture_default_str();
  cmd->add_option("--height", args->height, "video height (even)")->capture_default_str();
  cmd->add_option("--fps", args->fps, "video frames per second")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { RunHold(*args); });
});

}  // namespace
}  // namespace teleassist::apps
