// The grasp and the release derived from a recording's path (gripper_derivation.hpp): synthetic
// paths with known dwells, the errors, the frames file, and the eight real recordings against
// hand labels.
#include "teleassist/operators/gripper_derivation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "teleassist/core/error.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "testing.hpp"

namespace teleassist::operators {
namespace {

constexpr double kDt = 0.1;  // the recordings' sample period (s)

const Eigen::Vector3d kHandle(0.4, -1.0, 0.25);  // frame 1
const Eigen::Vector3d kCentre(0.575, -1.0, 0.25);
const Eigen::Vector3d kOpen(0.75, -1.0, 0.25);  // frame 2: half a turn of radius 0.175 m

// A valve recording built from segments: each holds or moves the hand linearly (or on the arc)
// for a number of samples.
class PathBuilder {
 public:
  explicit PathBuilder(const Eigen::Vector3d& start) : p_(start) { Add(p_); }
  PathBuilder& MoveTo(const Eigen::Vector3d& to, int samples) {
    const Eigen::Vector3d from = p_;
    for (int k = 1; k <= samples; ++k) Add(from + (to - from) * k / static_cast<double>(samples));
    return *this;
  }
  PathBuilder& Hold(int samples) {
    for (int k = 0; k < samples; ++k) Add(p_);
    return *this;
  }
  // on the arc below the axis from the handle (fraction 0) toward the open pose (1)
  PathBuilder& TurnTo(double fraction, int samples) {
    const double from = turned_;
    for (int k = 1; k <= samples; ++k) {
      turned_ = from + (fraction - from) * k / static_cast<double>(samples);
      const double a = std::numbers::pi * (1.0 - turned_);
      Add(kCentre + 0.175 * Eigen::Vector3d(std::cos(a), 0.0, -std::sin(a)));
    }
    return *this;
  }
  Recording Build() const { return r_; }

 private:
  void Add(const Eigen::Vector3d& p) {
    p_ = p;
    r_.t.push_back(kDt * static_cast<double>(r_.t.size() + 1));
    core::Pose X;
    X.p = p;
    r_.pose.push_back(X);
  }
  Eigen::Vector3d p_;
  double turned_ = 0.0;
  Recording r_{"synthetic.csv", {}, {}, {}, {}};
};

// approach 3 s, rest at the handle 1 s, turn 3 s, rest at the open pose 1 s, leave 2 s
Recording Demonstration() {
  return PathBuilder(kHandle + Eigen::Vector3d(0.0, 0.3, 0.0))
      .MoveTo(kHandle, 30)  // samples 1..30: t = 0.2 .. 3.1, at the handle from t = 3.1
      .Hold(10)             // samples 31..40: t = 3.2 .. 4.1
      .TurnTo(1.0, 30)      // samples 41..70: at the open pose from t = 7.1
      .Hold(10)             // samples 71..80: t = 7.2 .. 8.1
      .MoveTo(kOpen + Eigen::Vector3d(0.0, 0.3, 0.0), 20)
      .Build();
}

std::string ErrorOf(const Recording& r, const GripperDerivation& o = {}) {
  try {
    DeriveGrip(r, kHandle, kOpen, o);
  } catch (const core::FileFormatError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError);
    return e.what();
  }
  ADD_FAILURE() << "expected a FileFormatError";
  return "";
}

TEST(DeriveGrip, ClosesWhereTheHandArrivesAtTheHandleAndOpensWhereItLeavesTheOpenPose) {
  const Recording r = Demonstration();
  const DerivedGrip g = DeriveGrip(r, kHandle, kOpen);
  // sample 30 (t = 3.1) is the first at the handle, but its central-difference speed still sees
  // the approach (0.01 m over 0.2 s = 5 cm/s); sample 31 (t = 3.2) is the first at rest
  EXPECT_EQ(g.close_index, 31);
  EXPECT_DOUBLE_EQ(g.close_t, r.t[31]);
  // sample 80 (t = 8.1) is the last at the open pose, but its speed sees the departure; 79 is
  // the last at rest
  EXPECT_EQ(g.open_index, 79);
  EXPECT_DOUBLE_EQ(g.open_t, r.t[79]);
}

TEST(DeriveGrip, ARestTooShortOrAwayFromTheFramesIsNeitherGraspNorRelease) {
  // a 0.2 s pause 1 cm from the handle on the approach, and a 1 s rest in the middle of the turn
  // (the real demonstration 1 has one, 24 cm from the handle)
  const Recording r = PathBuilder(kHandle + Eigen::Vector3d(0.0, 0.3, 0.0))
                          .MoveTo(kHandle + Eigen::Vector3d(0.0, 0.01, 0.0), 29)
                          .Hold(2)
                          .MoveTo(kHandle, 1)
                          .Hold(10)
                          .TurnTo(0.5, 15)
                          .Hold(10)
                          .TurnTo(1.0, 15)
                          .Hold(10)
                          .MoveTo(kOpen + Eigen::Vector3d(0.0, 0.3, 0.0), 20)
                          .Build();
  const DerivedGrip g = DeriveGrip(r, kHandle, kOpen);
  // of the pause (samples 29..31) only sample 30 is slow (its neighbours are 1 cm apart from
  // 29 and 31 on): no dwell; the rest at the handle starts at sample 33
  EXPECT_EQ(g.close_index, 33);
  // the mid-turn rest is 25 cm from both frames: the release is the end of the open-pose rest
  EXPECT_EQ(g.open_index, static_cast<int>(r.t.size()) - 22);
}

TEST(DeriveGrip, OpensAtTheEndOfTheLastRestAtTheOpenPose) {
  // the hand rests at the open pose, nudges 1.5 cm away (within the distance) and rests again
  const Recording r = PathBuilder(kHandle + Eigen::Vector3d(0.0, 0.3, 0.0))
                          .MoveTo(kHandle, 30)
                          .Hold(10)
                          .TurnTo(1.0, 30)
                          .Hold(10)
                          .MoveTo(kOpen + Eigen::Vector3d(0.0, 0.015, 0.0), 1)
                          .Hold(10)
                          .MoveTo(kOpen + Eigen::Vector3d(0.0, 0.3, 0.0), 20)
                          .Build();
  const DerivedGrip g = DeriveGrip(r, kHandle, kOpen);
  EXPECT_EQ(g.open_index, 90);  // 70 + 10 held + 1 nudge + 10 held − the departing sample
}

TEST(DeriveGrip, ThresholdsAreTheOptions) {
  const Recording r = Demonstration();
  GripperDerivation o;
  o.dwell_s = 1.0;  // the rests last 0.8 s between their first and last slow samples
  EXPECT_NE(ErrorOf(r, o).find("never dwells at the handle"), std::string::npos);
  o = GripperDerivation{};
  o.speed_m_s = 0.06;  // the approach's 5 cm/s now counts as slow: the dwell starts at sample 30
  EXPECT_EQ(DeriveGrip(r, kHandle, kOpen, o).close_index, 30);
  o = GripperDerivation{};
  o.distance_m = 0.001;
  EXPECT_EQ(DeriveGrip(r, kHandle, kOpen, o).close_index, 31);
  o.speed_m_s = 0.0;
  EXPECT_THROW(DeriveGrip(r, kHandle, kOpen, o), std::invalid_argument);
}

TEST(DeriveGrip, NamesWhatIsMissingWithTheClosestApproach) {
  // the hand stops 5 cm short of the handle
  const Recording short_of_handle = PathBuilder(kHandle + Eigen::Vector3d(0.0, 0.3, 0.0))
                                        .MoveTo(kHandle + Eigen::Vector3d(0.0, 0.05, 0.0), 30)
                                        .Hold(20)
                                        .Build();
  const std::string e = ErrorOf(short_of_handle);
  EXPECT_NE(e.find("synthetic.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot derive the grasp"), std::string::npos) << e;
  const std::size_t closest = e.find("closest approach ");
  ASSERT_NE(closest, std::string::npos) << e;
  EXPECT_NEAR(std::stod(e.substr(closest + 17)), 0.05, 1e-12) << e;
  // grasped, but the turn stops half-way
  const Recording stuck =
      PathBuilder(kHandle + Eigen::Vector3d(0.0, 0.3, 0.0)).MoveTo(kHandle, 30).Hold(10).Build();
  const std::string f = ErrorOf(stuck);
  EXPECT_NE(f.find("cannot derive the release"), std::string::npos) << f;
  EXPECT_NE(f.find("after the grasp at t = 3.2 s"), std::string::npos) << f;
}

TEST(DeriveGripper, ClosesTheColumnFromTheGraspToTheReleaseInclusive) {
  Recording r = Demonstration();
  const DerivedGrip g = DeriveGripper(&r, kHandle, kOpen);
  ASSERT_EQ(r.gripper.size(), r.t.size());
  for (int i = 0; i < static_cast<int>(r.t.size()); ++i) {
    EXPECT_EQ(r.gripper[static_cast<std::size_t>(i)], i >= g.close_index && i <= g.open_index)
        << "sample " << i;
  }
}

TEST(DemoIndexFromName, ReadsDemoN) {
  EXPECT_EQ(DemoIndexFromName("data/baxter_valve/demo_3.csv"), 3);
  EXPECT_EQ(DemoIndexFromName("demo_12.csv"), 12);
  EXPECT_EQ(DemoIndexFromName("demo_03.csv"), 0);
  EXPECT_EQ(DemoIndexFromName("demo_.csv"), 0);
  EXPECT_EQ(DemoIndexFromName("demo_3.txt"), 0);
  EXPECT_EQ(DemoIndexFromName("run_3.csv"), 0);
}

std::filesystem::path WriteFile(const std::filesystem::path& dir, const std::string& name,
                                const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(ReadRecordingFrames, ReadsTheTwoFramesOfOneDemonstrationAndNamesWhatIsMissing) {
  const std::filesystem::path dir = testing::MakeTempDir("frames");
  const std::filesystem::path f = WriteFile(dir, "frames.csv",
                                            "demo,frame,x,y,z,qw,qx,qy,qz\n"
                                            "1,1,0.1,0.2,0.3,2,0,0,0\n"
                                            "1,2,0.4,0.5,0.6,1,0,0,0\n"
                                            "2,1,0.7,0.8,0.9,1,0,0,0\n");
  const RecordingFrames frames = ReadRecordingFrames(f, 1);
  EXPECT_TRUE(frames.handle.p.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(frames.handle.q.isApprox(core::Quat4(1, 0, 0, 0)));  // normalised
  EXPECT_TRUE(frames.open.p.isApprox(Eigen::Vector3d(0.4, 0.5, 0.6)));
  try {
    ReadRecordingFrames(f, 2);
    ADD_FAILURE() << "demo 2 has no frame 2";
  } catch (const core::FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("demonstration 2 has no frame 2"), std::string::npos)
        << e.what();
  }
  const std::filesystem::path bad =
      WriteFile(dir, "bad.csv", "demo,frame,x,y,z,qw,qx,qy\n1,1,0,0,0,1,0,0\n");
  EXPECT_THROW(ReadRecordingFrames(bad, 1), core::FileFormatError);
  EXPECT_THROW(ReadRecordingFrames(dir / "none.csv", 1), core::MissingInputError);
}

TEST(LoadRecording, DerivesOnlyWhenAskedAndTheFileHasNoGripperColumn) {
  RecordedOptions o;
  o.file = testing::ValveDataDir() / "demo_3.csv";
  EXPECT_TRUE(LoadRecording(o).gripper.empty());  // gripper: column, and the file has none
  o.derive_gripper = true;
  DerivedGrip g;
  const Recording r = LoadRecording(o, &g);
  ASSERT_EQ(r.gripper.size(), r.t.size());
  EXPECT_GT(g.close_index, 0);
  EXPECT_TRUE(r.gripper[static_cast<std::size_t>(g.close_index)]);
  // a gripper column wins over the derivation
  const std::filesystem::path dir = testing::MakeTempDir("load_recording");
  o.file = WriteFile(dir, "demo_1.csv",
                     "t,x,y,z,qw,qx,qy,qz,gripper\n0,0,0,0,1,0,0,0,1\n1,0,0,0,1,0,0,0,0\n");
  const Recording with_column = LoadRecording(o, &g);
  EXPECT_EQ(with_column.gripper, (std::vector<bool>{true, false}));
  EXPECT_EQ(g.close_index, -1);
  // without a column: which demonstration? the name says none
  o.file = WriteFile(dir, "walk.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n");
  try {
    LoadRecording(o);
    ADD_FAILURE() << "expected a FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("walk.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("operator.recorded.demo"), std::string::npos);
  }
}

// The eight real recordings: the derived times against labels read by eye from the path (the
// first sample where the hand has come to rest at the handle; the last before it leaves the open
// pose, docs/FORMATS.md), and what must hold at them.
TEST(DeriveGrip, TheRealRecordingsCloseAtTheHandleAndOpenAtTheOpenPose) {
  const double labelled_close[8] = {5.1, 5.5, 7.3, 7.3, 7.3, 5.7, 7.3, 8.0};
  const double labelled_open[8] = {14.3, 14.3, 14.4, 13.8, 14.6, 13.7, 14.4, 13.3};
  for (int k = 1; k <= 8; ++k) {
    SCOPED_TRACE("demo " + std::to_string(k));
    const Recording r =
        ReadRecording(testing::ValveDataDir() / ("demo_" + std::to_string(k) + ".csv"));
    const RecordingFrames f = ReadRecordingFrames(testing::ValveDataDir() / "frames.csv", k);
    const DerivedGrip g = DeriveGrip(r, f.handle.p, f.open.p);
    const auto at = [&](int i) { return r.pose[static_cast<std::size_t>(i)].p; };
    std::printf(
        "demo %d: gripper closes at %.1f s (%.1f cm from frame 1), opens at %.1f s (%.1f cm "
        "from frame 2), held %.1f s\n",
        k, g.close_t, 100 * (at(g.close_index) - f.handle.p).norm(), g.open_t,
        100 * (at(g.open_index) - f.open.p).norm(), g.open_t - g.close_t);
    // within two samples of the labels
    EXPECT_NEAR(g.close_t, labelled_close[k - 1], 0.25);
    EXPECT_NEAR(g.open_t, labelled_open[k - 1], 0.25);
    EXPECT_LE((at(g.close_index) - f.handle.p).norm(), 0.02);
    EXPECT_LE((at(g.open_index) - f.open.p).norm(), 0.02);
    // the hand has not left the handle before the grasp (0.3 s before it, it was within 3 cm
    // already), and 0.8 s after the release it has left the open pose
    EXPECT_LE((at(g.close_index - 3) - f.handle.p).norm(), 0.03);
    EXPECT_GT((at(g.open_index + 8) - f.open.p).norm(), 0.02);
  }
}

}  // namespace
}  // namespace teleassist::operators
