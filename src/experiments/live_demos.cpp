// `teleassist demos --from`: live runs as demonstrations (live_demos.hpp).
#include "teleassist/experiments/live_demos.hpp"

#include <fmt/format.h>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments {
namespace {

// 1 µs slack on the sample grid for the accumulated simulation clock (as the trial's sampling)
constexpr double kGridSlack = 1e-6;

// the file a live run must have, or why the folder is not one
std::filesystem::path Need(const std::filesystem::path& run, const char* file, const char* why) {
  const std::filesystem::path path = run / file;
  if (!std::filesystem::is_regular_file(path)) {
    throw core::MissingInputError(run.string(),
                                  fmt::format("not a live run folder: no {} ({})", file, why));
  }
  return path;
}

// the task frames of the run's scene: the objects at the scene's start, as the trial senses them
std::vector<core::Pose> RunFrames(const std::filesystem::path& scene, const TrialOptions& o) {
  const sim::Model model = sim::Model::FromString(core::ReadFile(scene), scene.string());
  sim::Data data(model);
  const mjModel* m = model.get();
  mjData* d = data.get();
  sim::Forward(m, d);
  teleop::TaskObjects objects;
  objects.valve_angle = d->qpos[m->jnt_qposadr[sim::ObjectId(m, mjOBJ_JOINT, "valve_hinge")]];
  objects.X_valve = sim::BodyPose(d, sim::ObjectId(m, mjOBJ_BODY, "valve_base"));
  objects.X_handle = sim::SitePose(d, sim::ObjectId(m, mjOBJ_SITE, "valve_handle"));
  objects.X_target = sim::SitePose(d, sim::ObjectId(m, mjOBJ_SITE, "target_site"));
  return teleop::TaskFrames(o.task, objects, o.valve_angle_rad, o.success.open_angle_rad);
}

}  // namespace

DemosResult ConvertLiveRuns(const std::vector<std::filesystem::path>& runs,
                            const std::filesystem::path& source_dir,
                            const std::filesystem::path& out_dir, double sample_period_s) {
  if (runs.empty()) throw core::UsageError("demos --from: no live run folder given");
  if (!(sample_period_s > 0)) {
    throw core::UsageError(fmt::format("demos: --sample-period {} must be > 0", sample_period_s));
  }
  // read and check everything before writing anything
  struct Run {
    operators::Recording recording;
    std::vector<core::Pose> frames;
    std::size_t first_sample = 0;
  };
  std::vector<Run> converted;
  std::optional<teleop::TaskKind> task;
  std::filesystem::path first_config;
  for (const std::filesystem::path& run : runs) {
    if (!std::filesystem::is_directory(run)) {
      throw core::MissingInputError(run.string(), "no such live run folder");
    }
    const std::filesystem::path recording =
        Need(run, "operator.csv", "the person's command, written by teleassist live");
    const std::filesystem::path config =
        Need(run, "config.yaml", "the run's resolved config, written by every trial");
    const std::filesystem::path scene = Need(run, "scene.xml", "the run's composed scene");
    const TrialOptions o = LoadTrialConfig(config, source_dir);
    if (task && *task != o.task) {
      throw core::FileFormatError(
          config.string(), "task",
          fmt::format("task {} but {} is of task {}: one model learns one task",
                      teleop::TaskName(o.task), first_config.string(), teleop::TaskName(*task)));
    }
    if (!task) first_config = config;
    task = o.task;
    Run r;
    r.recording = operators::ReadRecording(recording);  // file:line errors
    r.frames = RunFrames(scene, o);
    converted.push_back(std::move(r));
  }
  std::filesystem::create_directories(out_dir);
  core::AtomicFile frames(out_dir / "frames.csv");
  core::WriteCsvHeader(frames.stream(), {"demo", "frame", "x", "y", "z", "qw", "qx", "qy", "qz"});
  DemosResult result;
  for (std::size_t i = 0; i < converted.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const operators::Recording& rec = converted[i].recording;
    const bool has_gripper = !rec.gripper.empty(), has_mode = !rec.mode.empty();
    std::vector<std::string> columns = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
    if (has_gripper) columns.push_back("gripper");
    if (has_mode) columns.push_back("mode");
    core::AtomicFile demo(out_dir / fmt::format("demo_{}.csv", id));
    core::WriteCsvHeader(demo.stream(), columns);
    Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
    const double t0 = rec.t.front();
    double next = t0;
    core::Quat4 previous = rec.pose.front().q;
    for (std::size_t k = 0; k < rec.t.size(); ++k) {
      if (rec.t[k] < next - kGridSlack) continue;
      previous = core::QuatSameHemisphere(rec.pose[k].q, previous);
      row.head<8>() << rec.t[k] - t0 + sample_period_s, rec.pose[k].p, previous;
      Eigen::Index c = 8;
      if (has_gripper) row(c++) = rec.gripper[k] ? 1.0 : 0.0;
      if (has_mode) row(c++) = rec.mode[k];
      core::WriteCsvRow(demo.stream(), row);
      next += sample_period_s;
    }
    demo.Commit();
    for (std::size_t j = 0; j < converted[i].frames.size(); ++j) {
      const core::Pose& f = converted[i].frames[j];
      Eigen::VectorXd out(9);
      out << id, static_cast<double>(j + 1), f.p, f.q;
      core::WriteCsvRow(frames.stream(), out);
    }
    ++result.demonstrations;
    result.completion_time_s.push_back(rec.t.back() - t0);
  }
  frames.Commit();
  return result;
}

}  // namespace teleassist::experiments
