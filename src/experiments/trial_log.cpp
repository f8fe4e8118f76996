#include "trial_log.hpp"

#include <fmt/compile.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/hash.hpp"
#include "teleassist/sim/arm.hpp"

#ifndef TELEASSIST_VERSION
#define TELEASSIST_VERSION "unknown"
#endif
#ifndef TELEASSIST_GIT_COMMIT
#define TELEASSIST_GIT_COMMIT ""
#endif

namespace teleassist::experiments::internal {
namespace {

void AddPose(std::vector<std::string>* columns, const std::string& prefix) {
  for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) columns->push_back(prefix + c);
}

void AddJoints(std::vector<std::string>* columns, const std::string& prefix,
               const std::string& suffix) {
  for (const std::string& joint : sim::Arm::BaxterJoints())
    columns->push_back(prefix + joint + suffix);
}

int PutPose(Eigen::VectorXd* row, int at, const core::Pose& X) {
  row->segment<3>(at) = X.p;
  row->segment<4>(at + 3) = X.q;
  return at + 7;
}

int PutVector(Eigen::VectorXd* row, int at, const Eigen::VectorXd& v) {
  row->segment(at, v.size()) = v;
  return at + static_cast<int>(v.size());
}

nlohmann::ordered_json ChannelJson(const delay::ChannelStats& s) {
  nlohmann::ordered_json j;
  j["sent"] = s.sent;
  j["delivered"] = s.delivered;
  j["lost"] = s.lost;
  j["reordered"] = s.reordered;
  j["in_flight"] = s.in_flight;
  j["mean_age_s"] = s.mean_age_s();
  j["max_age_s"] = s.age_max_s;
  return j;
}

}  // namespace

std::vector<std::string> TrajectoryColumns(int states, int tasks) {
  std::vector<std::string> c = {"t", "mode", "phase", "gripper", "grasped", "success"};
  AddPose(&c, "cmd_");
  AddPose(&c, "sent_");
  AddPose(&c, "recv_");
  c.push_back("uplink_age");
  c.push_back("downlink_age");
  AddPose(&c, "ref_");
  AddPose(&c, "ee_");
  for (const char* arm : {"master_", "remote_"}) {
    AddJoints(&c, arm, "_q");
    AddJoints(&c, arm, "_qd");
    AddJoints(&c, arm, "_tau");
  }
  c.push_back("valve_angle");
  c.push_back("contacts");
  for (const char* e :
       {"task", "state", "fallback", "support_distance", "vf_phase", "alpha", "ref_std_m"}) {
    c.push_back(e);
  }
  for (int i = 0; i < states; ++i) c.push_back("p_state_" + std::to_string(i));
  if (tasks > 1) {
    for (int m = 0; m < tasks; ++m) c.push_back("p_task_" + std::to_string(m));
  }
  return c;
}

namespace {

// `*` matches any run of characters (none included)
bool Matches(const char* pattern, const char* name) {
  if (*pattern == '\0') return *name == '\0';
  if (*pattern == '*')
    return Matches(pattern + 1, name) || (*name != '\0' && Matches(pattern, name + 1));
  return *pattern == *name && Matches(pattern + 1, name + 1);
}

bool MatchesAny(const std::vector<std::string>& patterns, const std::string& name) {
  for (const std::string& p : patterns) {
    if (Matches(p.c_str(), name.c_str())) return true;
  }
  return false;
}

double Period(const core::ConfigNode& node) {
  const double v = node.AsDouble();
  if (!(v > 0.0) || !std::isfinite(v)) node.Fail(core::FormatNumber(v) + " must be > 0");
  return v;
}

}  // namespace

bool IsTrajectoryColumnPattern(const std::string& pattern) {
  // every column name some trial has: the fixed ones, and p_state_<i>, p_task_<m> for any i, m
  std::vector<std::string> names = TrajectoryColumns(0, 0);
  for (int i = 0; i < 100; ++i) {
    names.push_back("p_state_" + std::to_string(i));
    names.push_back("p_task_" + std::to_string(i));
  }
  return MatchesAny({pattern}, "p_state_1000") || MatchesAny({pattern}, "p_task_1000") ||
         std::any_of(names.begin(), names.end(),
                     [&pattern](const std::string& n) { return MatchesAny({pattern}, n); });
}

std::vector<int> TrajectoryColumnSelection(const std::vector<std::string>& columns,
                                           const std::vector<std::string>& patterns) {
  std::vector<int> selected;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == "t" || MatchesAny(patterns, columns[i]))
      selected.push_back(static_cast<int>(i));
  }
  return selected;
}

void ParseLogOptions(const core::ConfigNode& root, TrialOptions* o) {
  if (root.Has("log_period_s") && root.Has("log")) {
    root.Child("log_period_s")
        .Fail("the log period is given twice: keep log.period_s (log_period_s is its older name)");
  }
  if (root.Has("log_period_s")) o->log_period_s = Period(root.Child("log_period_s"));
  if (!root.Has("log")) return;
  const core::ConfigNode log = root.Child("log");
  log.ExpectKeys({"period_s", "columns"});
  if (log.Has("period_s")) o->log_period_s = Period(log.Child("period_s"));
  if (!log.Has("columns")) return;
  const core::ConfigNode columns = log.Child("columns");
  const std::vector<core::ConfigNode> elements = columns.Elements();  // refuses a non-list
  if (elements.empty())
    columns.Fail("an empty list (t is always written; '*' selects every column)");
  o->log_columns.clear();
  for (const core::ConfigNode& c : elements) {
    const std::string pattern = c.AsString();
    if (!IsTrajectoryColumnPattern(pattern)) {
      c.Fail("'" + pattern +
             "' matches no trajectory.csv column (docs/FORMATS.md lists them; '*' "
             "matches any run of characters, e.g. 'ee_*')");
    }
    o->log_columns.push_back(pattern);
  }
}

TrialLog::TrialLog(const std::filesystem::path& out_dir, int states, int tasks,
                   const std::vector<std::string>& columns)
    : trajectory_(out_dir / "trajectory.csv"),
      events_(out_dir / "events.csv"),
      states_(states),
      tasks_(tasks > 1 ? tasks : 0) {
  const std::vector<std::string> all = TrajectoryColumns(states, tasks);
  selected_ = TrajectoryColumnSelection(all, columns);
  std::vector<std::string> names;
  for (const int i : selected_) names.push_back(all[static_cast<std::size_t>(i)]);
  core::WriteCsvHeader(trajectory_.stream(), names);
  events_.stream() << "t,event,value,detail\n";
  row_.resize(static_cast<Eigen::Index>(all.size()));
  // the longest shortest-round-trip double is 24 characters (-2.2250738585072014e-308), plus a
  // separator: the buffer never grows after this
  text_.reserve(25 * selected_.size() + 1);
}

void TrialLog::Row(const TrajectoryRow& r) {
  int at = 0;
  row_(at++) = r.t;
  row_(at++) = r.mode;
  row_(at++) = r.phase;
  row_(at++) = r.gripper ? 1 : 0;
  row_(at++) = r.grasped ? 1 : 0;
  row_(at++) = r.success ? 1 : 0;
  at = PutPose(&row_, at, r.cmd);
  at = PutPose(&row_, at, r.sent);
  at = PutPose(&row_, at, r.received);
  row_(at++) = r.uplink_age_s;
  row_(at++) = r.downlink_age_s;
  at = PutPose(&row_, at, r.ref);
  at = PutPose(&row_, at, r.ee);
  for (const Eigen::VectorXd* v :
       {r.master_q, r.master_qd, r.master_tau, r.remote_q, r.remote_qd, r.remote_tau}) {
    at = PutVector(&row_, at, *v);
  }
  row_(at++) = r.valve_angle;
  row_(at++) = r.contacts;
  row_(at++) = r.task;
  row_(at++) = r.state;
  row_(at++) = r.fallback ? 1 : 0;
  row_(at++) = r.support_distance;
  row_(at++) = r.vf_phase;
  row_(at++) = r.alpha;
  row_(at++) = r.ref_std_m;
  if (states_ > 0) {
    if (r.occupancy != nullptr && r.occupancy->size() == states_) {
      row_.segment(at, states_) = *r.occupancy;
    } else {
      row_.segment(at, states_).setZero();
    }
    at += states_;
  }
  if (tasks_ > 0) {
    if (r.task_probability != nullptr && r.task_probability->size() == tasks_) {
      row_.segment(at, tasks_) = *r.task_probability;
    } else {
      row_.segment(at, tasks_).setZero();
    }
  }
  // "{}": the shortest round-trip form, the text core::FormatNumber gives
  text_.clear();
  for (std::size_t k = 0; k < selected_.size(); ++k) {
    if (k > 0) text_.push_back(',');
    fmt::format_to(std::back_inserter(text_), FMT_COMPILE("{}"), row_(selected_[k]));
  }
  text_.push_back('\n');
  trajectory_.stream().write(text_.data(), static_cast<std::streamsize>(text_.size()));
}

void TrialLog::Event(double t, const std::string& event, double value, const std::string& detail) {
  events_.stream() << core::FormatNumber(t) << ',' << event << ',' << core::FormatNumber(value)
                   << ',' << detail << '\n';
}

void TrialLog::Commit() {
  trajectory_.Commit();
  events_.Commit();
}

namespace {

// frames.csv: the static frames of `ids`, posed with `objects`
void WriteStaticFrames(const std::filesystem::path& out_dir,
                       const std::vector<teleop::TaskFrameId>& ids,
                       const teleop::TaskObjects& objects, double theta0, double open) {
  core::AtomicFile frames(out_dir / "frames.csv");
  core::WriteCsvHeader(frames.stream(), {"demo", "frame", "x", "y", "z", "qw", "qx", "qy", "qz"});
  for (std::size_t j = 0; j < ids.size(); ++j) {
    if (teleop::TaskFrameMoves(ids[j])) continue;
    const core::Pose X = teleop::TaskFramePose(ids[j], objects, theta0, open);
    Eigen::VectorXd f(9);
    f << 1, static_cast<double>(j + 1), X.p, X.q;
    core::WriteCsvRow(frames.stream(), f);
  }
  frames.Commit();
}

// frames_moving.csv: the moving frames of `ids` at every sample
void WriteMovingFrames(const std::filesystem::path& out_dir,
                       const std::vector<teleop::TaskFrameId>& ids,
                       const std::vector<DemoSample>& demo, double period_s, double theta0,
                       double open) {
  core::AtomicFile moving(out_dir / "frames_moving.csv");
  core::WriteCsvHeader(moving.stream(),
                       {"demo", "frame", "t", "x", "y", "z", "qw", "qx", "qy", "qz"});
  for (std::size_t j = 0; j < ids.size(); ++j) {
    if (!teleop::TaskFrameMoves(ids[j])) continue;
    core::Quat4 previous = core::Quat4::Zero();
    for (const DemoSample& s : demo) {
      const core::Pose X = teleop::TaskFramePose(ids[j], s.objects, theta0, open);
      previous = previous.isZero() ? X.q : core::QuatSameHemisphere(X.q, previous);
      Eigen::VectorXd f(10);
      f << 1, static_cast<double>(j + 1), s.t - demo.front().t + period_s, X.p, previous;
      core::WriteCsvRow(moving.stream(), f);
    }
  }
  moving.Commit();
}

}  // namespace

void WriteDemonstration(const std::filesystem::path& out_dir, const std::vector<DemoSample>& demo,
                        const TrialOptions& options, const teleop::TaskObjects& objects) {
  const double period_s = options.demonstration_period_s;
  core::AtomicFile file(out_dir / "demonstration.csv");
  core::WriteCsvHeader(file.stream(), {"t", "x", "y", "z", "qw", "qx", "qy", "qz", "gripper"});
  Eigen::VectorXd row(9);
  core::Quat4 previous = demo.empty() ? core::Quat4(1, 0, 0, 0) : demo.front().X.q;
  for (const DemoSample& s : demo) {
    previous = core::QuatSameHemisphere(s.X.q, previous);
    row << s.t - demo.front().t + period_s, s.X.p, previous, s.gripper ? 1 : 0;
    core::WriteCsvRow(file.stream(), row);
  }
  file.Commit();
  std::vector<teleop::TaskFrameId> ids;
  for (const std::string& name : options.demonstration_frames) {
    ids.push_back(*teleop::FindTaskFrame(options.task, name));
  }
  if (ids.empty()) {
    ids = teleop::DefaultTaskFrames(options.task, options.task == teleop::TaskKind::kValve ? 2 : 1);
  }
  const double theta0 = options.valve_angle_rad, open = options.success.open_angle_rad;
  WriteStaticFrames(out_dir, ids, objects, theta0, open);
  bool any_moving = false;
  for (const teleop::TaskFrameId id : ids) any_moving |= teleop::TaskFrameMoves(id);
  if (any_moving && !demo.empty()) WriteMovingFrames(out_dir, ids, demo, period_s, theta0, open);
}

std::string MetricsJson(const TrialOptions& options, const TrialResult& r) {
  nlohmann::ordered_json m;
  m["trial"] = options.name;
  m["task"] = std::string(teleop::TaskName(options.task));
  m["mode"] = options.assistance.mode;
  m["complete"] = r.complete;
  if (!r.complete) m["divergence"] = r.divergence;
  m["success"] = r.success;
  m["completion_time_s"] = r.completion_time_s;
  m["sim_time_s"] = r.sim_time_s;
  m["steps"] = r.steps;
  m["end_error_m"] = r.end_error_m;
  m["final_error_m"] = r.final_error_m;
  m["final_valve_angle_rad"] = r.final_valve_angle_rad;
  m["trajectory_rmse_m"] = r.trajectory_rmse_m;
  m["max_torque_fraction"] = r.max_torque_fraction;
  m["max_joint_speed_fraction"] = r.max_joint_speed_fraction;
  m["over_speed_ticks"] = r.over_speed_ticks;
  m["saturated_steps"] = r.saturated_steps;
  m["mujoco_warnings"] = r.mujoco_warnings;
  m["grasps"] = r.grasps;
  m["releases"] = r.releases;
  m["mode_switches"] = r.mode_switches;
  m["fallback_ticks"] = r.fallback_ticks;
  m["max_torque_step_fraction"] = r.max_torque_step_fraction;
  m["operator_corrections"] = r.operator_corrections;
  m["operator_failed_attempts"] = r.operator_failed_attempts;
  m["operator_gave_up"] = r.operator_gave_up;
  m["operator_gave_up_time_s"] = r.operator_gave_up_time_s;
  m["operator_adapted_time_s"] = r.operator_adapted_time_s;
  m["uplink"] = ChannelJson(r.uplink);
  m["downlink"] = ChannelJson(r.downlink);
  m["video_frames"] = r.video_frames;
  // wall time differs run to run: kept out, so that reruns are byte-identical
  return m.dump(2) + "\n";
}

std::string ManifestJson(const TrialOptions& options, const std::string& resolved_config) {
  nlohmann::ordered_json m;
  m["program"] = "teleassist";
  m["version"] = TELEASSIST_VERSION;
  m["git_commit"] = TELEASSIST_GIT_COMMIT;
  m["mujoco_version"] = mj_versionString();
  m["seed"] = options.seed;
  m["config_hash_fnv1a64"] = core::Fnv1a64(resolved_config);
  return m.dump(2) + "\n";
}

}  // namespace teleassist::experiments::internal

namespace teleassist::experiments {
namespace {

namespace fs = std::filesystem;

// FNV-1a 64 of a file's content, read in chunks (the value core::Fnv1a64 gives for its text)
std::string FileHash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw core::IoError(file.string(), "cannot read");
  std::uint64_t h = 14695981039346656037ull;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(chunk[i]);
      h *= 1099511628211ull;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

bool Listed(const fs::path& relative) {
  const std::string name = relative.filename().string();
  if (name.empty() || name.front() == '.') return false;  // an AtomicFile's temporary
  const std::string whole = relative.generic_string();
  return whole != "outputs.json" && whole != "trial.log" && whole != "run.json";
}

}  // namespace

void WriteOutputsManifest(const fs::path& trial_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(trial_dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const fs::path relative = it->path().lexically_relative(trial_dir);
    if (Listed(relative)) names.push_back(relative.generic_string());
  }
  if (ec) throw core::IoError(trial_dir.string(), "cannot list the outputs: " + ec.message());
  std::sort(names.begin(), names.end());
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const std::string& name : names) {
    nlohmann::ordered_json f;
    f["name"] = name;
    f["bytes"] = fs::file_size(trial_dir / name);
    f["fnv1a64"] = FileHash(trial_dir / name);
    files.push_back(f);
  }
  nlohmann::ordered_json m;
  m["format"] = "teleassist-outputs/1";
  m["files"] = files;
  core::WriteFileAtomically(trial_dir / "outputs.json", m.dump(2) + "\n");
}

std::string OutputsProblem(const fs::path& trial_dir, bool check_hashes) {
  const fs::path manifest = trial_dir / "outputs.json";
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) return "no outputs.json (unfinished or damaged)";
  const nlohmann::json m = nlohmann::json::parse(core::ReadFile(manifest), nullptr, false);
  if (m.is_discarded() || !m.contains("files") || !m["files"].is_array()) {
    return "outputs.json is not an outputs manifest";
  }
  for (const nlohmann::json& f : m["files"]) {
    if (!f.contains("name") || !f["name"].is_string() || !f.contains("bytes") ||
        !f["bytes"].is_number_unsigned() || !f.contains("fnv1a64") || !f["fnv1a64"].is_string()) {
      return "outputs.json has a malformed entry";
    }
    const std::string name = f["name"];
    const fs::path file = trial_dir / name;
    if (!fs::is_regular_file(file, ec)) return name + " is missing";
    const std::uintmax_t bytes = fs::file_size(file, ec);
    if (ec || bytes != f["bytes"].get<std::uintmax_t>()) {
      return name + " has " + std::to_string(bytes) + " bytes, outputs.json says " +
             std::to_string(f["bytes"].get<std::uintmax_t>());
    }
    if (check_hashes && FileHash(file) != f["fnv1a64"].get<std::string>()) {
      return name + ": its content differs from outputs.json's hash";
    }
  }
  return "";
}

}  // namespace teleassist::experiments
