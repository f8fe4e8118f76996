// teleassist live in a real X server: Xvfb started by the test, the real teleassist-live window,
// input injected with xdotool (XTEST: the same path a keyboard and mouse take), outputs checked.
// Skips, saying why, without teleassist-live (built only with GLFW), Xvfb or xdotool.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "teleassist/core/csv.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool OnPath(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

// a child process with stdout and stderr to `log`
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// its exit code, or -1 after killing it when it has not ended within `timeout_s`
int WaitExit(pid_t pid, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (Clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

std::string Capture(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, p) != nullptr) out += buffer;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

void Xdo(const std::string& args) {
  ASSERT_EQ(std::system(("xdotool " + args).c_str()), 0) << "xdotool " << args;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// one Xvfb for the suite, on a free display number; DISPLAY set for every child
class LiveTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::string(TELEASSIST_LIVE_PROGRAM).empty()) {
      skip_ = "teleassist-live not built (GLFW absent at configure time: install libglfw3-dev)";
      return;
    }
    for (const char* tool : {"Xvfb", "xdotool"}) {
      if (!OnPath(tool)) {
        skip_ = std::string(tool) + " not found (Debian packages xvfb, xdotool)";
        return;
      }
    }
    for (int n = 90 + getpid() % 300; n < 600; ++n) {
      if (fs::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
      display_ = ":" + std::to_string(n);
      xvfb_ = Spawn({"Xvfb", display_, "-screen", "0", "800x600x24", "-nolisten", "tcp"},
                    testing::MakeTempDir("live_xvfb") / "xvfb.log");
      const fs::path socket = "/tmp/.X11-unix/X" + std::to_string(n);
      for (int i = 0; i < 250 && !fs::exists(socket); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (fs::exists(socket)) break;
      kill(xvfb_, SIGKILL);
      waitpid(xvfb_, nullptr, 0);
      xvfb_ = -1;
    }
    if (xvfb_ < 0) {
      skip_ = "Xvfb did not start";
      return;
    }
    setenv("DISPLAY", display_.c_str(), 1);
  }
  static void TearDownTestSuite() {
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      waitpid(xvfb_, nullptr, 0);
    }
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
  }

  // a target-task config with the given one-way delay, in direct control (+ `extra` YAML)
  static fs::path WriteConfig(const fs::path& dir, double delay_s, const std::string& extra = "") {
    const fs::path file = dir / "live.yaml";
    const fs::path models = testing::SourceDir() / "models" / "tp_hsmm";
    std::ofstream(file)
        << "name: live_target\nseed: 3\ntask: {kind: target}\n"
        << "uplink: {delay_s: " << delay_s << "}\ndownlink: {delay_s: " << delay_s
        << "}\ntime_limit_s: 20\nassistance:\n  mode: dc\n  models: [{task: target, "
        << "model: " << (models / "target.json").string()
        << ", phase_model: " << (models / "target_phase.json").string() << "}]\n"
        << extra;
    return file;
  }

  // starts teleassist live and waits for its window; returns the window id ("" on failure)
  std::string Start(const fs::path& config, const fs::path& out,
                    const std::vector<std::string>& extra) {
    std::vector<std::string> args = {TELEASSIST_PROGRAM, "live", config.string(), "--out",
                                     out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = Spawn(args, out.parent_path() / (out.filename().string() + ".log"));
    return Capture("timeout 30 xdotool search --sync --onlyvisible --name 'teleassist live'");
  }

  static std::string skip_;
  static std::string display_;
  static pid_t xvfb_;
  pid_t pid_ = -1;
};
std::string LiveTest::skip_;
std::string LiveTest::display_;
pid_t LiveTest::xvfb_ = -1;

Eigen::Vector3d Vec(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

Eigen::Vector3d Column3(const core::CsvTable& t, const std::string& prefix, int row) {
  return Eigen::Vector3d(t.values(row, t.ColumnIndex(prefix + "x")),
                         t.values(row, t.ColumnIndex(prefix + "y")),
                         t.values(row, t.ColumnIndex(prefix + "z")));
}

// rows of a CSV text without the columns named in `drop`
std::vector<std::string> RowsWithout(const std::string& text,
                                     const std::vector<std::string>& drop) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  std::string line;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (keep.empty()) {
      for (const std::string& c : cells)
        keep.push_back(std::find(drop.begin(), drop.end(), c) == drop.end());
    }
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i < keep.size() && keep[i]) kept += cells[i] + ",";
    rows.push_back(kept);
  }
  return rows;
}

TEST(LiveHeadlessTest, NoDisplayExits69SayingSo) {
  const fs::path dir = testing::MakeTempDir("live_headless");
  const std::string out = Capture("env -u DISPLAY " + std::string(TELEASSIST_PROGRAM) +
                                  " live /nonexistent.yaml 2>&1; echo \"exit=$?\"");
  EXPECT_NE(out.find("no display: set DISPLAY or run under xvfb-run"), std::string::npos) << out;
  EXPECT_NE(out.find("exit=69"), std::string::npos) << out;
  // DISPLAY set but no server there: glfwInit fails, the same exit and message
  if (std::string(TELEASSIST_LIVE_PROGRAM).empty()) GTEST_SKIP() << "teleassist-live not built";
  const std::string none = Capture("DISPLAY=:64999 " + std::string(TELEASSIST_PROGRAM) + " live " +
                                   (testing::SourceDir() / "configs" / "target_dc.yaml").string() +
                                   " --out " + (dir / "none").string() + " 2>&1; echo \"exit=$?\"");
  EXPECT_NE(none.find("no display: set DISPLAY or run under xvfb-run (cannot open ':64999')"),
            std::string::npos)
      << none;
  EXPECT_NE(none.find("exit=69"), std::string::npos) << none;
  EXPECT_FALSE(fs::exists(dir / "none")) << "nothing is written without a display";
}

// drag right, wheel, gripper key, mode key, quit key; then the recording replays as a batch trial
TEST_F(LiveTest, InputMovesTheHandGripperModeQuitAndTheRecordingReplaysExactly) {
  const fs::path dir = testing::MakeTempDir("live_input");
  const fs::path out = dir / "run";
  const std::string window = Start(WriteConfig(dir, 0.2), out, {});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  Xdo("mousemove --window " + window + " 220 240");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Xdo("mousedown 1");
  // 100 pixels to the right in absolute moves (relative ones go through the server's pointer
  // acceleration): 5 cm along the view's right
  for (int x = 230; x <= 320; x += 10) {
    Xdo("mousemove --window " + window + " " + std::to_string(x) + " 240");
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  Xdo("mouseup 1");
  Xdo("key c");  // close the gripper
  Xdo("key 2");  // shared control
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  Xdo("key q");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");

  const nlohmann::json live = nlohmann::json::parse(ReadText(out / "live.json"));
  const Eigen::Vector3d right = Vec(live["camera_right"]);
  const core::CsvTable rec = core::ReadCsv(out / "operator.csv");
  const int last = static_cast<int>(rec.values.rows()) - 1;
  ASSERT_GT(last, 500);
  const Eigen::Vector3d moved = Column3(rec, "", last) - Column3(rec, "", 0);
  // 100 px at 0.5 mm per pixel along the view's right (XTEST moves are exact in pixels)
  EXPECT_NEAR(moved.dot(right), 0.05, 1e-9) << moved.transpose();
  EXPECT_NEAR((moved - moved.dot(right) * right).norm(), 0.0, 1e-9);
  // the master hand (the uplink's sent pose, the master end-effector through the clutch map)
  // followed: it moved along the view's right by most of the 5 cm after 1.2 s
  const core::CsvTable traj = core::ReadCsv(out / "trajectory.csv");
  const int end = static_cast<int>(traj.values.rows()) - 1;
  const Eigen::Vector3d hand = Column3(traj, "sent_", end) - Column3(traj, "sent_", 0);
  EXPECT_GT(hand.dot(right), 0.04) << hand.transpose();
  EXPECT_LT((hand - hand.dot(right) * right).norm(), 0.01) << hand.transpose();
  // the gripper key closed the gripper (the remote gripper command, after the uplink delay)
  EXPECT_EQ(traj.values(end, traj.ColumnIndex("gripper")), 1.0);
  EXPECT_EQ(rec.values(last, rec.ColumnIndex("gripper")), 1.0);
  // the mode key: a switch to sc by operator request in events.csv
  const std::string events = ReadText(out / "events.csv");
  EXPECT_NE(events.find(",mode,1,sc (operator request; from dc)"), std::string::npos) << events;

  // the replay: same config, recorded operator; the remote trajectory is the live one, bit for
  // bit (every column but the operator's phase: "live" against "replay")
  const fs::path replay = dir / "replay";
  ASSERT_EQ(std::system((std::string(TELEASSIST_PROGRAM) + " trial " +
                         (out / "replay.yaml").string() + " --quiet --out " + replay.string() +
                         " > " + (dir / "replay.log").string() + " 2>&1")
                            .c_str()),
            0)
      << ReadText(dir / "replay.log");
  const std::vector<std::string> a = RowsWithout(ReadText(out / "trajectory.csv"), {"phase"});
  const std::vector<std::string> b = RowsWithout(ReadText(replay / "trajectory.csv"), {"phase"});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "row " << i;
}

// a frame grabbed from the window shows the delayed view: the perceived scene at t equals the
// true scene one downlink delay earlier, and differs from the true scene at t
TEST_F(LiveTest, GrabbedFrameShowsTheSceneOneDelayAgo) {
  const fs::path dir = testing::MakeTempDir("live_grab");
  const fs::path out = dir / "run";
  const std::string window = Start(WriteConfig(dir, 0.5), out, {"--grab-at", "2.0,2.5"});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  Xdo("mousemove --window " + window + " 200 300");
  Xdo("mousedown 1");
  for (int i = 1; i <= 60; ++i) {  // keeps the arm moving over the first 3 s
    Xdo("mousemove --window " + window + " " + std::to_string(200 + 4 * i) + " " +
        std::to_string(300 - 2 * i));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  Xdo("mouseup 1");
  Xdo("key Escape");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
  const core::CsvTable grabs = core::ReadCsv(out / "grabs.csv");  // t, packet send time, age
  ASSERT_EQ(grabs.values.rows(), 2);
  // at 2.5 s the newest packet was sent at 2.0 s (0.5 s delay, 100 Hz stream)
  EXPECT_NEAR(grabs.values(0, 0), 2.0, 1e-6);
  EXPECT_NEAR(grabs.values(1, 0), 2.5, 1e-6);
  EXPECT_NEAR(grabs.values(1, 1), 2.0, 1e-6);
  const auto png = [&](const std::string& name) { return ReadText(out / name); };
  // the view at 2.5 s is the true scene of 2.0 s, pixel for pixel, and not the scene of 2.5 s
  ASSERT_FALSE(png("grab_2.000_true.png").empty());
  EXPECT_EQ(png("grab_2.500_perceived.png"), png("grab_2.000_true.png"));
  EXPECT_NE(png("grab_2.500_perceived.png"), png("grab_2.500_true.png"));
  EXPECT_FALSE(fs::exists(out / "grab_2.000_ghost.png"));  // no ghost without --ghost
}

// waits (at most 20 s) until the run has written `file`, then quits it with Escape
void QuitAfter(const fs::path& file) {
  for (int i = 0; i < 1000 && !fs::exists(file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Xdo("key Escape");
}

// the screwdriver target drawn where the operator believes it: without delay the perceived view
// is the true scene pixel for pixel, but for the target moved by the perception error
TEST_F(LiveTest, TheViewShowsTheTargetWhereTheOperatorPerceivesIt) {
  for (const bool misperceived : {false, true}) {
    SCOPED_TRACE(misperceived);
    const fs::path dir = testing::MakeTempDir("live_target");
    const fs::path out = dir / "run";
    const std::string perception =
        misperceived ? "operator: {scripted: {perception: {target_position: [0.06, 0.04, 0]}}}\n"
                     : "";
    const std::string window = Start(WriteConfig(dir, 0.0, perception), out, {"--grab-at", "0.5"});
    ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
    QuitAfter(out / "grab_0.500_true.png");
    ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
    const std::string perceived = ReadText(out / "grab_0.500_perceived.png");
    const std::string truth = ReadText(out / "grab_0.500_true.png");
    ASSERT_FALSE(truth.empty());
    if (misperceived) {
      EXPECT_NE(perceived, truth);
    } else {
      EXPECT_EQ(perceived, truth);
    }
  }
}

// the valve drawn at the angle the operator perceives (30 degrees off): without delay the
// perceived view differs from the true scene only by that
TEST_F(LiveTest, TheViewShowsTheValveAtItsPerceivedAngle) {
  const fs::path dir = testing::MakeTempDir("live_valve");
  const fs::path out = dir / "run";
  const fs::path config = dir / "valve.yaml";
  std::ofstream(config) << "name: live_valve\nseed: 3\ntask: {kind: valve, valve_angle_deg: 90}\n"
                        << "operator: {scripted: {perception: {valve_angle_deg: 30}}}\n"
                        << "time_limit_s: 20\nassistance: {mode: dc}\n";
  const std::string window = Start(config, out, {"--grab-at", "0.5"});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  QuitAfter(out / "grab_0.500_true.png");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
  const std::string truth = ReadText(out / "grab_0.500_true.png");
  ASSERT_FALSE(truth.empty());
  EXPECT_NE(ReadText(out / "grab_0.500_perceived.png"), truth);
}

// --ghost: the predictive display's marker is drawn into the delayed view (the grab with the
// ghost differs from the same view without it); live.json says the ghost was on
TEST_F(LiveTest, TheGhostIsDrawnIntoTheDelayedView) {
  const fs::path dir = testing::MakeTempDir("live_ghost");
  const fs::path out = dir / "run";
  const std::string window = Start(WriteConfig(dir, 0.3), out, {"--ghost", "--grab-at", "1.0"});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  QuitAfter(out / "grab_1.000_true.png");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
  const std::string ghost = ReadText(out / "grab_1.000_ghost.png");
  ASSERT_FALSE(ghost.empty());
  EXPECT_NE(ghost, ReadText(out / "grab_1.000_perceived.png"));
  EXPECT_TRUE(nlohmann::json::parse(ReadText(out / "live.json"))["ghost"].get<bool>());
}

// Modes by registry in the live window: key 5 requests the fifth registered mode, `blend`, beyond
// the paper's four; the uplink carries its index, the engine switches, and the recording's mode
// column (index 4) replays the switch in a batch trial, row for row
TEST_F(LiveTest, DigitKeyRequestsARegisteredModeBeyondThePapersFourAndTheReplayKeepsIt) {
  const fs::path dir = testing::MakeTempDir("live_blend");
  const fs::path out = dir / "run";
  const std::string window = Start(WriteConfig(dir, 0.1), out, {});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Xdo("key 5");
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  Xdo("key q");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
  const std::string events = ReadText(out / "events.csv");
  EXPECT_NE(events.find(",mode,4,blend (operator request; from dc)"), std::string::npos) << events;
  const core::CsvTable rec = core::ReadCsv(out / "operator.csv");
  const int last = static_cast<int>(rec.values.rows()) - 1;
  ASSERT_GT(last, 500);
  EXPECT_EQ(rec.values(0, rec.ColumnIndex("mode")), 0.0);
  EXPECT_EQ(rec.values(last, rec.ColumnIndex("mode")), 4.0);
  const fs::path replay = dir / "replay";
  ASSERT_EQ(std::system((std::string(TELEASSIST_PROGRAM) + " trial " +
                         (out / "replay.yaml").string() + " --quiet --out " + replay.string() +
                         " > " + (dir / "replay.log").string() + " 2>&1")
                            .c_str()),
            0)
      << ReadText(dir / "replay.log");
  const std::vector<std::string> a = RowsWithout(ReadText(out / "trajectory.csv"), {"phase"});
  const std::vector<std::string> b = RowsWithout(ReadText(replay / "trajectory.csv"), {"phase"});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "row " << i;
}

// R restarts the trial: the run that is written is the restarted one, without the input given
// before the restart (the hand moved 5 cm and shared control requested)
TEST_F(LiveTest, ResetRestartsTheTrialFromTheStart) {
  const fs::path dir = testing::MakeTempDir("live_reset");
  const fs::path out = dir / "run";
  const std::string window = Start(WriteConfig(dir, 0.1), out, {"--grab-at", "0.8"});
  ASSERT_FALSE(window.empty()) << ReadText(dir / "run.log");
  for (int i = 0; i < 5; ++i) Xdo("key Right");
  Xdo("key 2");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Xdo("key r");
  // the restart is announced on stdout; the restarted trial grabs at 0.8 s again
  for (int i = 0; i < 1000 && ReadText(dir / "run.log").find("restarted at") == std::string::npos;
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::remove(out / "grab_0.800_true.png");
  QuitAfter(out / "grab_0.800_true.png");
  ASSERT_EQ(WaitExit(pid_, 20), 0) << ReadText(dir / "run.log");
  const core::CsvTable rec = core::ReadCsv(out / "operator.csv");
  ASSERT_GT(rec.values.rows(), 700);
  EXPECT_NEAR(rec.values(0, 0), 0.0, 2e-3);  // from time 0 again
  for (Eigen::Index r = 0; r < rec.values.rows(); ++r) {
    ASSERT_EQ(Column3(rec, "", static_cast<int>(r)), Column3(rec, "", 0)) << r;  // not moved
    ASSERT_EQ(rec.values(r, rec.ColumnIndex("mode")), 0.0) << r;                 // dc
  }
  EXPECT_EQ(ReadText(out / "events.csv").find("operator request"), std::string::npos);
  EXPECT_NE(ReadText(dir / "run.log").find("live live_target: restarted at"), std::string::npos)
      << ReadText(dir / "run.log");
}

}  // namespace
}  // namespace teleassist
