// The reproduce plan (configs/reproduce.yaml): the committed plan loads, its quick narrowing keeps
// what it says, every bad key and value names its place; Table I's metrics on analytic cases.
#include "teleassist/reproduce/reproduce.hpp"

#include <gtest/gtest.h>

#include <fstream>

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
