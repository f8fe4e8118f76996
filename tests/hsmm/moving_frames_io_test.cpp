// Moving task frames in demonstration files (demonstration_io.hpp, docs/FORMATS.md):
// `frames_moving.csv` beside `frames.csv`, one row per demo, frame and sample. Round trips through
// WriteFrames / LoadDemonstrations, and every located error of the moving-frames file and of
// matching it to the demonstrations, with its message.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "testing.hpp"

namespace teleassist::hsmm {
namespace {

namespace fs = std::filesystem;
using teleassist::testing::CompareMatrices;

const std::string kMovingHeader = "demo,frame,t,x,y,z,qw,qx,qy,qz\n";
const std::string kFramesHeader = "demo,frame,x,y,z,qw,qx,qy,qz\n";

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `f`, expects exception E with exactly `message`.
template <typename E>
void ExpectError(const std::function<void()>& f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected: " << message;
  } catch (const E& e) {
    EXPECT_EQ(std::string(e.what()), message);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

void ExpectMovingError(const std::string& text, const std::string& message) {
  ExpectError<core::FileFormatError>([&] { ParseMovingFramesCsv(text, "frames_moving.csv"); },
                                     message);
}

core::Quat4 AboutZ(double angle) {
  return core::Quat4(std::cos(angle / 2), 0.0, 0.0, std::sin(angle / 2));
}

/// Demonstration d (1-based) of N samples at t = 0.1 (n + 1) with three frames: 1 and 3 static,
/// 2 moving (a handle turning about z by 1.2 rad); numbers that need all 17 digits.
Demonstration MovingDemo(int d, int N) {
  Demonstration demo;
  demo.t.resize(N);
  demo.pose.resize(N, 7);
  Eigen::MatrixXd track(N, 7);
  for (int n = 0; n < N; ++n) {
    demo.t(n) = 0.1 * (n + 1);
    const double angle = 0.3 * d + 1.2 * n / (N - 1);
    track.row(n) << 0.5 + d / 3.0, -0.8, 0.2 + n / 7.0, AboutZ(angle).transpose();
    demo.pose.row(n) << n / 3.0, 0.1 * d, 1.0 / 7.0, AboutZ(angle / 3.0).transpose();
  }
  core::Pose a, b;
  a.p = Eigen::Vector3d(0.7, -0.2 / 3.0, 0.1 * d);
  a.q = AboutZ(-0.5 * d);  // qz < 0: the sign of a static frame is kept
  b.p = Eigen::Vector3d(1.0 / 3.0, 0.0, 0.9);
  demo.frames = {a, core::Pose::FromVector(track.row(0).transpose()), b};
  demo.frame_tracks = {Eigen::MatrixXd(), track, Eigen::MatrixXd()};
  return demo;
}

void ExpectSameDemonstration(const Demonstration& back, const Demonstration& demo) {
  EXPECT_TRUE(CompareMatrices(back.t, demo.t, 0.0));
  EXPECT_TRUE(CompareMatrices(back.pose, demo.pose, 0.0));
  ASSERT_EQ(back.frames.size(), demo.frames.size());
  for (int j = 0; j < static_cast<int>(demo.frames.size()); ++j) {
    EXPECT_EQ(back.moving(j), demo.moving(j)) << "frame " << j + 1;
    EXPECT_EQ(back.frames[j].p, demo.frames[j].p) << "frame " << j + 1;
    EXPECT_EQ(back.frames[j].q, demo.frames[j].q) << "frame " << j + 1;
    if (demo.moving(j)) {
      EXPECT_TRUE(CompareMatrices(back.frame_tracks[j], demo.frame_tracks[j], 0.0));
    }
  }
}

TEST(MovingFramesTest, FrameAtIsTheTrackOrTheStaticPose) {
  const Demonstration demo = MovingDemo(1, 5);
  EXPECT_FALSE(demo.moving(0));
  EXPECT_TRUE(demo.moving(1));
  EXPECT_FALSE(demo.moving(2));
  EXPECT_FALSE(demo.moving(3));  // beyond the tracks: static
  for (int n = 0; n < 5; ++n) {
    EXPECT_EQ(demo.FrameAt(0, n).p, demo.frames[0].p);
    EXPECT_EQ(demo.FrameAt(1, n).AsVector(), demo.frame_tracks[1].row(n).transpose());
  }
}

TEST(MovingFramesTest, FolderRoundTripIsExact) {
  const std::vector<Demonstration> demos = {MovingDemo(1, 5), MovingDemo(2, 6)};
  const fs::path dir = teleassist::testing::MakeTempDir("moving_round_trip") / "out";
  WriteDemonstrationFolder(dir, demos);
  // frames.csv holds only the static frames (1 and 3), frames_moving.csv one row per sample
  const std::string frames = ReadText(dir / "frames.csv");
  EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), 1 + 2 * 2);
  EXPECT_EQ(frames.find("\n1,2,"), std::string::npos);
  EXPECT_EQ(frames.find("\n2,2,"), std::string::npos);
  const std::string moving = ReadText(dir / kMovingFramesFile);
  EXPECT_EQ(moving.substr(0, kMovingHeader.size()), kMovingHeader);
  EXPECT_EQ(std::count(moving.begin(), moving.end(), '\n'), 1 + 5 + 6);
  const std::vector<Demonstration> back = LoadDemonstrationFolder(dir);
  ASSERT_EQ(back.size(), 2u);
  for (size_t d = 0; d < 2; ++d) ExpectSameDemonstration(back[d], demos[d]);
  // a file list takes a subset, with the moving rows of its own demo
  const std::vector<Demonstration> second =
      LoadDemonstrations({dir / "demo_2.csv"}, dir / "frames.csv");
  ASSERT_EQ(second.size(), 1u);
  ExpectSameDemonstration(second[0], demos[1]);
  // no temporary file left behind
  int files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 4);
}

TEST(MovingFramesTest, StaticOnlyDataWritesNoMovingFile) {
  std::vector<Demonstration> demos = {MovingDemo(1, 4)};
  demos[0].frame_tracks.clear();
  const fs::path dir = teleassist::testing::MakeTempDir("moving_static_only");
  WriteDemonstrationFolder(dir, demos);
  EXPECT_FALSE(fs::exists(dir / kMovingFramesFile));
  const std::vector<Demonstration> back = LoadDemonstrationFolder(dir);
  EXPECT_TRUE(back[0].frame_tracks.empty());
  ExpectSameDemonstration(back[0], demos[0]);
}

TEST(MovingFramesTest, EveryFrameMovingRoundTrips) {
  // only the handle (SelectFrames of the moving frame): frames.csv has no row at all
  std::vector<Demonstration> demos = {MovingDemo(1, 5), MovingDemo(2, 6)};
  for (Demonstration& d : demos) {
    d.frames = {d.frames[1]};
    d.frame_tracks = {d.frame_tracks[1]};
  }
  const fs::path dir = teleassist::testing::MakeTempDir("moving_all") / "out";
  WriteDemonstrationFolder(dir, demos);
  EXPECT_EQ(ReadText(dir / "frames.csv"), kFramesHeader);
  const std::vector<Demonstration> back = LoadDemonstrationFolder(dir);
  ASSERT_EQ(back.size(), 2u);
  for (size_t d = 0; d < 2; ++d) ExpectSameDemonstration(back[d], demos[d]);
  // a demo without rows is still refused, and the moving ids must then be 1..P by themselves
  std::string only_demo_1 = ReadText(dir / kMovingFramesFile);
  only_demo_1 = only_demo_1.substr(0, only_demo_1.find("\n2,"));
  WriteText(dir / kMovingFramesFile, only_demo_1 + "\n");
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(dir); },
      (dir / kMovingFramesFile).string() + ": no rows for demo 2 frame 1 (" +
          (dir / "demo_2.csv").string() + "), which is a moving frame in other demos");
  WriteText(dir / kMovingFramesFile, kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n");
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrations({dir / "demo_1.csv"}, dir / "frames.csv"); },
      (dir / "frames.csv").string() +
          ": no frame rows, and frames_moving.csv has frames 2 (frames are numbered 1..P over "
          "both files)");
}

TEST(MovingFramesTest, TrackQuaternionsAreMadeContinuousAndColumnOrderIsFree) {
  // the second sample written as −q: read back as +q; the first keeps its sign (qw < 0)
  const MovingFramesTable table = ParseMovingFramesCsv(
      "t,qz,qy,qx,qw,z,y,x,frame,demo\n"
      "0.1,0,0,0,-1,3,2,1,2,1\n"
      "0.2,0,0,0,1,6,5,4,2,1\n"
      "0.3,0,0,0.6,-0.8,9,8,7,2,1\n",
      "m.csv");
  ASSERT_EQ(table.tracks.size(), 1u);
  const MovingFramesTable::Track& tr = table.tracks.at(1).at(2);
  Eigen::MatrixXd expected(3, 7);
  expected << 1, 2, 3, -1, 0, 0, 0, 4, 5, 6, -1, 0, 0, 0, 7, 8, 9, -0.8, 0.6, 0, 0;
  EXPECT_TRUE(CompareMatrices(tr.pose, expected, 0.0));
  EXPECT_TRUE(CompareMatrices(tr.t, Eigen::Vector3d(0.1, 0.2, 0.3), 0.0));
  EXPECT_EQ(tr.line, (std::vector<int>{2, 3, 4}));
}

// ------------------------------------------------------------------------------------------------
// every validation error of a moving-frames file

TEST(MovingFramesIoErrorTest, Columns) {
  ExpectMovingError("demo,frame,x,y,z,qw,qx,qy,qz\n1,1,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:1: missing column 't' (a moving-frames file has "
                    "demo,frame,t,x,y,z,qw,qx,qy,qz)");
  ExpectMovingError("# a comment\ndemo,frame,t,x,y,z,qw,qx,qy,qz,scale\n1,1,0,0,0,0,1,0,0,0,1\n",
                    "frames_moving.csv:2: unknown column 'scale' (a moving-frames file has "
                    "demo,frame,t,x,y,z,qw,qx,qy,qz)");
  ExpectMovingError(kMovingHeader, "frames_moving.csv: no frame rows");
}

TEST(MovingFramesIoErrorTest, BadNumbersNameTheLineAndColumn) {
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n1,2,0.2,0,nan,0,1,0,0,0\n",
                    "frames_moving.csv:3: column 'y': not a finite number");
  ExpectMovingError(kMovingHeader + "1,2,inf,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:2: column 't': not a finite number");
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,abc,1,0,0,0\n",
                    "frames_moving.csv:2: column 'z': not a number ('abc')");
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,0,1,0,0\n",
                    "frames_moving.csv:2: has 9 fields, expected 10 as in the header");
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n1,2,0.2,0,0,0,0.5,0,0,0\n",
                    "frames_moving.csv:3: quaternion (qw, qx, qy, qz) has norm 0.5, expected 1 "
                    "(within 0.01)");
}

TEST(MovingFramesIoErrorTest, Ids) {
  ExpectMovingError(kMovingHeader + "1.5,2,0.1,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:2: column 'demo': 1.5 is not a positive integer");
  ExpectMovingError(kMovingHeader + "1,0,0.1,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:2: column 'frame': 0 is not a positive integer");
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n-3,2,0.1,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:3: column 'demo': -3 is not a positive integer");
}

TEST(MovingFramesIoErrorTest, TimesIncreaseWithinADemoAndFrame) {
  // rows of other (demo, frame) pairs in between do not count; the message names both lines
  ExpectMovingError(kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n1,3,0.05,0,0,0,1,0,0,0\n" +
                        "2,2,0.05,0,0,0,1,0,0,0\n1,2,0.1,0,0,0,1,0,0,0\n",
                    "frames_moving.csv:5: demo 1 frame 2: t = 0.1 does not increase (line 2 has "
                    "t = 0.1)");
}

// ------------------------------------------------------------------------------------------------
// matching the moving frames to the demonstrations

/// A folder written from MovingDemo(1, 5) and MovingDemo(2, 6), whose frames_moving.csv is then
/// replaced by `moving` (and frames.csv by `frames` when not empty).
fs::path FolderWith(const std::string& label, const std::string& moving,
                    const std::string& frames = "") {
  const fs::path dir = teleassist::testing::MakeTempDir(label);
  WriteDemonstrationFolder(dir, {MovingDemo(1, 5), MovingDemo(2, 6)});
  WriteText(dir / kMovingFramesFile, moving);
  if (!frames.empty()) WriteText(dir / "frames.csv", frames);
  return dir;
}

/// Rows of frame `frame` of demo `demo` at t = 0.1 (n + 1), n = 0..N−1 (the demos' own times).
std::string TrackRows(int demo, int frame, int N) {
  std::string out;
  for (int n = 0; n < N; ++n) {
    std::ostringstream row;
    row.precision(17);
    row << demo << "," << frame << "," << 0.1 * (n + 1) << ",0,0,0,1,0,0,0\n";
    out += row.str();
  }
  return out;
}

const std::string kStaticRows =
    "1,1,0,0,0,1,0,0,0\n1,3,0,0,0,1,0,0,0\n2,1,0,0,0,1,0,0,0\n2,3,0,0,0,1,0,0,0\n";

TEST(MovingFramesMatchErrorTest, HandWrittenFilesLoad) {
  // the files as a person would write them (times as 0.3, not 0.30000000000000004) load
  const fs::path dir =
      FolderWith("moving_hand",
                 kMovingHeader + "1,2,0.1,0,0,0,1,0,0,0\n" + "1,2,0.2,0,0,0,1,0,0,0\n" +
                     "1,2,0.3,0,0,0,1,0,0,0\n" + "1,2,0.4,0,0,0,1,0,0,0\n" +
                     "1,2,0.5,0,0,0,1,0,0,0\n" + TrackRows(2, 2, 6),
                 kFramesHeader + kStaticRows);
  const std::vector<Demonstration> demos = LoadDemonstrationFolder(dir);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_TRUE(demos[0].moving(1));
  EXPECT_EQ(demos[0].frame_tracks[1].rows(), 5);
  EXPECT_EQ(demos[1].frame_tracks[1].rows(), 6);
}

TEST(MovingFramesMatchErrorTest, TimeNotTheDemonstrationsSample) {
  const std::string rows = "1,2,0.1,0,0,0,1,0,0,0\n1,2,0.25,0,0,0,1,0,0,0\n" +
                           std::string("1,2,0.3,0,0,0,1,0,0,0\n1,2,0.4,0,0,0,1,0,0,0\n") +
                           "1,2,0.5,0,0,0,1,0,0,0\n";
  const fs::path dir = FolderWith("moving_time", kMovingHeader + rows + TrackRows(2, 2, 6));
  ExpectError<core::FileFormatError>([&] { LoadDemonstrationFolder(dir); },
                                     (dir / kMovingFramesFile).string() +
                                         ":3: demo 1 frame 2: t = 0.25 but sample 2 of " +
                                         (dir / "demo_1.csv").string() + " has t = 0.2");
}

TEST(MovingFramesMatchErrorTest, MissingOrExtraSamples) {
  const fs::path dir =
      FolderWith("moving_missing", kMovingHeader + TrackRows(1, 2, 5) + TrackRows(2, 2, 4));
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(dir); },
      (dir / kMovingFramesFile).string() + ":7: demo 2 frame 2 has 4 samples, " +
          (dir / "demo_2.csv").string() + " has 6 (a moving frame needs a row at every sample)");
  const fs::path extra =
      FolderWith("moving_extra", kMovingHeader + TrackRows(1, 2, 6) + TrackRows(2, 2, 6));
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(extra); },
      (extra / kMovingFramesFile).string() + ":2: demo 1 frame 2 has 6 samples, " +
          (extra / "demo_1.csv").string() + " has 5 (a moving frame needs a row at every sample)");
  // a demo without rows for a frame that moves in the others
  const fs::path none = FolderWith("moving_none", kMovingHeader + TrackRows(1, 2, 5));
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(none); },
      (none / kMovingFramesFile).string() + ": no rows for demo 2 frame 2 (" +
          (none / "demo_2.csv").string() + "), which is a moving frame in other demos");
}

TEST(MovingFramesMatchErrorTest, WrongDemoId) {
  // a folder: rows for a demo without a file are an error
  const fs::path dir = FolderWith("moving_demo_id", kMovingHeader + TrackRows(1, 2, 5) +
                                                        TrackRows(2, 2, 6) + TrackRows(3, 2, 2));
  ExpectError<core::FileFormatError>([&] { LoadDemonstrationFolder(dir); },
                                     (dir / kMovingFramesFile).string() +
                                         ":13: moving frames for demo 3 but there is no " +
                                         (dir / "demo_3.csv").string());
  // a list of files ignores the rows of demos it does not ask for
  EXPECT_EQ(LoadDemonstrations({dir / "demo_1.csv"}, dir / "frames.csv").size(), 1u);
}

TEST(MovingFramesMatchErrorTest, FrameBothStaticAndMoving) {
  const fs::path dir =
      FolderWith("moving_both", kMovingHeader + TrackRows(1, 2, 5) + TrackRows(2, 2, 6),
                 kFramesHeader + kStaticRows + "2,2,0,0,0,1,0,0,0\n");
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(dir); },
      (dir / "frames.csv").string() +
          ":6: frame 2 is also a moving frame in frames_moving.csv (a frame is either static, "
          "here, or moving, there)");
}

TEST(MovingFramesMatchErrorTest, FrameNumberingCountsBothFiles) {
  // moving frame 4 beside static 1 and 3: frame 2 is in neither file
  const fs::path dir =
      FolderWith("moving_numbering", kMovingHeader + TrackRows(1, 4, 5) + TrackRows(2, 4, 6),
                 kFramesHeader + kStaticRows);
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(dir); },
      (dir / "frames.csv").string() +
          ":2: demo 1 has frames 1, 3, 4 but no frame 2 (frames are numbered 1..P)");
  // without the moving-frames file, frames.csv alone lacks frame 2
  fs::remove(dir / kMovingFramesFile);
  ExpectError<core::FileFormatError>(
      [&] { LoadDemonstrationFolder(dir); },
      (dir / "frames.csv").string() +
          ":2: demo 1 has frames 1, 3 but no frame 2 (frames are numbered 1..P)");
}

TEST(MovingFramesMatchErrorTest, WriteRefusesInconsistentTracks) {
  const fs::path dir = teleassist::testing::MakeTempDir("moving_write_refuses");
  std::vector<Demonstration> demos = {MovingDemo(1, 5), MovingDemo(2, 6)};
  demos[1].frame_tracks[1].resize(0, 0);  // static in demo 2, moving in demo 1
  ExpectError<std::invalid_argument>(
      [&] { WriteFrames(dir / "frames.csv", demos); },
      "WriteFrames(): frame 2 of demo 2 is static (demo 1: moving), or its track does not have a "
      "pose per sample");
  demos[1] = MovingDemo(2, 6);
  demos[0].frame_tracks[1].conservativeResize(4, 7);  // a pose short
  ExpectError<std::invalid_argument>(
      [&] { WriteFrames(dir / "frames.csv", demos); },
      "WriteFrames(): frame 2 of demo 1 is moving (demo 1: moving), or its track does not have a "
      "pose per sample");
  EXPECT_FALSE(fs::exists(dir / "frames.csv"));
  EXPECT_FALSE(fs::exists(dir / kMovingFramesFile));
}

}  // namespace
}  // namespace teleassist::hsmm
