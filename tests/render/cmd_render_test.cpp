// `teleassist render`, run as a program: outputs, exit codes and error messages.
#include <gtest/gtest.h>
#include <lodepng.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "teleassist/core/atomic_file.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

constexpr char kScene[] = R"(<mujoco model="cli">
  <worldbody>
    <light pos="0 0 3"/>
    <camera name="front" pos="0 -2 0.5" xyaxes="1 0 0 0 0 1"/>
    <geom type="plane" size="2 2 0.1" rgba="0.4 0.4 0.4 1"/>
    <body pos="0 0 0.5"><freejoint/><geom type="box" size="0.1 0.1 0.1" rgba="0.9 0.1 0.1 1"/></body>
  </worldbody>
</mujoco>
)";

struct Result {
  int exit_code;
  std::string err;
};

Result RunProgram(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path err = dir / "stderr.txt";
  const std::string command =
      std::string(TELEASSIST_PROGRAM) + " " + args + " 2> '" + err.string() + "' > /dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::ostringstream text;
  text << in.rdbuf();
  std::filesystem::remove(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

// pixels of an RGB image that are the scene's red box (r high, g and b low)
int RedPixels(const std::vector<unsigned char>& rgb) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    n += rgb[i] > 150 && rgb[i + 1] < 90 && rgb[i + 2] < 90;
  }
  return n;
}

// the stdout of a shell command, without its last newline
std::string Output(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, p) != nullptr) out += buffer;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// the row (image y) of the red box's centre, −1 without red
double RedRow(const std::vector<unsigned char>& rgb, unsigned w) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    if (rgb[i] > 150 && rgb[i + 1] < 90 && rgb[i + 2] < 90) {
      sum += static_cast<double>((i / 3) / w);
      ++n;
    }
  }
  return n > 0 ? sum / n : -1.0;
}

class RenderCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("render_cli");
    scene_ = dir_ / "scene.xml";
    core::WriteFileAtomically(scene_, kScene);
  }
  std::filesystem::path dir_, scene_;
};

TEST_F(RenderCommandTest, WritesAPng) {
  const std::filesystem::path png = dir_ / "out.png";
  const Result r = RunProgram("render " + scene_.string() + " --camera front --width 96 " +
                                  "--height 64 --png " + png.string(),
                              dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<unsigned char> rgb;
  unsigned w = 0, h = 0;
  ASSERT_EQ(lodepng::decode(rgb, w, h, png.string(), LCT_RGB, 8), 0u);
  EXPECT_EQ(w, 96u);
  EXPECT_EQ(h, 64u);
  // the scene is in the picture: the red box in front of the camera, on a grey floor
  EXPECT_GT(RedPixels(rgb), 20) << "no red box in the still";
  EXPECT_LT(RedPixels(rgb), static_cast<int>(w * h) / 2);
}

TEST_F(RenderCommandTest, WritesAVideoOfThePassiveModel) {
  const std::filesystem::path video = dir_ / "out.mp4";
  const Result r = RunProgram("render " + scene_.string() + " --width 64 --height 48 --video " +
                                  video.string() + " --seconds 0.5 --fps 20",
                              dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(video), 500u);
  EXPECT_NE(r.err.find("10 frames at 20 fps"), std::string::npos) << r.err;
  // the file is what it says: 10 decodable frames of 64x48 (ffprobe counts them) ...
  EXPECT_EQ(Output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                   "stream=width,height,nb_read_frames -of csv=p=0 '" +
                   video.string() + "'"),
            "64,48,10");
  // ... of the passive model: the free box falls, so it is lower in the last frame than in the
  // first (image rows grow downward)
  std::vector<double> rows;
  for (const int frame : {0, 9}) {
    const std::filesystem::path png = dir_ / ("frame" + std::to_string(frame) + ".png");
    ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + video.string() + "' -vf 'select=eq(n\\," +
                           std::to_string(frame) + ")' -frames:v 1 '" + png.string() + "'")
                              .c_str()),
              0);
    std::vector<unsigned char> rgb;
    unsigned w = 0, h = 0;
    ASSERT_EQ(lodepng::decode(rgb, w, h, png.string(), LCT_RGB, 8), 0u);
    rows.push_back(RedRow(rgb, w));
  }
  ASSERT_GE(rows[0], 0.0) << "no red box in the first frame";
  EXPECT_GT(rows[1], rows[0] + 1.0) << "the box did not fall: rows " << rows[0] << ", " << rows[1];
}

TEST_F(RenderCommandTest, ErrorsHaveTheirExitCodes) {
  const std::string scene = scene_.string();
  // usage: both outputs, neither, odd video size, unknown camera
  Result r = RunProgram("render " + scene + " --png a.png --video b.mp4 --seconds 1", dir_);
  EXPECT_EQ(r.exit_code, 64) << r.err;
  r = RunProgram("render " + scene, dir_);
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("give exactly one of --png FILE or --video FILE"), std::string::npos)
      << r.err;
  r = RunProgram("render " + scene + " --width 65 --height 48 --video " +
                     (dir_ / "x.mp4").string() + " --seconds 1",
                 dir_);
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("65x48: a video needs an even width and height"), std::string::npos)
      << r.err;
  r = RunProgram("render " + scene + " --camera overview --png " + (dir_ / "x.png").string(), dir_);
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_NE(r.err.find("--camera 'overview': " + scene + " has no such camera (cameras: front)"),
            std::string::npos)
      << r.err;
  // missing scene, malformed scene
  r = RunProgram("render " + (dir_ / "none.xml").string() + " --png x.png", dir_);
  EXPECT_EQ(r.exit_code, 66);
  EXPECT_EQ(r.err, "error: " + (dir_ / "none.xml").string() + ": no such file\n");
  const std::filesystem::path broken = dir_ / "broken.xml";
  core::WriteFileAtomically(broken, "<mujoco><worldbody>");
  r = RunProgram("render " + broken.string() + " --png x.png", dir_);
  EXPECT_EQ(r.exit_code, 65);
  EXPECT_EQ(r.err.rfind("error: " + broken.string() + ":", 0), 0u) << r.err;
  // unwritable output, missing encoder
  r = RunProgram("render " + scene + " --png /nonexistent_teleassist/x.png", dir_);
  EXPECT_EQ(r.exit_code, 74) << r.err;
  r = RunProgram("render " + scene + " --width 64 --height 48 --video " +
                     (dir_ / "x.mp4").string() +
                     " --seconds 0.1 --ffmpeg /nonexistent_teleassist/ffmpeg",
                 dir_);
  EXPECT_EQ(r.exit_code, 74);
  EXPECT_NE(r.err.find("cannot run the video encoder"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace teleassist
