// `teleassist demos`: demonstrations recorded with the scripted operator, in the learner's format.
#include <fmt/format.h>

#include <optional>
#include <ostream>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"

namespace teleassist::experiments {
namespace {

// a demonstration is the skill without the conditions the assistance is for: no delay, no
// perception error, direct control, no mode switches
void Idealise(TrialOptions* o) {
  o->uplink = delay::ChannelOptions{};
  o->downlink = delay::ChannelOptions{};
  o->scripted.perception = teleop::PerceptionError{};
  o->scripted.schedule.clear();
  o->operator_kind = OperatorKind::kScripted;
  o->assistance.mode = "dc";
  o->assistance.schedule.clear();
  o->video.reset();
  // a demonstration of the task ends when the task is done, after a short hold: the release and
  // retreat that follow are not the skill, and a model that learned them would pull a grasped hand
  // away from the open valve (autonomous control follows the model's last state)
  o->linger_s = 1.0;
}

// the demos config's `frames:` (names of task frames; empty: the paper's frames)
std::vector<std::string> FrameNames(const core::ConfigNode& root) {
  std::vector<std::string> names;
  if (!root.Has("frames")) return names;
  for (const core::ConfigNode& e : root.Child("frames").Elements()) {
    const std::string name = e.AsString();
    for (const std::string& seen : names) {
      if (seen == name) e.Fail("frame '" + name + "' is listed twice");
    }
    names.push_back(name);
  }
  if (names.empty()) root.Child("frames").Fail("lists no frame");
  return names;
}

// rows of a trial's frames file with the demo column set to `id`
void CopyFrameRows(const core::CsvTable& table, int id, std::ostream& out) {
  for (Eigen::Index k = 0; k < table.values.rows(); ++k) {
    Eigen::VectorXd row = table.values.row(k).transpose();
    row(0) = id;
    core::WriteCsvRow(out, row);
  }
}

}  // namespace

std::vector<std::string> DemonstrationFrameNames(const std::filesystem::path& config,
                                                 teleop::TaskKind task) {
  const core::ConfigNode root = core::ConfigNode::LoadFile(config);
  std::vector<std::string> names = FrameNames(root);
  if (names.empty()) {
    const int paper = task == teleop::TaskKind::kTarget ? 1 : 2;
    for (const teleop::TaskFrameId id : teleop::DefaultTaskFrames(task, paper))
      names.emplace_back(teleop::TaskFrameName(id));
  }
  return names;
}

DemosResult RecordDemonstrations(const std::filesystem::path& config,
                                 const std::filesystem::path& source_dir,
                                 const std::filesystem::path& out_dir, bool quiet) {
  const core::ConfigNode root = core::ConfigNode::LoadFile(config);
  root.ExpectKeys({"trial", "sample_period_s", "frames", "configurations"});
  const double period = root.GetDouble("sample_period_s", 0.1);
  if (!(period > 0)) root.Child("sample_period_s").Fail("must be > 0");
  const std::vector<core::ConfigNode> configurations = root.Child("configurations").Elements();
  if (configurations.empty()) root.Child("configurations").Fail("no configuration given");
  TrialOptions base = TrialOptions::Defaults(source_dir);
  if (root.Has("trial")) {
    // the trial section is read like a trial config of its own (same file, same places)
    base = ParseTrialConfig(root.Child("trial"), source_dir);
  }
  const std::vector<std::string> frame_names = FrameNames(root);
  std::filesystem::create_directories(out_dir);
  core::AtomicFile frames(out_dir / "frames.csv");
  core::WriteCsvHeader(frames.stream(), {"demo", "frame", "x", "y", "z", "qw", "qx", "qy", "qz"});
  std::optional<core::AtomicFile> moving;
  DemosResult result;
  std::string failures;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    TrialOptions o = base;
    ApplyTaskConfig(configurations[i], &o);
    Idealise(&o);
    o.name = fmt::format("demo_{}", id);
    o.seed = base.seed + i;
    o.demonstration_period_s = period;
    o.demonstration_frames = frame_names;
    for (const std::string& name : frame_names) {
      if (!teleop::FindTaskFrame(o.task, name)) {
        root.Child("frames").Fail(
            fmt::format("'{}' is not a frame of configuration {} ({} task; its frames: {})", name,
                        id, teleop::TaskName(o.task), teleop::TaskFrameNames(o.task)));
      }
    }
    o.quiet = true;
    const std::filesystem::path trial_dir = out_dir / "trials" / o.name;
    const TrialResult r = RunTrial(o, trial_dir);
    if (!r.success) {
      // no demonstration from a failed trial; the others are still written
      failures += fmt::format("\n  {}:{}: configuration {} not completed within {} s (see {})",
                              config.string(), configurations[i].Place(), id, o.time_limit_s,
                              trial_dir.string());
      if (!quiet) std::fprintf(stderr, "demos: %d/%zu FAILED\n", id, configurations.size());
      continue;
    }
    core::WriteFileAtomically(out_dir / fmt::format("demo_{}.csv", id),
                              core::ReadFile(trial_dir / "demonstration.csv"));
    CopyFrameRows(core::ReadCsv(trial_dir / "frames.csv"), id, frames.stream());
    if (std::filesystem::exists(trial_dir / hsmm::kMovingFramesFile)) {
      if (!moving) {
        moving.emplace(out_dir / hsmm::kMovingFramesFile);
        core::WriteCsvHeader(moving->stream(), hsmm::kMovingFramesColumns);
      }
      CopyFrameRows(core::ReadCsv(trial_dir / hsmm::kMovingFramesFile), id, moving->stream());
    }
    result.completion_time_s.push_back(r.completion_time_s);
    ++result.demonstrations;
    if (!quiet) {
      std::fprintf(stderr, "demos: %d/%zu done (%s, completed at %.2f s)\n", id,
                   configurations.size(), std::string(teleop::TaskName(o.task)).c_str(),
                   r.completion_time_s);
    }
  }
  frames.Commit();
  if (moving) moving->Commit();
  if (!failures.empty()) {
    throw core::InternalError(fmt::format("demos: {} of {} demonstrations written; failed:{}",
                                          result.demonstrations, configurations.size(), failures));
  }
  return result;
}

}  // namespace teleassist::experiments
