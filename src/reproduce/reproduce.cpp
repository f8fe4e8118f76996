// `teleassist reproduce`: demonstrations → learning → Tables I and II → tables, plots, videos,
// README (reproduce.hpp). The trials run as a sweep (sweep::RunSweep) per stage.
#include "teleassist/reproduce/reproduce.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "report.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/model_file.hpp"
#include "teleassist/sweep/runner.hpp"
#include "teleassist/sweep/sweep.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;

void Say(const RunOptions& r, const std::string& text) {
  if (r.progress) std::fprintf(stderr, "reproduce: %s\n", text.c_str());
}

// ---- 1. demonstrations -------------------------------------------------------------------------

bool DemosComplete(const fs::path& dir, int count) {
  if (!fs::exists(dir / "frames.csv")) return false;
  for (int i = 1; i <= count; ++i) {
    if (!fs::exists(dir / fmt::format("demo_{}.csv", i))) return false;
  }
  return true;
}

TaskData Demonstrations(const ReproduceOptions& plan, const TaskPlan& t, const RunOptions& r) {
  TaskData data;
  data.plan = &t;
  data.dir = r.out_dir / "demos" / t.name;
  const core::ConfigNode root = core::ConfigNode::LoadFile(t.demos_config);
  data.configurations = root.Child("configurations").Elements();
  data.frame_names = experiments::DemonstrationFrameNames(t.demos_config, t.task);
  data.plan_file = plan.file.string();
  data.count = static_cast<int>(data.configurations.size());
  for (const std::vector<int>* list : {&t.train, &t.test}) {
    for (int i : *list) {
      if (i > data.count) {
        throw core::ConfigError(plan.file.string(), "tasks." + t.name,
                                fmt::format("configuration {} does not exist: {} has {}", i,
                                            t.demos_config.string(), data.count));
      }
    }
  }
  if (DemosComplete(data.dir, data.count)) {
    Say(r, fmt::format("{}: {} demonstrations already recorded in {}", t.name, data.count,
                       data.dir.string()));
  } else {
    Say(r, fmt::format("{}: recording {} demonstrations (scripted operator)", t.name, data.count));
    experiments::RecordDemonstrations(t.demos_config, r.source_dir, data.dir, !r.progress);
  }
  for (int i = 1; i <= data.count; ++i) {
    data.demo_files.push_back(data.dir / fmt::format("demo_{}.csv", i));
    data.trial_configs.push_back(data.dir / "trials" / fmt::format("demo_{}", i) / "config.yaml");
  }
  return data;
}

// ---- 2. learning -------------------------------------------------------------------------------

// The demonstrations' frame indices a variant learns with (all of them when it names none).
std::vector<int> FrameIndices(const TaskData& data, const ModelVariant& v) {
  std::vector<int> keep;
  if (v.frames.empty()) {
    for (std::size_t j = 0; j < data.frame_names.size(); ++j) keep.push_back(static_cast<int>(j));
    return keep;
  }
  for (const std::string& name : v.frames) {
    const auto it = std::find(data.frame_names.begin(), data.frame_names.end(), name);
    if (it == data.frame_names.end()) {
      throw core::ConfigError(data.plan_file, "tasks." + data.plan->name + ".models",
                              fmt::format("model '{}': no frame '{}' in the demonstrations of {} "
                                          "(they record: {})",
                                          v.name, name, data.plan->demos_config.string(),
                                          fmt::join(data.frame_names, ", ")));
    }
    keep.push_back(static_cast<int>(it - data.frame_names.begin()));
  }
  return keep;
}

LearnedModel LearnOne(const TaskData& data, const ModelVariant& v, bool phase,
                      const fs::path& file) {
  std::vector<fs::path> files;
  for (int i : data.plan->train) files.push_back(data.demo_files[static_cast<std::size_t>(i - 1)]);
  hsmm::LearnOptions options;
  options.num_states = v.states;
  options.phase_input = phase;
  options.data_files.clear();
  for (const fs::path& f : files) options.data_files.push_back(f.filename().string());
  const std::vector<int> keep = FrameIndices(data, v);
  std::vector<hsmm::Demonstration> demos = hsmm::LoadDemonstrations(files, data.dir / "frames.csv");
  if (!v.frames.empty()) demos = hsmm::SelectFrames(demos, keep);
  for (int j : keep) options.frame_names.push_back(data.frame_names[static_cast<std::size_t>(j)]);
  hsmm::LearnReport report;
  const hsmm::TpHsmm model = hsmm::LearnTpHsmm(demos, options, &report);
  fs::create_directories(file.parent_path());
  hsmm::SaveModel(file, model);
  LearnedModel out;
  out.variant = v;
  out.parameters = model.ParameterCount();
  out.frames = model.num_frames;
  if (!v.frames.empty()) out.frame_indices = keep;
  out.log_likelihood = report.log_likelihood.empty() ? 0.0 : report.log_likelihood.back();
  out.iterations = report.iterations;
  out.unused_states = static_cast<int>(report.states_without_segments.size());
  return out;
}

void Learn(TaskData* data, const RunOptions& r) {
  for (const ModelVariant& v : data->plan->models) {
    const fs::path dir = r.out_dir / "models";
    const fs::path model = dir / fmt::format("{}_{}.json", data->plan->name, v.name);
    const fs::path phase = dir / fmt::format("{}_{}_phase.json", data->plan->name, v.name);
    LearnedModel m = LearnOne(*data, v, false, model);
    const LearnedModel p = LearnOne(*data, v, true, phase);
    m.model = model;
    m.phase_model = phase;
    m.phase_parameters = p.parameters;
    Say(r, fmt::format("{}: learned '{}' K = {}, {} frame(s): N_p = {} (phase model N_p = {}), "
                       "log-likelihood {:.1f} after {} EM iterations",
                       data->plan->name, v.name, v.states, m.frames, m.parameters, p.parameters,
                       m.log_likelihood, m.iterations));
    data->models.push_back(m);
  }
}

}  // namespace

// ---- trials (report.hpp: also the real recordings' table, real_valve.cpp) ----------------------

experiments::TrialOptions ModeConfig(const TaskData& data, const std::string& mode,
                                     const RunOptions& r) {
  const fs::path file = data.plan->trial_configs / (data.plan->name + "_" + mode + ".yaml");
  if (!fs::exists(file)) {
    throw core::MissingInputError(file.string(), "no trial config for mode " + mode + " of task " +
                                                     data.plan->name + " (tasks.trial_configs)");
  }
  return experiments::LoadTrialConfig(file, r.source_dir);
}

void UseModel(const LearnedModel& m, teleop::TaskKind task, experiments::TrialOptions* o) {
  o->assistance.models = {{task, m.model, m.phase_model}};
  o->assistance.frame_weighting = m.variant.weighting;
  o->assistance.start_task.clear();
}

// a job's identity (what the tables group by); its options come from the caller
Job MakeJob(const TaskData& data, const LearnedModel* m, const std::string& mode, int c) {
  Job job;
  job.task = data.plan->name;
  job.model = m ? m->variant.name : "-";
  job.mode = mode;
  job.c = c;
  return job;
}

namespace {

// Table I: demonstration d replayed in configuration c, in `mode`: the scene and timing of c's own
// demonstration trial, the recorded operator playing d from t = 0 on the demonstrations' link (no
// delay, as they were recorded), the remote end-effector written as demonstration.csv.
Job Table1Job(const TaskData& data, const LearnedModel* m, const std::string& mode, int c, int d,
              const RunOptions& r) {
  experiments::TrialOptions o = experiments::LoadTrialConfig(
      data.trial_configs[static_cast<std::size_t>(c - 1)], r.source_dir);
  const experiments::TrialOptions mode_config = ModeConfig(data, mode, r);
  o.assistance = mode_config.assistance;
  if (m) UseModel(*m, data.plan->task, &o);
  o.operator_kind = experiments::OperatorKind::kRecorded;
  o.recorded = operators::RecordedOptions{};
  o.recorded.file = data.demo_files[static_cast<std::size_t>(d - 1)];
  o.recorded.start_s = 0.0;
  // the whole replay and then kTable1Settle_s more, success or not: a mode slower than the replay
  // (autonomous control) ends where it ends, not where it was when the recording stopped
  o.time_limit_s = std::max(data.duration_s[static_cast<std::size_t>(c - 1)],
                            data.duration_s[static_cast<std::size_t>(d - 1)]) +
                   kTable1Settle_s;
  o.linger_s = o.time_limit_s;
  o.demonstration_period_s = data.sample_period_s;
  o.video.reset();
  Job job = MakeJob(data, m, mode, c);
  job.d = d;
  o.name = fmt::format("table1_{}_{}_{}_c{}_d{}", job.task, job.model, mode, c, d);
  job.options = o;
  return job;
}

// Table II: the closed-loop scripted operator of <task>_<mode>.yaml from initial condition `k`
// (the task's configurations, test set first), seed 1 + k, under the stated delay; with a
// population, its member `member` of `family` (the same seed: the operator's own draws mix in the
// member, trial.cpp), so every mode meets the same people from the same initial conditions
Job Table2Job(const ReproduceOptions& plan, const TaskData& data, const LearnedModel* m,
              const std::string& mode, int k, const operators::Family* family, int member,
              const RunOptions& r) {
  experiments::TrialOptions o = ModeConfig(data, mode, r);
  std::vector<int> order = data.plan->test;
  order.insert(order.end(), data.plan->train.begin(), data.plan->train.end());
  const int c = order[static_cast<std::size_t>(k) % order.size()];
  experiments::ApplyTaskConfig(data.configurations[static_cast<std::size_t>(c - 1)], &o);
  if (m) UseModel(*m, data.plan->task, &o);
  o.seed = 1 + static_cast<std::uint64_t>(k);
  o.uplink.delay_s = o.downlink.delay_s = plan.table2.delay_s;
  o.time_limit_s = plan.table2.time_limit_s;
  o.video.reset();
  Job job = MakeJob(data, m, mode, c);
  job.repeat = k;
  if (family != nullptr && o.operator_kind == experiments::OperatorKind::kScripted) {
    o.population = plan.table2.population;
    o.population.enabled = true;
    o.population.family = *family;
    o.population.member = member;
    o.scripted = operators::ApplyMember(o.population, o.scripted);
    job.family = std::string(operators::FamilyName(*family));
    job.member = member;
    o.name = fmt::format("table2_{}_{}_{}_{}_m{}_r{}", job.task, job.model, mode, job.family,
                         member + 1, k + 1);
  } else {
    o.name = fmt::format("table2_{}_{}_{}_r{}", job.task, job.model, mode, k + 1);
  }
  job.options = o;
  return job;
}

}  // namespace

// The jobs as a sweep (the varied keys name the job), run in `trials_root/<name>_<hash>`, resuming
// finished trials. The folder's name carries a hash of the jobs' IDs: a changed plan or build
// (other configs, so other IDs) runs in a folder of its own instead of meeting the old manifest.
void RunJobs(const std::string& name, std::vector<Job>* jobs, const fs::path& trials_root,
             const RunOptions& r, Summary* summary) {
  sweep::Sweep s;
  s.name = name;
  s.keys = {"task",   "model",         "mode",          "family",
            "member", "configuration", "demonstration", "repeat"};
  std::string ids;
  for (std::size_t i = 0; i < jobs->size(); ++i) {
    const Job& j = (*jobs)[i];
    sweep::SweepTrial t;
    t.index = static_cast<int>(i);
    t.config_yaml = experiments::ResolvedConfigYaml(j.options);
    t.id = sweep::TrialId(t.config_yaml, r.source_dir);
    t.varied = {{"task", j.task},
                {"model", j.model},
                {"mode", j.mode},
                {"family", j.family},
                {"member", std::to_string(j.member + 1)},
                {"configuration", std::to_string(j.c)},
                {"demonstration", std::to_string(j.d)},
                {"repeat", std::to_string(j.repeat + 1)}};
    ids += t.id;
    s.trials.push_back(std::move(t));
  }
  const fs::path dir = trials_root / (name + "_" + sweep::Fnv1a64(ids).substr(0, 8));
  s.file = s.base = dir / "jobs";
  for (std::size_t i = 0; i < jobs->size(); ++i) (*jobs)[i].dir = dir / s.trials[i].id;
  sweep::RunOptions o;
  o.program = r.program;
  o.out_dir = dir;
  o.jobs = r.jobs;
  o.resume = true;
  o.progress = r.progress;
  Say(r, fmt::format("{}: {} trials in {}", name, jobs->size(), dir.string()));
  const sweep::RunSummary rs = sweep::RunSweep(s, o);
  summary->trials += static_cast<int>(jobs->size());
  summary->failed += rs.failed;
  summary->ran += rs.ran;
  summary->interrupted = summary->interrupted || rs.interrupted;
  for (const std::string& f : rs.failures) Say(r, "failed: " + f);
}

namespace {

std::vector<const LearnedModel*> ModelsFor(const TaskData& data, const std::string& mode) {
  if (mode == "dc") return {nullptr};  // direct control uses no model
  std::vector<const LearnedModel*> out;
  for (const LearnedModel& m : data.models) out.push_back(&m);
  return out;
}

std::vector<Job> Table1Jobs(const ReproduceOptions& plan, const TaskData& data,
                            const RunOptions& r) {
  std::vector<int> cs = data.plan->test, ds;
  if (!r.quick) cs.insert(cs.begin(), data.plan->train.begin(), data.plan->train.end());
  if (r.quick) {
    // the first training and the first test demonstration (and so on, alternating)
    for (std::size_t i = 0; static_cast<int>(ds.size()) < plan.quick_table1_demos; ++i) {
      if (i < data.plan->train.size()) ds.push_back(data.plan->train[i]);
      if (i < data.plan->test.size() && static_cast<int>(ds.size()) < plan.quick_table1_demos)
        ds.push_back(data.plan->test[i]);
      if (i >= data.plan->train.size() && i >= data.plan->test.size()) break;
    }
  } else {
    for (int d = 1; d <= data.count; ++d) ds.push_back(d);
  }
  std::vector<Job> jobs;
  for (const std::string& mode : plan.modes) {
    for (const LearnedModel* m : ModelsFor(data, mode)) {
      for (int c : cs) {
        for (int d : ds) jobs.push_back(Table1Job(data, m, mode, c, d, r));
      }
    }
  }
  return jobs;
}

std::vector<Job> Table2Jobs(const ReproduceOptions& plan, const TaskData& data,
                            const RunOptions& r) {
  std::vector<Job> jobs;
  const Table2Options& t2 = plan.table2;
  for (const std::string& mode : plan.modes) {
    for (const LearnedModel* m : ModelsFor(data, mode)) {
      if (!t2.population.enabled) {
        for (int k = 0; k < t2.repeats; ++k)
          jobs.push_back(Table2Job(plan, data, m, mode, k, nullptr, -1, r));
        continue;
      }
      for (const operators::Family& family : t2.families) {
        for (int member = 0; member < t2.population.size; ++member) {
          for (int k = 0; k < t2.repeats; ++k)
            jobs.push_back(Table2Job(plan, data, m, mode, k, &family, member, r));
        }
      }
    }
  }
  return jobs;
}

// one video per task and mode: Table II's first initial condition, first model variant
std::vector<Job> VideoJobs(const ReproduceOptions& plan, const TaskData& data,
                           const RunOptions& r) {
  std::vector<Job> jobs;
  for (const std::string& mode : plan.modes) {
    const LearnedModel* m = mode == "dc" ? nullptr : &data.models.front();
    const operators::Family* family =
        plan.table2.population.enabled ? &plan.table2.families.front() : nullptr;
    Job j = Table2Job(plan, data, m, mode, 0, family, family ? 0 : -1, r);
    experiments::TrialVideo video;
    video.render.camera = "overview";
    video.render.width = plan.video_width;
    video.render.height = plan.video_height;
    j.options.video = video;
    j.options.name = fmt::format("video_{}_{}", data.plan->name, mode);
    jobs.push_back(j);
  }
  return jobs;
}

void CopyVideos(const std::vector<Job>& jobs, const fs::path& out) {
  fs::create_directories(out);
  for (const Job& j : jobs) {
    const fs::path video = j.dir / "video.mp4";
    if (!fs::exists(video)) continue;
    core::WriteFileAtomically(out / fmt::format("{}_{}.mp4", j.task, j.mode),
                              core::ReadFile(video));
  }
}

void ReadDurations(TaskData* data) {
  for (const fs::path& f : data->demo_files) {
    const core::CsvTable t = core::ReadCsv(f);
    const Eigen::Index n = t.values.rows();
    const double t0 = n > 0 ? t.values(0, 0) : 0.0, t1 = n > 0 ? t.values(n - 1, 0) : 0.0;
    if (n >= 2) data->sample_period_s = (t1 - t0) / static_cast<double>(n - 1);
    data->duration_s.push_back(t1);
  }
}

// Table I offline: the simulated demonstrations with the pipeline's models, and the real Baxter
// recordings (learned here with the paper's K) when they are present
std::vector<OfflineTable> Offline(const ReproduceOptions& plan, const std::vector<TaskData>& tasks,
                                  const RunOptions& r, std::string* note) {
  std::vector<OfflineTable> out;
  const TaskPlan* valve = nullptr;
  for (const TaskData& data : tasks) {
    if (data.plan->task == teleop::TaskKind::kValve) valve = data.plan;
    std::vector<OfflineModel> models;
    for (const LearnedModel& m : data.models) models.push_back(LoadOffline(m));
    const std::vector<hsmm::Demonstration> demos =
        hsmm::LoadDemonstrations(data.demo_files, data.dir / "frames.csv");
    Say(r, fmt::format("{}: Table I offline ({} pairs per mode and model)", data.plan->name,
                       demos.size() * demos.size()));
    out.push_back(OfflineErrors(data.plan->name, data.plan->task, plan.modes, demos,
                                data.plan->test, models));
  }
  if (plan.real_valve_data.empty() || valve == nullptr) return out;
  if (!fs::exists(plan.real_valve_data / "frames.csv")) {
    *note = fmt::format(
        "The real Baxter recordings were not found at `{}` (the plan's real_valve_data; "
        "the repository has them in data/baxter_valve): their offline table is "
        "skipped.",
        plan.real_valve_data.string());
    Say(r, note->substr(0, note->find(':')) + ": skipped");
    return out;
  }
  const std::vector<hsmm::Demonstration> demos =
      hsmm::LoadDemonstrationFolder(plan.real_valve_data);
  for (const std::vector<int>* list : {&valve->train, &valve->test}) {
    for (int i : *list) {
      if (i > static_cast<int>(demos.size())) {
        throw core::ConfigError(plan.file.string(), "real_valve_data",
                                fmt::format("configuration {} does not exist: {} has {} recordings",
                                            i, plan.real_valve_data.string(), demos.size()));
      }
    }
  }
  // the recordings have the paper's two static frames only (no handle pose per sample): the
  // paper's product against the relevance-weighted one on the same model
  const ModelVariant paper{"paper", plan.real_valve_states, {}, hsmm::FrameWeighting::kProduct};
  ModelVariant relevance = paper;
  relevance.name = "paper_relevance";
  relevance.weighting = hsmm::FrameWeighting::kRelevance;
  Say(r,
      fmt::format("real Baxter recordings: learning K = {} on demonstrations {}, Table I offline",
                  paper.states, fmt::join(valve->train, " ")));
  OfflineModel learned = LearnOffline(demos, valve->train, paper);
  OfflineModel weighted = learned;
  weighted.info.variant = relevance;
  // and with the robot's base as a third, static frame (the identity): after the release the
  // recordings retreat to where they go relative to the robot, which neither valve frame holds
  std::vector<hsmm::Demonstration> with_base = demos;
  for (hsmm::Demonstration& d : with_base) {
    d.frames.push_back(core::Pose{});
    if (!d.frame_tracks.empty()) d.frame_tracks.emplace_back();
  }
  ModelVariant base = relevance;
  base.name = "base_relevance";
  OfflineModel based = LearnOffline(with_base, valve->train, base);
  learned.info.frame_indices = weighted.info.frame_indices = {0, 1};
  out.push_back(OfflineErrors("valve, real Baxter recordings", teleop::TaskKind::kValve, plan.modes,
                              with_base, valve->test, {learned, weighted, based}));
  return out;
}

}  // namespace

Summary Reproduce(const ReproduceOptions& plan, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunOptions r = options;
  r.out_dir = fs::absolute(options.out_dir);
  fs::create_directories(r.out_dir);
  Summary summary;
  const std::string kind = r.quick ? "quick" : "full";
  std::vector<TaskData> tasks;
  for (const TaskPlan& t : plan.tasks) {
    tasks.push_back(Demonstrations(plan, t, r));
    ReadDurations(&tasks.back());
    Learn(&tasks.back(), r);
  }
  for (TaskData& data : tasks) {
    data.table1 = Table1Jobs(plan, data, r);
    RunJobs(fmt::format("table1_{}_{}", data.plan->name, kind), &data.table1, r.out_dir / "trials",
            r, &summary);
    if (summary.interrupted) return summary;
    data.table2 = Table2Jobs(plan, data, r);
    RunJobs(fmt::format("table2_{}_{}", data.plan->name, kind), &data.table2, r.out_dir / "trials",
            r, &summary);
    if (summary.interrupted) return summary;
    if (plan.videos) {
      std::vector<Job> videos = VideoJobs(plan, data, r);
      RunJobs(fmt::format("videos_{}", data.plan->name), &videos, r.out_dir / "trials", r,
              &summary);
      if (summary.interrupted) return summary;
      CopyVideos(videos, r.out_dir / "videos");
    }
  }
  std::vector<TaskData> real;
  for (const TaskData& data : tasks) {
    if (data.plan->task != teleop::TaskKind::kValve) continue;
    if (std::optional<TaskData> t = RealValveTable1(plan, data, r, &summary)) {
      real.push_back(std::move(*t));
    }
    if (summary.interrupted) return summary;
  }
  std::string note;
  const std::vector<OfflineTable> offline = Offline(plan, tasks, r, &note);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteReport(plan, tasks, offline, note, r, summary, real);
  Say(r, fmt::format("done: {} trials ({} failed) in {:.0f} s; results in {}", summary.trials,
                     summary.failed, summary.wall_time_s, r.out_dir.string()));
  return summary;
}

}  // namespace teleassist::reproduce
