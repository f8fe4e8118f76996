// Table I in simulation on the real Baxter recordings, where they were recorded (report.hpp:
// RealValveTable1).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "report.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/valve_placement.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/model_file.hpp"
#include "teleassist/operators/gripper_derivation.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

// the real model (K = real_valve_states, the paper's) and its phase twin, learned on the valve
// task's training split of the recordings, saved for the trials
LearnedModel LearnReal(const ReproduceOptions& plan, const TaskPlan& valve,
                       const std::vector<hsmm::Demonstration>& demos, const RunOptions& r) {
  const OfflineModel om = LearnOffline(demos, valve.train, {"paper", plan.real_valve_states});
  LearnedModel m = om.info;
  m.model = r.out_dir / "models" / "valve_real_paper.json";
  m.phase_model = r.out_dir / "models" / "valve_real_paper_phase.json";
  fs::create_directories(m.model.parent_path());
  hsmm::SaveModel(m.model, om.model);
  hsmm::SaveModel(m.phase_model, om.phase_model);
  return m;
}

// recording d replayed in configuration c: the trial config at the real placement, c's frame-1
// valve angle, the recorded operator on d from t = 0 with its derived gripper and posture, no
// delay (as the recordings were made), the remote end-effector written as demonstration.csv
Job RealJob(const ReproduceOptions& plan, const TaskData& real, const TaskData& valve,
            const LearnedModel* m, const std::string& mode, int c, int d, const RunOptions& r) {
  experiments::TrialOptions o =
      experiments::LoadTrialConfig(plan.real_valve_trial_config, r.source_dir);
  o.assistance = ModeConfig(valve, mode, r).assistance;
  if (m) UseModel(*m, teleop::TaskKind::kValve, &o);
  const experiments::TrialOptions defaults = experiments::TrialOptions::Defaults(r.source_dir);
  o.uplink = defaults.uplink;
  o.downlink = defaults.downlink;
  o.operator_kind = experiments::OperatorKind::kRecorded;
  o.recorded.file = real.demo_files[static_cast<std::size_t>(d - 1)];
  o.recorded.start_s = 0.0;
  o.recorded.schedule.clear();
  o.recorded.frames = plan.real_valve_data / "frames.csv";
  o.recorded.demo = d;
  const operators::RecordingFrames frames = operators::ReadRecordingFrames(o.recorded.frames, c);
  o.valve_angle_rad = experiments::ValveAngleToward(o.compose, frames.handle.p);
  o.compose.workcell.valve_angle = o.valve_angle_rad;
  o.time_limit_s = std::max(real.duration_s[static_cast<std::size_t>(c - 1)],
                            real.duration_s[static_cast<std::size_t>(d - 1)]) +
                   kTable1Settle_s;
  o.linger_s = o.time_limit_s;
  o.demonstration_period_s = real.sample_period_s;
  o.reference_path.clear();
  o.video.reset();
  Job job = MakeJob(real, m, mode, c);
  job.d = d;
  o.name = fmt::format("table1_valve_real_{}_{}_c{}_d{}", job.model, mode, c, d);
  job.options = o;
  return job;
}

// the pairs: quick — the test configurations, the first train and first test recording; full —
// every configuration and recording
std::vector<Job> RealJobs(const ReproduceOptions& plan, const TaskData& real, const TaskData& valve,
                          const RunOptions& r) {
  std::vector<int> cs = valve.plan->test, ds;
  if (r.quick) {
    ds = {valve.plan->train.front(), valve.plan->test.front()};
    ds.resize(std::min<std::size_t>(ds.size(), static_cast<std::size_t>(plan.quick_table1_demos)));
  } else {
    cs.insert(cs.begin(), valve.plan->train.begin(), valve.plan->train.end());
    for (int d = 1; d <= real.count; ++d) ds.push_back(d);
  }
  std::vector<Job> jobs;
  for (const std::string& mode : plan.modes) {
    const LearnedModel* m = mode == "dc" ? nullptr : &real.models.front();
    for (int c : cs) {
      for (int d : ds) jobs.push_back(RealJob(plan, real, valve, m, mode, c, d, r));
    }
  }
  return jobs;
}

}  // namespace

std::optional<TaskData> RealValveTable1(const ReproduceOptions& plan, const TaskData& valve,
                                        const RunOptions& r, Summary* summary) {
  if (plan.real_valve_trial_config.empty() || plan.real_valve_data.empty() ||
      !fs::exists(plan.real_valve_data / "frames.csv")) {
    return std::nullopt;
  }
  // the recordings read as a task of their own (its plan: the valve's split)
  auto real_plan = std::make_shared<TaskPlan>(*valve.plan);
  real_plan->name = "valve_real";
  TaskData real;
  real.owned_plan = real_plan;
  real.plan = real_plan.get();
  real.dir = plan.real_valve_data;
  const std::vector<hsmm::Demonstration> demos =
      hsmm::LoadDemonstrationFolder(plan.real_valve_data);
  real.count = static_cast<int>(demos.size());
  for (int i : valve.plan->test) {
    if (i > real.count) {
      throw core::ConfigError(plan.file.string(), "real_valve_data",
                              fmt::format("configuration {} does not exist: {} has {} recordings",
                                          i, plan.real_valve_data.string(), real.count));
    }
  }
  for (const hsmm::Demonstration& demo : demos) {
    real.demo_files.push_back(plan.real_valve_data /
                              fmt::format("demo_{}.csv", real.demo_files.size() + 1));
    real.duration_s.push_back(demo.t(demo.t.size() - 1));
    if (demo.t.size() >= 2) {
      real.sample_period_s =
          (demo.t(demo.t.size() - 1) - demo.t(0)) / static_cast<double>(demo.t.size() - 1);
    }
  }
  if (r.progress) {
    std::fprintf(stderr,
                 "reproduce: real Baxter recordings: learning K = %d on demonstrations %s for "
                 "Table I in simulation at the real placement\n",
                 plan.real_valve_states,
                 fmt::format("{}", fmt::join(valve.plan->train, " ")).c_str());
  }
  real.models.push_back(LearnReal(plan, *valve.plan, demos, r));
  real.table1 = RealJobs(plan, real, valve, r);
  RunJobs(fmt::format("table1_valve_real_{}", r.quick ? "quick" : "full"), &real.table1,
          r.out_dir / "trials", r, summary);
  return real;
}

}  // namespace teleassist::reproduce
