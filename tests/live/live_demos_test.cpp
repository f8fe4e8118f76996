// `teleassist demos --from <live-run>...`: live runs recorded through the live operator (the
// teleassist-live loop without its window: RunTrial with the LiveOperator moved by the test, the
// recording written as teleassist-live writes it), converted by the real program, learned by
// `teleassist learn`; the samples are the recorded ones; a folder that is not a live run fails
// with its file and problem.
#include <gtest/gtest.h>

#include <fstream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/live/live_operator.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

namespace fs = std::filesystem;

class Forwarding final : public operators::Operator {
 public:
  explicit Forwarding(live::LiveOperator* op) : op_(op) {}
  core::Status Step(const operators::OperatorInput& in, operators::OperatorOutput* out) override {
    return op_->Step(in, out);
  }
  const char* PhaseName(int i) const override { return op_->PhaseName(i); }
  int NumPhases() const override { return op_->NumPhases(); }

 private:
  live::LiveOperator* op_;
};

// a live run of 1.5 s: the person moves the hand by `offset` over the first second and closes
// the gripper at 1 s; the trial folder plus operator.csv (and the trial's own frames.csv)
fs::path RecordLiveRun(const fs::path& dir, const Eigen::Vector3d& offset) {
  experiments::TrialOptions o = experiments::LoadTrialConfig(
      testing::SourceDir() / "configs" / "target_dc.yaml", testing::SourceDir());
  o.quiet = true;
  o.time_limit_s = 1.5;
  o.demonstration_period_s = 0.1;  // the trial's frames.csv, to compare with
  live::LiveOperator op;
  experiments::TrialHooks hooks;
  hooks.make_operator = [&](const core::Pose& X_start) -> std::unique_ptr<operators::Operator> {
    live::LiveOperatorOptions lo;
    lo.capacity_s = o.time_limit_s + 1;
    op.Reset(lo, X_start, 0);
    return std::make_unique<Forwarding>(&op);
  };
  hooks.on_tick = [&](const experiments::TrialTick& tick) {
    op.command()->X_target.p = op.X_start().p + std::min(tick.t, 1.0) * offset;
    op.command()->gripper_closed = tick.t >= 1.0;
    return true;
  };
  experiments::RunTrial(o, dir, hooks);
  op.WriteRecording(dir / "operator.csv");
  return dir;
}

std::string Quote(const fs::path& p) { return testing::ShellQuote(p.string()); }

testing::ShellResult Teleassist(const std::string& args) {
  return testing::RunShell(testing::ShellQuote(TELEASSIST_PROGRAM) + " " + args);
}

TEST(LiveDemosTest, LiveRunsBecomeDemonstrationsThatLearnAccepts) {
  const fs::path dir = testing::MakeTempDir("live_demos");
  const fs::path a = RecordLiveRun(dir / "run_a", Eigen::Vector3d(0.05, -0.08, -0.04));
  const fs::path b = RecordLiveRun(dir / "run_b", Eigen::Vector3d(0.07, -0.06, -0.05));
  const fs::path demos = dir / "demos";
  const testing::ShellResult convert =
      Teleassist("demos --from " + Quote(a) + " " + Quote(b) + " --out " + Quote(demos));
  ASSERT_EQ(convert.code, 0) << convert.err;
  for (const auto& [id, run] : {std::pair{1, a}, std::pair{2, b}}) {
    SCOPED_TRACE(run.string());
    const core::CsvTable recorded = core::ReadCsv(run / "operator.csv");
    const core::CsvTable demo = core::ReadCsv(demos / ("demo_" + std::to_string(id) + ".csv"));
    ASSERT_EQ(demo.columns, recorded.columns);  // t, pose, gripper, mode
    // every 100th control tick (0.1 s at 1 kHz), times from 0.1 s, values as recorded
    ASSERT_EQ(demo.values.rows(), (recorded.values.rows() + 99) / 100);
    for (Eigen::Index k = 0; k < demo.values.rows(); ++k) {
      const Eigen::Index r = 100 * k;
      EXPECT_NEAR(demo.values(k, 0), recorded.values(r, 0) - recorded.values(0, 0) + 0.1, 1e-12);
      for (Eigen::Index c = 1; c < demo.values.cols(); ++c)
        ASSERT_EQ(demo.values(k, c), recorded.values(r, c)) << "row " << k << " column " << c;
    }
    EXPECT_EQ(demo.values(demo.values.rows() - 1, 8), 1.0);  // the gripper closed at 1 s
    // the frames are the run's task frame (the target), as the trial itself wrote it
    const core::CsvTable frames = core::ReadCsv(demos / "frames.csv");
    const core::CsvTable trial_frames = core::ReadCsv(run / "frames.csv");
    ASSERT_EQ(frames.values.rows(), 2);
    for (Eigen::Index c = 1; c < 9; ++c)
      EXPECT_NEAR(frames.values(id - 1, c), trial_frames.values(0, c), 1e-12) << c;
    EXPECT_EQ(frames.values(id - 1, 0), id);
  }
  const testing::ShellResult learn = Teleassist(
      "learn --demos " + Quote(demos) + " --states 2 --seed 1 --out " + Quote(dir / "model.json"));
  EXPECT_EQ(learn.code, 0) << learn.out << learn.err;
  EXPECT_TRUE(fs::exists(dir / "model.json"));
}

TEST(LiveDemosTest, AFolderThatIsNotALiveRunFailsNamingItsFileAndProblem) {
  const fs::path dir = testing::MakeTempDir("live_demos_errors");
  const fs::path out = dir / "demos";
  // no such folder: 66
  testing::ShellResult r =
      Teleassist("demos --from " + Quote(dir / "missing") + " --out " + Quote(out));
  EXPECT_EQ(r.code, 66);
  EXPECT_NE(r.err.find((dir / "missing").string() + ": no such live run folder"), std::string::npos)
      << r.err;
  // a batch trial's folder (no operator.csv): 66, saying what is missing
  const fs::path batch = dir / "batch";
  fs::create_directories(batch);
  std::ofstream(batch / "config.yaml") << "name: x\n";
  r = Teleassist("demos --from " + Quote(batch) + " --out " + Quote(out));
  EXPECT_EQ(r.code, 66);
  EXPECT_NE(r.err.find(batch.string() + ": not a live run folder: no operator.csv"),
            std::string::npos)
      << r.err;
  // a live run whose recording is broken on line 3: 65, file:line and the problem
  const fs::path run = RecordLiveRun(dir / "run", Eigen::Vector3d(0.05, 0, 0));
  const std::string text = core::ReadFile(run / "operator.csv");
  const std::size_t line3 = text.find('\n', text.find('\n') + 1) + 1;
  std::ofstream(run / "operator.csv") << text.substr(0, line3) << "0.002,abc,"
                                      << text.substr(text.find(',', text.find(',', line3) + 1) + 1);
  r = Teleassist("demos --from " + Quote(run) + " --out " + Quote(out));
  EXPECT_EQ(r.code, 65);
  EXPECT_NE(r.err.find((run / "operator.csv").string() + ":3:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "demo_1.csv"));  // nothing written
  // neither a config nor --from: usage, 64
  EXPECT_EQ(Teleassist("demos --out " + Quote(out)).code, 64);
}

}  // namespace
}  // namespace teleassist
