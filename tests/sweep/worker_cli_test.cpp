// Persistent sweep workers (issue 22), run as a user would: one worker runs many trials of every
// assistance mode, of two scenes, with valve grasps, and gives the files one process per trial
// gives, byte for byte; a divergence, a crash or a time-out inside a worker is that trial's outcome
// alone, the worker is replaced and the sweep goes on; and resume reruns damaged trials
// (issue 21 item 7).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "sweep_cli.hpp"
#include "teleassist/core/atomic_file.hpp"

namespace teleassist {
namespace {

nlohmann::json RunJson(const fs::path& trial) {
  return nlohmann::json::parse(core::ReadFile(trial / "run.json"));
}

/// The trials of a sweep's manifest (sweep.json).
nlohmann::json ManifestTrials(const fs::path& out) {
  return nlohmann::json::parse(core::ReadFile(out / "sweep.json"))["trials"];
}

/// Every file of `trial` but the sweep's own additions (trial.log, run.json), by relative name.
std::map<std::string, std::string> TrialFiles(const fs::path& trial) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(trial)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().lexically_relative(trial).generic_string();
    if (name != "trial.log" && name != "run.json") files[name] = core::ReadFile(e.path());
  }
  return files;
}

/// Runs the sweep on one worker, then every trial again as `teleassist trial configs/ID.yaml`
/// (a process of its own), and expects the same files byte for byte; returns the sweep folder.
fs::path ExpectWorkerMatchesOneProcessPerTrial(const fs::path& sweep_file, const fs::path& dir) {
  const fs::path out = dir / "sweep";
  const RunResult r = RunCli({"sweep", sweep_file.string(), "--out", out.string(), "-j", "1"});
  EXPECT_EQ(r.code, 0) << r.err;
  std::set<int> pids;
  for (const nlohmann::json& t : ManifestTrials(out)) {
    const std::string id = t["id"];
    const nlohmann::json run = RunJson(out / id);
    pids.insert(run["worker_pid"].get<int>());
    EXPECT_EQ(run["worker_trial"].get<int>(), t["index"].get<int>() + 1) << id;
    const fs::path alone = dir / "alone" / id;
    const RunResult a = RunCli(
        {"trial", (out / "configs" / (id + ".yaml")).string(), "--out", alone.string(), "--quiet"});
    EXPECT_EQ(a.code, 0) << a.err;
    const std::map<std::string, std::string> in_worker = TrialFiles(out / id);
    const std::map<std::string, std::string> in_process = TrialFiles(alone);
    EXPECT_EQ(in_worker.size(), in_process.size()) << id;
    for (const auto& [name, content] : in_process) {
      const auto it = in_worker.find(name);
      EXPECT_NE(it, in_worker.end()) << id << ": " << name << " missing in the worker's folder";
      if (it == in_worker.end()) continue;
      EXPECT_TRUE(it->second == content) << id << ": " << name << " differs (trial " << t["index"]
                                         << ", " << t["varied"].dump() << ")";
    }
  }
  EXPECT_EQ(pids.size(), 1u) << "one worker should have run every trial";
  return out;
}

TEST(SweepWorkers, ByteIdenticalToOneProcessPerTrialInEveryMode) {
  const fs::path dir = testing::MakeTempDir("workers_modes");
  ExpectWorkerMatchesOneProcessPerTrial(Data() / "modes.yaml", dir);
}

TEST(SweepWorkers, ByteIdenticalAcrossValveGraspsAndScenes) {
  const fs::path dir = testing::MakeTempDir("workers_valve");
  const fs::path out = ExpectWorkerMatchesOneProcessPerTrial(Data() / "valve_scenes.yaml", dir);
  // the first trial of each scene grasped the handle (the weld lives in mjModel: the trials after
  // it must start from the pristine model)
  for (const nlohmann::json& t : ManifestTrials(out)) {
    const nlohmann::json m =
        nlohmann::json::parse(core::ReadFile(out / t["id"].get<std::string>() / "metrics.json"));
    EXPECT_GE(m["grasps"].get<int>(), 1) << t.dump();
  }
}

// a stage whose 0.2 s explicit step cannot integrate the arms: the trials on it diverge (every
// rate and period of the sweep within what a 5 Hz physics loop honours)
fs::path DivergingStage(const fs::path& dir) {
  std::string stage = core::ReadFile(testing::SourceDir() / "scenes" / "workcell.xml");
  stage = std::regex_replace(stage, std::regex("timestep=\"0.001\""), "timestep=\"0.2\"");
  core::WriteFileAtomically(dir / "diverging.xml", stage);
  return dir / "diverging.xml";
}

TEST(SweepWorkers, DivergenceEndsItsWorkerAndIsAResultTheSweepGoesOn) {
  const fs::path dir = testing::MakeTempDir("workers_diverge");
  const fs::path stage = DivergingStage(dir);
  core::WriteFileAtomically(
      dir / "sweep.yaml", "name: diverge\nbase: " + (Data() / "base_target.yaml").string() +
                              "\nset: {time_limit_s: 200, linger_s: 0, control.rate_hz: 5, "
                              "uplink.send_rate_hz: 5, downlink.send_rate_hz: 5, "
                              "log.period_s: 0.2}\ngrid:\n  scene.stage: ['" +
                              stage.string() + "', '" +
                              (testing::SourceDir() / "scenes" / "workcell.xml").string() +
                              "']\n  seed: [1, 2]\n");
  const fs::path out = dir / "out";
  const RunResult r =
      RunCli({"sweep", (dir / "sweep.yaml").string(), "--out", out.string(), "-j", "1", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;  // a diverged simulation is a result (complete: false)
  EXPECT_TRUE(Contains(r.out, "4 ran, 0 skipped (complete), 0 failed")) << r.out;
  std::vector<int> pids;
  for (const nlohmann::json& t : ManifestTrials(out)) {
    const fs::path trial = out / t["id"].get<std::string>();
    const nlohmann::json m = nlohmann::json::parse(core::ReadFile(trial / "metrics.json"));
    const bool diverging = t["index"].get<int>() < 2;
    EXPECT_EQ(m["complete"].get<bool>(), !diverging) << t.dump();
    EXPECT_EQ(RunJson(trial)["exit_code"].get<int>(), diverging ? 70 : 0) << t.dump();
    EXPECT_EQ(Contains(core::ReadFile(trial / "trial.log"), "error: simulation diverged"),
              diverging);
    if (!diverging) pids.push_back(RunJson(trial)["worker_pid"].get<int>());
  }
  // each divergence ended its worker; the two trials after them shared a fresh one
  ASSERT_EQ(pids.size(), 2u);
  EXPECT_EQ(pids[0], pids[1]);
}

TEST(SweepWorkers, CrashedWorkerIsThatTrialsFailureTheSweepGoesOn) {
  const fs::path dir = testing::MakeTempDir("workers_crash");
  const fs::path out = dir / "out";
  const pid_t pid = Spawn(
      {"sweep", (Data() / "slow.yaml").string(), "--out", out.string(), "-j", "1", "--quiet"}, dir);
  // a trial running in the worker that ran the first one: crash the worker (a real SIGSEGV)
  ASSERT_TRUE(WaitFor([&] { return CountComplete(out) >= 1 && !Scan(out).tmp.empty(); }));
  std::vector<pid_t> workers;
  ASSERT_TRUE(WaitFor([&] { return (workers = WorkerPids(out)).size() == 1; }));
  ::kill(workers.front(), SIGSEGV);
  EXPECT_EQ(WaitExit(pid), 70) << core::ReadFile(dir / "bg.err");
  const std::string err = core::ReadFile(dir / "bg.err");
  EXPECT_TRUE(Contains(err, "1 trial(s) failed")) << err;
  EXPECT_TRUE(Contains(err, "): signal 11: ")) << err;
  std::vector<std::string> logs;
  for (const fs::directory_entry& e : fs::directory_iterator(out / "failed")) {
    logs.push_back(core::ReadFile(e.path()));
  }
  ASSERT_EQ(logs.size(), 1u);
  EXPECT_TRUE(Contains(logs.front(), "killed by signal 11")) << logs.front();
  EXPECT_EQ(CountComplete(out), 3);  // the others ran, those after the crash on a new worker
  EXPECT_TRUE(Scan(out).tmp.empty());
  std::set<int> pids;
  for (const std::string& id : Scan(out).results)
    pids.insert(RunJson(out / id)["worker_pid"].get<int>());
  EXPECT_TRUE(pids.count(workers.front()) == 1 && pids.size() == 2)
      << "the crashed worker is replaced";
}

TEST(SweepWorkers, TrialPastTheTimeOutIsKilledTheSweepGoesOn) {
  const fs::path dir = testing::MakeTempDir("workers_timeout");
  core::WriteFileAtomically(
      dir / "sweep.yaml",
      "name: timeout\nbase: " + (Data() / "base_target.yaml").string() +
          "\nset: {linger_s: 100000}\ngrid:\n  time_limit_s: [1, 10000, 1.5]\n");
  const fs::path out = dir / "out";
  // 5 s of wall clock: the short trials take well under a second, the long one hours
  const RunResult r = RunCli({"sweep", (dir / "sweep.yaml").string(), "--out", out.string(), "-j",
                              "1", "--quiet", "--timeout", "5"});
  EXPECT_EQ(r.code, 70) << r.err;
  EXPECT_TRUE(Contains(r.err, "(trial 1): timed out")) << r.err;
  EXPECT_EQ(CountComplete(out), 2);
  const std::string id = ManifestTrials(out)[1]["id"];
  EXPECT_TRUE(Contains(core::ReadFile(out / "failed" / (id + ".log")), "timed out after 5 s"));
  EXPECT_TRUE(Scan(out).tmp.empty());
}

TEST(SweepWorkers, ResumeRerunsDamagedTrialsAndVerifyChecksHashes) {
  const fs::path dir = testing::MakeTempDir("workers_damage");
  const fs::path out = dir / "out";
  RunResult r =
      RunCli({"sweep", (Data() / "quick.yaml").string(), "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> ids;
  for (const nlohmann::json& t : ManifestTrials(out)) ids.push_back(t["id"]);
  core::WriteFileAtomically(out / ids[0] / "metrics.json", "");  // empty
  fs::remove(out / ids[1] / "trajectory.csv");                   // missing
  std::string events = core::ReadFile(out / ids[2] / "events.csv");
  events[events.size() - 2] = events[events.size() - 2] == '1' ? '2' : '1';  // same size
  core::WriteFileAtomically(out / ids[2] / "events.csv", events);
  const ino_t kept = Inode(out / ids[3] / "metrics.json");

  r = RunCli({"sweep", (Data() / "quick.yaml").string(), "--out", out.string(), "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "2 ran, 2 skipped (complete), 0 failed")) << r.out;
  EXPECT_TRUE(Contains(r.err, "rerunning " + ids[0] + " (trial 0): metrics.json has 0 bytes"))
      << r.err;
  EXPECT_TRUE(Contains(r.err, "rerunning " + ids[1] + " (trial 1): trajectory.csv is missing"))
      << r.err;
  EXPECT_GT(fs::file_size(out / ids[0] / "metrics.json"), 0u);
  EXPECT_TRUE(fs::is_regular_file(out / ids[1] / "trajectory.csv"));

  // the same size hides the edit from the size check; --verify compares the hashes
  r = RunCli(
      {"sweep", (Data() / "quick.yaml").string(), "--out", out.string(), "--resume", "--verify"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "1 ran, 3 skipped (complete), 0 failed")) << r.out;
  EXPECT_TRUE(
      Contains(r.err, "rerunning " + ids[2] + " (trial 2): events.csv: its content differs"))
      << r.err;
  EXPECT_EQ(Inode(out / ids[3] / "metrics.json"), kept) << "an intact trial was rerun";
  // report takes the same view of completeness
  core::WriteFileAtomically(out / ids[3] / "metrics.json", "");
  r = RunCli({"report", out.string(), "--no-plots"});
  EXPECT_EQ(r.code, 66) << r.err;
  EXPECT_TRUE(Contains(r.err, ids[3])) << r.err;
}

}  // namespace
}  // namespace teleassist
