// The sweep, report and regress commands run as a user would (the built program, real short
// trials): interruption and SIGKILL keep every finished trial and leave no half-written one, resume
// reruns only the unfinished, shards merge, report refuses missing trials, regress catches a
// perturbed tracker gain, and trials that cannot write their outputs (a full disk) exit 74.
#include "sweep_cli.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist {
namespace {

/// Every folder named by an ID is a complete trial: the trial's files and run.json.
void ExpectOnlyCompleteResults(const fs::path& out) {
  for (const std::string& id : Scan(out).results) {
    for (const char* file : {"metrics.json", "trajectory.csv", "events.csv", "config.yaml",
                             "manifest.json", "run.json", "trial.log"}) {
      EXPECT_TRUE(fs::is_regular_file(out / id / file)) << id << "/" << file;
    }
  }
}

int CsvRows(const fs::path& file) {
  std::ifstream in(file);
  int n = -1;  // the header
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

TEST(SweepCli, DryRunListsTheIdsAndWritesNothing) {
  const fs::path out = teleassist::testing::MakeTempDir("sweep_dry") / "out";
  const RunResult r = RunCli({"sweep", (Data() / "golden.yaml").string(), "--dry-run", "--shard",
                              "2/3", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const sweep::Sweep s = sweep::LoadSweep(Data() / "golden.yaml", teleassist::testing::SourceDir());
  for (const sweep::SweepTrial& t : s.trials) {
    EXPECT_EQ(Contains(r.out, t.id), t.index % 3 == 1) << t.index << "\n" << r.out;
  }
  EXPECT_TRUE(Contains(r.out, "uplink.delay_s=0.25  downlink.delay_s=0.25  assistance.mode=dc"))
      << r.out;
  EXPECT_TRUE(Contains(r.out, "12 trials, 4 in shard 2/3")) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCli, InterruptKeepsFinishedTrialsResumeRunsTheRestReportRefusesMissing) {
  const fs::path dir = teleassist::testing::MakeTempDir("sweep_int");
  const fs::path out = dir / "out";
  const pid_t pid =
      Spawn({"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "-j", "1"}, dir);
  ASSERT_TRUE(WaitFor([&] { return CountComplete(out) >= 1; }));
  ::kill(pid, SIGINT);
  EXPECT_EQ(WaitExit(pid), 130) << core::ReadFile(dir / "bg.err");
  EXPECT_TRUE(Contains(core::ReadFile(dir / "bg.err"), "sweep interrupted"));
  const int kept = CountComplete(out);
  ASSERT_GE(kept, 1);
  EXPECT_TRUE(Scan(out).tmp.empty()) << "an interrupted sweep removes its unfinished folders";
  EXPECT_EQ(static_cast<int>(Scan(out).results.size()), kept);
  ExpectOnlyCompleteResults(out);
  const std::string first = Scan(out).results.front();
  const ino_t first_inode = Inode(out / first / "metrics.json");

  if (kept < 4) {
    RunResult r = RunCli({"report", out.string()});
    EXPECT_EQ(r.code, 66) << r.err;
    EXPECT_TRUE(Contains(r.err, std::to_string(4 - kept) + " of 4 trials missing")) << r.err;
    const nlohmann::json manifest = nlohmann::json::parse(core::ReadFile(out / "sweep.json"));
    for (const nlohmann::json& t : manifest["trials"]) {
      const std::string id = t["id"];
      EXPECT_EQ(Contains(r.err, id), !fs::exists(out / id / "metrics.json")) << id << r.err;
    }
    r = RunCli({"report", out.string(), "--allow-missing", "--no-plots"});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(CsvRows(out / "summary.csv"), kept);
  }
  // without --resume the complete trials are refused
  RunResult r =
      RunCli({"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 64) << r.err;
  EXPECT_TRUE(Contains(r.err, "--resume")) << r.err;

  r = RunCli(
      {"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "--resume", "-j", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, std::to_string(4 - kept) + " ran, " + std::to_string(kept) +
                                  " skipped (complete), 0 failed"))
      << r.out;
  EXPECT_TRUE(Contains(r.err, "4/4") ||
              Contains(r.err, std::to_string(4 - kept) + "/" + std::to_string(4 - kept) + " done"))
      << r.err;
  EXPECT_EQ(Inode(out / first / "metrics.json"), first_inode) << "a finished trial was rerun";
  EXPECT_EQ(CountComplete(out), 4);
  ExpectOnlyCompleteResults(out);

  r = RunCli({"report", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CsvRows(out / "summary.csv"), 4);
  const std::string csv = core::ReadFile(out / "summary.csv");
  EXPECT_EQ(csv.rfind("index,id,seed,complete,success,completion_time_s", 0), 0u) << csv;
  EXPECT_TRUE(Contains(core::ReadFile(out / "summary.md"), "| 4 | 4/4 |"))
      << core::ReadFile(out / "summary.md");  // one group (seed only), all four succeed by 8 s
}

TEST(SweepCli, SigkillMidTrialKeepsFinishedTrialsAndResumes) {
  const fs::path dir = teleassist::testing::MakeTempDir("sweep_kill");
  const fs::path out = dir / "out";
  const pid_t pid = Spawn(
      {"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "-j", "1", "--quiet"}, dir);
  // one trial finished and the next one running (its folder has its log)
  ASSERT_TRUE(WaitFor([&] {
    if (CountComplete(out) < 1) return false;
    for (const std::string& t : Scan(out).tmp) {
      if (fs::exists(out / t / "trial.log")) return true;
    }
    return false;
  }));
  std::this_thread::sleep_for(200ms);  // mid-trial
  ::kill(pid, SIGKILL);
  EXPECT_EQ(WaitExit(pid), 128 + SIGKILL);
  const int kept = CountComplete(out);
  const Folders left = Scan(out);
  ASSERT_GE(kept, 1);
  EXPECT_EQ(static_cast<int>(left.results.size()), kept) << "a result folder without metrics";
  ExpectOnlyCompleteResults(out);
  std::vector<std::pair<std::string, ino_t>> inodes;
  for (const std::string& id : left.results)
    inodes.emplace_back(id, Inode(out / id / "metrics.json"));
  // the killed sweep's worker died with it (PR_SET_PDEATHSIG): no process still writes there
  EXPECT_TRUE(WaitFor([&] { return WorkerPids(out).empty(); }, 10s))
      << "a worker outlived the killed sweep";
  const RunResult report = RunCli({"report", out.string(), "--no-plots"});
  EXPECT_EQ(report.code, kept < 4 ? 66 : 0) << report.err;

  const RunResult r = RunCli(
      {"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "--resume", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(
      Contains(r.out, std::to_string(4 - kept) + " ran, " + std::to_string(kept) + " skipped"))
      << r.out;
  for (const auto& [id, inode] : inodes) EXPECT_EQ(Inode(out / id / "metrics.json"), inode) << id;
  EXPECT_EQ(CountComplete(out), 4);
  EXPECT_TRUE(Scan(out).tmp.empty()) << "resume removes the killed run's unfinished folder";
  ExpectOnlyCompleteResults(out);
}

TEST(SweepCli, ShardsShareAFolderAndMerge) {
  const fs::path out = teleassist::testing::MakeTempDir("sweep_shards") / "out";
  std::set<std::string> ran;
  for (const char* shard : {"2/2", "1/2"}) {
    const RunResult r = RunCli({"sweep", (Data() / "quick.yaml").string(), "--out", out.string(),
                                "--shard", shard, "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(Contains(r.out, "2 trials in shard " + std::string(shard) + ": 2 ran, 0 skipped"))
        << r.out;
  }
  const RunResult r = RunCli({"report", out.string(), "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CsvRows(out / "summary.csv"), 4);
  // trial i ran in shard (i mod 2) + 1: its run.json says which index it is
  for (const std::string& id : Scan(out).results) {
    const nlohmann::json run = nlohmann::json::parse(core::ReadFile(out / id / "run.json"));
    EXPECT_EQ(run["exit_code"], 0);
    EXPECT_EQ(run["id"], id);
  }
}

/// Entries of `dir` whose name starts with `prefix`.
std::vector<std::string> Named(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  return names;
}

// issue 21 items 8 and 10: a failed `trial --out X` leaves nothing at X; a sweep whose trials all
// fail on I/O exits 74 like them, and a resume that succeeds removes their failure logs
TEST(SweepCli, FullDiskTrialLeavesNothingSweepExits74ResumeClearsFailureLogs) {
  const fs::path dir = teleassist::testing::MakeTempDir("sweep_fsize");
  const fs::path out = dir / "trial";
  // 64 KiB: scene.xml fits, trajectory.csv (1.5 s at 100 rows/s, ~1 MB) does not. SIGXFSZ is
  // ignored so the write fails with EFBIG instead of killing the process.
  const std::string limited = "ulimit -f 128; trap '' XFSZ; exec ";
  RunResult r = RunShell(limited + Command({"trial", (Data() / "base_target.yaml").string(),
                                            "--out", out.string(), "--quiet"}));
  EXPECT_EQ(r.code, 74) << r.err;
  EXPECT_TRUE(Contains(r.err, "trajectory.csv: write failed")) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a failed trial left its folder";
  EXPECT_EQ(Named(dir, "trial"), std::vector<std::string>{}) << "a temporary folder was left";
  // through a sweep: the trials are failures with their message, never result folders
  const fs::path sweep_out = dir / "sweep";
  r = RunShell(limited + Command({"sweep", (Data() / "quick.yaml").string(), "--out",
                                  sweep_out.string(), "--quiet", "-j", "2"}));
  EXPECT_EQ(r.code, 74) << r.err;
  EXPECT_TRUE(Contains(r.err, "4 trial(s) failed")) << r.err;
  EXPECT_TRUE(Contains(r.err, "exit 74")) << r.err;
  EXPECT_TRUE(Scan(sweep_out).results.empty());
  EXPECT_TRUE(Scan(sweep_out).tmp.empty());
  int logs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(sweep_out / "failed")) {
    ++logs;
    const std::string log = core::ReadFile(e.path());
    EXPECT_TRUE(Contains(log, "exit 74")) << log;
    EXPECT_TRUE(Contains(log, "trajectory.csv: write failed")) << log;
  }
  EXPECT_EQ(logs, 4);
  // the disk has room again: the resume runs them all and leaves no stale failure log
  r = RunCli({"sweep", (Data() / "quick.yaml").string(), "--out", sweep_out.string(), "--quiet",
              "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CountComplete(sweep_out), 4);
  EXPECT_EQ(Named(sweep_out / "failed", ""), std::vector<std::string>{});
}

fs::path Baseline() { return teleassist::testing::SourceDir() / "tests/baselines/regress"; }

TEST(RegressCli, PassesOnTheUnchangedBuildAndCatchesAPerturbedTrackerGain) {
  const fs::path dir = teleassist::testing::MakeTempDir("regress");
  RunResult r =
      RunCli({"regress", Baseline().string(), "--out", (dir / "same").string(), "--quiet"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "match the baseline")) << r.out;
  EXPECT_FALSE(Contains(r.out, "note:")) << r.out;  // same configs, same IDs

  // the remote LQR's R ×4 (a softer tracker): caught, naming trial, metric, old -> new
  r = RunCli({"regress", Baseline().string(), "--set", "control.lqr_r=4", "--out",
              (dir / "perturbed").string(), "--quiet"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "regression: trial 0 (assistance.mode=dc, seed=1): ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "trajectory end-effector position differs by")) << r.out;
  EXPECT_TRUE(Contains(r.out, " -> ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "note: trial 0")) << r.out;  // its ID changed with the config
  EXPECT_TRUE(Contains(r.err, "regression(s) in")) << r.err;

  // --update refuses a perturbation
  r = RunCli({"regress", Baseline().string(), "--update", "--set", "control.lqr_r=4"});
  EXPECT_EQ(r.code, 64) << r.err;
}

}  // namespace
}  // namespace teleassist
