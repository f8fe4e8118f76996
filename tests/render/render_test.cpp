#include <gtest/gtest.h>
#include <lodepng.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include "sim_fixture.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/render/image.hpp"
#include "teleassist/render/renderer.hpp"
#include "teleassist/render/video_writer.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist::render {
namespace {

using testing::MujocoTest;

// camera `front` at y = −2 looks along +y with image "up" along world z: the red box (emissive,
// so lighting does not change its colour) fills the top of the view, the blue one the bottom
constexpr char kMarkers[] = R"(<mujoco model="markers">
  <compiler angle="radian"/>
  <asset>
    <material name="red" rgba="1 0 0 1" emission="1" specular="0"/>
    <material name="blue" rgba="0 0 1 1" emission="1" specular="0"/>
  </asset>
  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1"/>
    <camera name="front" pos="0 -2 0" xyaxes="1 0 0 0 0 1"/>
    <camera name="side" pos="2 0 0" xyaxes="0 1 0 0 0 1"/>
    <geom name="top" type="box" size="0.3 0.05 0.15" pos="0 0 0.6" material="red"/>
    <geom name="bottom" type="box" size="0.3 0.05 0.15" pos="0 0 -0.6" material="blue"/>
    <body name="ball" pos="0 0 0">
      <freejoint/>
      <geom type="sphere" size="0.1" rgba="0.8 0.8 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
)";

constexpr int kWidth = 160;
constexpr int kHeight = 120;

struct Rgb {
  int r, g, b;
};
Rgb Pixel(const std::vector<std::uint8_t>& image, int width, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {image[i], image[i + 1], image[i + 2]};
}
// an emissive pure colour renders as that channel near full and the others near zero
bool IsRed(const Rgb& c) { return c.r > 200 && c.g < 60 && c.b < 60; }
bool IsBlue(const Rgb& c) { return c.b > 200 && c.r < 60 && c.g < 60; }

class RenderTest : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    sim::Forward(model_.get(), data_.get());
  }
  sim::Model model_ = sim::Model::FromString(kMarkers, "markers.xml");
  sim::Data data_{model_};
};

TEST_F(RenderTest, FrameIsNotOneColour) {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  Renderer renderer(model_.get(), options);  // free camera
  std::vector<std::uint8_t> rgb;
  renderer.Render(data_.get(), &rgb);
  ASSERT_EQ(rgb.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
  std::set<int> colours;
  for (std::size_t i = 0; i < rgb.size(); i += 3)
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  EXPECT_GT(colours.size(), 10u) << "a rendered frame should contain the scene, not one colour";
}

TEST_F(RenderTest, TopOfTheImageIsTheTopOfTheView) {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.camera = "front";
  Renderer renderer(model_.get(), options);
  std::vector<std::uint8_t> rgb;
  renderer.Render(data_.get(), &rgb);
  // fovy 45° at 2 m: the view spans z ∈ ±0.83; the red box z ∈ [0.45, 0.75] maps to rows
  // 5%..23% from the top, the blue one to 77%..95%
  const int x = kWidth / 2;
  EXPECT_TRUE(IsRed(Pixel(rgb, kWidth, x, kHeight * 15 / 100)));
  EXPECT_TRUE(IsBlue(Pixel(rgb, kWidth, x, kHeight * 85 / 100)));
  // and through the PNG file: the first rows written hold the red marker
  const std::filesystem::path png = testing::MakeTempDir("render_png") / "frame.png";
  WritePng(png, rgb, kWidth, kHeight);
  std::vector<unsigned char> decoded;
  unsigned w = 0, h = 0;
  ASSERT_EQ(lodepng::decode(decoded, w, h, png.string(), LCT_RGB, 8), 0u);
  ASSERT_EQ(w, static_cast<unsigned>(kWidth));
  ASSERT_EQ(h, static_cast<unsigned>(kHeight));
  int red_in_top_quarter = 0, blue_in_top_quarter = 0;
  for (int y = 0; y < kHeight / 4; ++y) {
    for (int xx = 0; xx < kWidth; ++xx) {
      const std::size_t i = (static_cast<std::size_t>(y) * kWidth + xx) * 3;
      const Rgb c{decoded[i], decoded[i + 1], decoded[i + 2]};
      red_in_top_quarter += IsRed(c);
      blue_in_top_quarter += IsBlue(c);
    }
  }
  EXPECT_GT(red_in_top_quarter, kWidth);
  EXPECT_EQ(blue_in_top_quarter, 0);
}

TEST_F(RenderTest, PngRoundTripIsExact) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(7) * 5 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>((i * 37) % 256);
  const std::filesystem::path dir = testing::MakeTempDir("render_png");
  WritePng(dir / "small.png", rgb, 7, 5);
  std::vector<unsigned char> decoded;
  unsigned w = 0, h = 0;
  ASSERT_EQ(lodepng::decode(decoded, w, h, (dir / "small.png").string(), LCT_RGB, 8), 0u);
  EXPECT_EQ(w, 7u);
  EXPECT_EQ(h, 5u);
  EXPECT_TRUE(std::vector<std::uint8_t>(decoded.begin(), decoded.end()) == rgb);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temporary left
  EXPECT_THROW(WritePng(dir / "bad.png", rgb, 8, 5), std::invalid_argument);
  EXPECT_THROW(WritePng("/nonexistent_teleassist/x.png", rgb, 7, 5), core::IoError);
}

TEST_F(RenderTest, UnknownCameraListsTheCameras) {
  RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  options.camera = "overview";
  try {
    Renderer renderer(model_.get(), options);
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(), "model 'markers': no camera 'overview' (cameras: front, side)");
  }
}

TEST_F(RenderTest, ImageLargerThanTheModelsOffscreenBuffer) {
  // the model keeps MuJoCo's default 640×480 offscreen buffer; the renderer enlarges its copy
  RenderOptions options;
  options.width = 800;
  options.height = 500;
  options.camera = "front";
  Renderer renderer(model_.get(), options);
  EXPECT_EQ(model_.get()->vis.global.offwidth, 640);
  std::vector<std::uint8_t> rgb;
  renderer.Render(data_.get(), &rgb);
  EXPECT_TRUE(IsRed(Pixel(rgb, 800, 400, 500 * 15 / 100)));
  EXPECT_TRUE(IsBlue(Pixel(rgb, 800, 400, 500 * 85 / 100)));
}

TEST_F(RenderTest, RenderingDoesNotChangeTheTrajectory) {
  sim::Data plain(model_);
  RenderOptions options;
  options.width = 64;
  options.height = 48;
  Renderer renderer(model_.get(), options);
  std::vector<std::uint8_t> rgb;
  for (int i = 0; i < 50; ++i) {
    sim::Step(model_.get(), plain.get(), 1);
    sim::Step(model_.get(), data_.get(), 1);
    sim::Forward(model_.get(), data_.get());
    renderer.Render(data_.get(), &rgb);
  }
  for (int i = 0; i < model_.get()->nq; ++i) EXPECT_EQ(plain.get()->qpos[i], data_.get()->qpos[i]);
}

// frames decoded by ffmpeg, counted by ffprobe
int CountFrames(const std::filesystem::path& video) {
  const std::filesystem::path out = video.string() + ".count";
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      video.string() + "' > '" + out.string() + "'";
  if (std::system(command.c_str()) != 0) return -1;
  std::ifstream in(out);
  int frames = -1;
  in >> frames;
  return frames;
}

TEST_F(RenderTest, ShortVideoIsWrittenWithEveryFrame) {
  RenderOptions options;
  options.width = 64;
  options.height = 48;
  options.camera = "front";
  Renderer renderer(model_.get(), options);
  const std::filesystem::path dir = testing::MakeTempDir("render_video");
  const std::filesystem::path target = dir / "clip.mp4";
  VideoWriter video(target, 64, 48, {.fps = 30});
  std::vector<std::uint8_t> rgb;
  for (int i = 0; i < 12; ++i) {
    sim::Step(model_.get(), data_.get(), 10);
    sim::Forward(model_.get(), data_.get());
    renderer.Render(data_.get(), &rgb);
    video.AddFrame(rgb);
    EXPECT_FALSE(std::filesystem::exists(target));
  }
  video.Close();
  ASSERT_TRUE(std::filesystem::exists(target));
  EXPECT_GT(std::filesystem::file_size(target), 500u);
  EXPECT_EQ(CountFrames(target), 12);
  EXPECT_FALSE(std::filesystem::exists(video.temporary()));
  // only the video (and the probe's output) in the folder
  std::remove((target.string() + ".count").c_str());
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST_F(RenderTest, OddVideoSizesAreRefused) {
  const std::filesystem::path dir = testing::MakeTempDir("render_video");
  try {
    VideoWriter video(dir / "odd.mp4", 641, 480);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("641x480 refused: H.264 in yuv420p needs an even width"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(VideoWriter(dir / "odd.mp4", 640, 479), std::invalid_argument);
}

TEST_F(RenderTest, MissingEncoderIsAnIoError) {
  const std::filesystem::path dir = testing::MakeTempDir("render_video");
  try {
    VideoWriter video(dir / "clip.mp4", 64, 48, {.ffmpeg = "/nonexistent_teleassist/ffmpeg"});
    FAIL() << "expected IoError";
  } catch (const core::IoError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("cannot run the video encoder "
                                         "'/nonexistent_teleassist/ffmpeg': No such file"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0);
}

TEST_F(RenderTest, MissingOutputFolderIsAnIoError) {
  try {
    VideoWriter video("/nonexistent_teleassist/clip.mp4", 64, 48);
    FAIL() << "expected IoError";
  } catch (const core::IoError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent_teleassist/clip.mp4: cannot create output file (folder "
                 "'/nonexistent_teleassist' does not exist)");
  }
}

// ffmpeg exits at once (unknown encoder): the writes meet a closed pipe, which must be an
// IoError quoting ffmpeg, not a SIGPIPE that kills the test
TEST_F(RenderTest, EncoderFailureIsAnIoErrorNotACrash) {
  const std::filesystem::path dir = testing::MakeTempDir("render_video");
  const std::vector<std::uint8_t> frame(static_cast<std::size_t>(64) * 48 * 3, 128);
  try {
    VideoWriter video(dir / "clip.mp4", 64, 48, {.codec = "no_such_encoder"});
    for (int i = 0; i < 200; ++i) video.AddFrame(frame);  // 1.8 MB: more than a pipe holds
    video.Close();
    FAIL() << "expected IoError";
  } catch (const core::IoError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind((dir / "clip.mp4").string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("exit code"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_encoder"), std::string::npos) << what;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0);
}

TEST_F(RenderTest, AbandonedVideoLeavesNothing) {
  const std::filesystem::path dir = testing::MakeTempDir("render_video");
  {
    VideoWriter video(dir / "clip.mp4", 64, 48);
    video.AddFrame(std::vector<std::uint8_t>(static_cast<std::size_t>(64) * 48 * 3, 0));
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0);
}

}  // namespace
}  // namespace teleassist::render
