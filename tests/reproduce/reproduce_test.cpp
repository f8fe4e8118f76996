// The reproduce plan (configs/reproduce.yaml): the committed plan loads, its quick narrowing keeps
// what it says, every bad key and value names its place; Table I's metrics on analytic cases.
#include "teleassist/reproduce/reproduce.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "report.hpp"
#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

TEST(ReproduceOptions, CommittedPlanIsThePapersProtocol) {
  const fs::path file = testing::SourceDir() / "configs" / "reproduce.yaml";
  const ReproduceOptions full = LoadReproduceOptions(file, false);
  ASSERT_EQ(full.tasks.size(), 2u);
  EXPECT_EQ(full.modes, (std::vector<std::string>{"dc", "sc", "ac", "vfc"}));
  const TaskPlan& valve = full.tasks[1];
  EXPECT_EQ(valve.name, "valve");
  EXPECT_EQ(valve.train, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(valve.test, (std::vector<int>{7, 8}));
  ASSERT_EQ(valve.models.size(), 3u);
  EXPECT_EQ(valve.models[0].states, 7);  // the paper's K, frames and product
  EXPECT_EQ(valve.models[0].frames, (std::vector<std::string>{"handle_initial", "open"}));
  EXPECT_EQ(valve.models[0].weighting, hsmm::FrameWeighting::kProduct);
  EXPECT_TRUE(valve.models[1].frames.empty());  // every recorded frame, relevance-weighted
  EXPECT_EQ(valve.models[1].weighting, hsmm::FrameWeighting::kRelevance);
  EXPECT_EQ(valve.models[2].weighting, hsmm::FrameWeighting::kProduct);
  EXPECT_EQ(full.tasks[0].models[0].states, 2);
  EXPECT_EQ(full.real_valve_trial_config.filename(), "replay_real_demo.yaml");
  EXPECT_TRUE(fs::exists(full.real_valve_trial_config));
  EXPECT_EQ(full.table2.repeats, 5);
  EXPECT_DOUBLE_EQ(full.table2.delay_s, 1.0);
  // Table II over a population: 20 operators of each family (issue 20's >= 20 x 5)
  EXPECT_TRUE(full.table2.population.enabled);
  EXPECT_EQ(full.table2.population.size, 20);
  EXPECT_EQ(full.table2.families, (std::vector<operators::Family>{operators::Family::kAccepting,
                                                                  operators::Family::kInsisting}));
  // the quick plan keeps the listed variants and fewer repeats
  const ReproduceOptions quick = LoadReproduceOptions(file, true);
  ASSERT_EQ(quick.tasks[1].models.size(), 1u);
  EXPECT_EQ(quick.tasks[1].models[0].name, "testbed");
  EXPECT_EQ(quick.table2.repeats, 2);
  EXPECT_EQ(quick.table2.population.size, 4);
}

std::string ErrorOf(const std::string& text) {
  const fs::path dir = testing::MakeTempDir("reproduce_options");
  const fs::path file = dir / "plan.yaml";
  std::ofstream(file) << text;
  std::ofstream(dir / "demos.yaml") << "configurations: [{kind: target}]\n";
  try {
    LoadReproduceOptions(file, false);
  } catch (const core::Error& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kDataError) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

TEST(ReproduceOptions, EveryBadKeyAndValueNamesItsPlace) {
  const std::string task =
      "tasks:\n  - {name: target, demos: demos.yaml, train: [1], test: [2], models: [{name: a, "
      "states: 2}]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"modes: [sc, dc]\n" + task, "plan.yaml:1:8: modes: the modes must start with dc"},
      {"modes: [dc, fast]\n" + task, "plan.yaml:1:13: modes[1]: unknown assistance mode 'fast'"},
      {"modes: [dc]\ntaks: []\n", "unknown key 'taks'"},
      {"modes: [dc]\ntasks:\n  - {name: screw}\n", "tasks[0].name: unknown task 'screw'"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: none.yaml}\n",
       "tasks[0].demos: no such file"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: demos.yaml, train: [1, 2], test: [2], "
       "models: [{name: a, states: 2}]}\n",
       "tasks[0].test: configuration 2 is also in train"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: demos.yaml, train: [0], test: [2], "
       "models: []}\n",
       "tasks[0].train[0]: configuration numbers start at 1"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: demos.yaml, train: [1], test: [2], "
       "models: [{name: a, states: 0}]}\n",
       "tasks[0].models[0].states: must be >= 1"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: demos.yaml, train: [1], test: [2], "
       "models: [{name: a, states: 2, frames: [target, target]}]}\n",
       "tasks[0].models[0].frames[1]: frame 'target' is listed twice"},
      {"modes: [dc]\ntasks:\n  - {name: target, demos: demos.yaml, train: [1], test: [2], "
       "models: [{name: a, states: 2, frame_weighting: sum}]}\n",
       "tasks[0].models[0].frame_weighting: expected product or relevance, got 'sum'"},
      {"modes: [dc]\n" + task + "table2: {repeats: 0}\n", "table2.repeats: must be >= 1"},
      {"modes: [dc]\n" + task + "video: {width: 321}\n", "video: width and height must be even"},
      {"modes: [dc]\n" + task + "real_valve_data: {folder: ., trial_config: none.yaml}\n",
       "real_valve_data.trial_config: no such file"},
      {"modes: [dc]\n" + task + "table2: {population: {size: 3, member: 1}}\n",
       "table2.population.member: Table II runs every member"},
      {"modes: [dc]\n" + task + "table2: {population: {size: 0}}\n",
       "table2.population.size: must be >= 1"},
      {"modes: [dc]\n" + task + "table2: {families: [accepting, stubborn]}\n",
       "table2.families[1]: unknown family 'stubborn'"},
      {"modes: [dc]\n" + task + "table2: {families: [insisting, insisting]}\n",
       "table2.families[1]: listed twice"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = ErrorOf(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "plan:\n"
        << text << "message: " << message << "\nexpected to contain: " << expected;
  }
}

TEST(ReproduceOptions, MissingPlanIsMissingInput) {
  try {
    LoadReproduceOptions("/nonexistent/plan.yaml", true);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kNoInput);
  }
}

TEST(ReproduceMetrics, PathErrorIsTheMeanSquaredDistanceOverTheCommonSamples) {
  Eigen::MatrixX3d a(3, 3), b(2, 3);
  a << 0, 0, 0, 1, 0, 0, 5, 5, 5;  // the third sample has no partner: not counted
  b << 0, 0, 2, 1, 3, 4;
  EXPECT_DOUBLE_EQ(MeanSquaredPathError(a, b), (4.0 + 25.0) / 2.0);
  EXPECT_DOUBLE_EQ(MeanSquaredPathError(b, a), (4.0 + 25.0) / 2.0);
  EXPECT_DOUBLE_EQ(MeanSquaredPathError(a, a), 0.0);
  // the end point: the last rows of each, whatever their lengths
  EXPECT_DOUBLE_EQ(SquaredEndPointError(a, b), 16.0 + 4.0 + 1.0);
}

// 10 Hz samples over 10 s, the hand at x = k mm (so that any path is easy to write down)
hsmm::Demonstration TenSeconds() {
  hsmm::Demonstration c;
  c.source = "synthetic";
  const int n = 100;
  c.t.resize(n);
  c.pose.setZero(n, 7);
  for (int k = 0; k < n; ++k) {
    c.t(k) = 0.1 * k;
    c.pose(k, 3) = 1.0;
  }
  return c;
}

TEST(ReproduceSegments, BoundsFollowTheGripperColumn) {
  hsmm::Demonstration c = TenSeconds();
  c.gripper.setZero(100);
  c.gripper.segment(30, 40).setOnes();  // closed from 3.0 s to 6.9 s
  const std::optional<SegmentBounds> b = ValveSegments(c, 0.5);
  ASSERT_TRUE(b.has_value());
  // reach until 2.5 s, grasp 2.5–3.5 s, turn to the first open sample (7.0 s), retreat after
  EXPECT_EQ(*b, (SegmentBounds{0, 25, 35, 70, 100}));
  c.gripper.setZero(100);
  EXPECT_FALSE(ValveSegments(c, 0.5).has_value());  // never closes: no segments
}

TEST(ReproduceSegments, WithoutAGripperColumnTheGraspIsDerivedFromTheDwells) {
  // at rest at the handle (frame 1, x = 0.3) from 2 to 3 s, at the open pose (frame 2, y = 0.3)
  // from 6 to 7 s, moving at 10 cm/s between and after
  hsmm::Demonstration c = TenSeconds();
  c.frames = {core::Pose{}, core::Pose{}};
  c.frames[0].p = Eigen::Vector3d(0.3, 0.0, 0.0);
  c.frames[1].p = Eigen::Vector3d(0.3, 0.3, 0.0);
  for (int k = 0; k < 100; ++k) {
    const double t = c.t(k);
    Eigen::Vector3d p;
    if (t < 2.0)
      p << 0.3 - 0.1 * (2.0 - t), 0.0, 0.0;
    else if (t <= 3.0)
      p << 0.3, 0.0, 0.0;
    else if (t < 6.0)
      p << 0.3, 0.1 * (t - 3.0), 0.0;
    else if (t <= 7.0)
      p << 0.3, 0.3, 0.0;
    else
      p << 0.3, 0.3, 0.1 * (t - 7.0);
    c.pose.row(k).head<3>() = p.transpose();
  }
  const std::optional<SegmentBounds> b = ValveSegments(c, 0.5);
  ASSERT_TRUE(b.has_value());
  // the speed is the central difference (operators/gripper_derivation.hpp): the first sample at
  // rest at the handle is 2.1 s (2.0 s still has the arriving neighbour), the last at the open pose
  // 6.9 s; so reach to 1.6 s, grasp 1.6–2.6 s, turn to 6.9 s, retreat from 7.0 s
  EXPECT_EQ(*b, (SegmentBounds{0, 16, 26, 70, 100}));
}

TEST(ReproduceSegments, ErrorsAreThePathErrorOfEachSegment) {
  const SegmentBounds b{0, 2, 3, 7, 10};
  Eigen::MatrixX3d goal = Eigen::MatrixX3d::Zero(10, 3), path = goal;
  const double offset[4] = {1.0, 2.0, 3.0, 4.0};
  for (int s = 0; s < 4; ++s) {
    for (Eigen::Index k = b[s]; k < b[s + 1]; ++k) path(k, 1) = offset[s];
  }
  const std::array<double, 4> e = SegmentErrors(path, goal, b);
  double weighted = 0.0;
  for (int s = 0; s < 4; ++s) {
    EXPECT_DOUBLE_EQ(e[s], offset[s] * offset[s]);
    weighted += e[s] * static_cast<double>(b[s + 1] - b[s]);
  }
  // the segments partition the samples: their length-weighted mean is the whole path's error
  EXPECT_DOUBLE_EQ(weighted / 10.0, MeanSquaredPathError(path, goal));
  // a path that ends in the turn: the retreat has no common samples
  const std::array<double, 4> short_path = SegmentErrors(path.topRows(5), goal, b);
  EXPECT_DOUBLE_EQ(short_path[2], 9.0);
  EXPECT_TRUE(std::isnan(short_path[3]));
}

TEST(ReproduceSegments, TableGivesEachSegmentsMeanAndItsRatioToDirectControl) {
  ErrorMap errors;
  PairResult dc1, dc2, sc1, sc2;
  dc1.segment_cm2 = {1.0, 2.0, 4.0, NAN};
  dc2.segment_cm2 = {3.0, 2.0, 4.0, 8.0};
  sc1.segment_cm2 = {2.0, 1.0, 1.0, 1.0};
  sc2.segment_cm2 = {2.0, 1.0, 3.0, 3.0};
  errors[{"-", "dc", true}] = {{{7, 1}, dc1}, {{7, 2}, dc2}};
  errors[{"m", "sc", true}] = {{{7, 1}, sc1}, {{7, 2}, sc2}};
  LearnedModel model;
  model.variant.name = "m";
  std::ostringstream md, csv;
  Table1Segments("valve", "offline", {model}, {"dc", "sc"}, errors, 1, md, csv);
  const std::string rows = csv.str();
  // reach: mean 2 against DC's 2; turn: 2 against 4; retreat: SC's mean over both pairs (2), the
  // ratio over the one pair DC has (3 / 8)
  EXPECT_NE(rows.find("offline,-,dc,reach,2,2,1,,\n"), std::string::npos) << rows;
  EXPECT_NE(rows.find("offline,m,sc,reach,2,2,1,"), std::string::npos) << rows;
  EXPECT_NE(rows.find("offline,m,sc,turn,2,2,0.5,"), std::string::npos) << rows;
  EXPECT_NE(rows.find("offline,m,sc,retreat,2,2,0.375,"), std::string::npos) << rows;
  EXPECT_NE(md.str().find("| - | dc |"), std::string::npos);
  EXPECT_NE(md.str().find("| m | sc |"), std::string::npos);
}

TEST(ReproduceMetrics, SummaryIsTheMeanAndTheSampleStandardDeviation) {
  const Stat s = Summarise({1.0, 2.0, 3.0, 6.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt((4.0 + 1.0 + 0.0 + 9.0) / 3.0));
  EXPECT_EQ(Summarise({}).n, 0);
  EXPECT_DOUBLE_EQ(Summarise({2.5}).std, 0.0);
}

}  // namespace
}  // namespace teleassist::reproduce
