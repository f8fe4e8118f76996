// `teleassist render`: renders a scene headless to a PNG image, or steps the passive model (zero
// controls) and renders an MP4 video.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "command.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/render/image.hpp"
#include "teleassist/render/renderer.hpp"
#include "teleassist/render/video_writer.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::apps {
namespace {

constexpr int kMaxImageSize = 8192;
constexpr double kMaxVideoS = 3600;  ///< an hour of video: the frame count stays exact

struct RenderArgs {
  std::string scene;
  std::string camera;
  int width = 640;
  int height = 480;
  std::string png;
  std::string video;
  double seconds = 0.0;
  int fps = 30;
  std::string ffmpeg = "ffmpeg";
};

void Run(const RenderArgs& args) {
  // check the command line before any work
  if (args.png.empty() == args.video.empty()) {
    throw core::UsageError("render: give exactly one of --png FILE or --video FILE");
  }
  if (args.width < 1 || args.width > kMaxImageSize || args.height < 1 ||
      args.height > kMaxImageSize) {
    throw core::UsageError("render: --width/--height " + std::to_string(args.width) + "x" +
                           std::to_string(args.height) + " out of range 1..." +
                           std::to_string(kMaxImageSize));
  }
  const bool video = !args.video.empty();
  if (video) {
    if (args.width % 2 != 0 || args.height % 2 != 0) {
      throw core::UsageError("render: --width/--height " + std::to_string(args.width) + "x" +
                             std::to_string(args.height) +
                             ": a video needs an even width and height (H.264 yuv420p)");
    }
    if (!(args.seconds > 0.0) || !(args.seconds <= kMaxVideoS)) {
      throw core::UsageError("render: --video needs --seconds S with 0 < S <= " +
                             std::to_string(static_cast<int>(kMaxVideoS)));
    }
    if (args.fps < 1 || args.fps > 1000) {
      throw core::UsageError("render: --fps " + std::to_string(args.fps) + " out of range 1..1000");
    }
  }

  // the scene and the camera
  const sim::Model model = sim::Model::FromFile(args.scene);
  const mjModel* m = model.get();
  if (!args.camera.empty() && mj_name2id(m, mjOBJ_CAMERA, args.camera.c_str()) < 0) {
    throw core::UsageError("render: --camera '" + args.camera + "': " + args.scene +
                           " has no such camera (cameras: " + render::CameraNames(m) + ")");
  }
  sim::Data data(model);
  mjData* d = data.get();
  sim::Forward(m, d);
  render::RenderOptions options;
  options.width = args.width;
  options.height = args.height;
  options.camera = args.camera;
  render::Renderer renderer(m, options);
  std::vector<std::uint8_t> rgb;

  if (!video) {
    renderer.Render(d, &rgb);
    render::WritePng(args.png, rgb, args.width, args.height);
    spdlog::info("wrote {} ({}x{})", args.png, args.width, args.height);
    return;
  }

  // video: frame k shows the state at the step nearest to t = k / fps
  const long frames = std::max(1L, std::lround(args.seconds * args.fps));
  const double steps_per_frame = 1.0 / (args.fps * m->opt.timestep);
  render::VideoOptions video_options;
  video_options.fps = args.fps;
  video_options.ffmpeg = args.ffmpeg;
  render::VideoWriter writer(args.video, args.width, args.height, video_options);
  long steps_done = 0;
  for (long k = 0; k < frames; ++k) {
    const long target = std::lround(static_cast<double>(k) * steps_per_frame);
    sim::Step(m, d, static_cast<int>(target - steps_done));
    steps_done = target;
    sim::Forward(m, d);
    renderer.Render(d, &rgb);
    writer.AddFrame(rgb);
  }
  writer.Close();
  spdlog::info("wrote {} ({} frames at {} fps, {}x{}, {} simulated steps)", args.video, frames,
               args.fps, args.width, args.height, steps_done);
}

const CommandRegistrar kRender("render", [](CLI::App& program) {
  std::shared_ptr<RenderArgs> args = std::make_shared<RenderArgs>();
  CLI::App* cmd = program.add_subcommand(
      "render", "Render a scene headless to a PNG image, or its passive motion to an MP4 video");
  cmd->add_option("scene", args->scene, "MJCF scene file")->required();
  cmd->add_option("--camera", args->camera, "a camera of the model (default: free camera)");
  cmd->add_option("--width", args->width, "image width in pixels (default 640)");
  cmd->add_option("--height", args->height, "image height in pixels (default 480)");
  CLI::Option* png = cmd->add_option("--png", args->png, "write one image of the initial state");
  CLI::Option* video =
      cmd->add_option("--video", args->video, "write an MP4 video of the passive model");
  png->excludes(video);
  cmd->add_option("--seconds", args->seconds, "simulated duration of the video (s)");
  cmd->add_option("--fps", args->fps, "video frames per second (default 30)");
  cmd->add_option("--ffmpeg", args->ffmpeg, "the ffmpeg program (default: ffmpeg in PATH)");
  cmd->callback([args] { Run(*args); });
});

}  // namespace
}  // namespace teleassist::apps
