#include "teleassist/operators/recorded_operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::operators {
namespace {

const char* const kKnownColumns[] = {"t",  "x",  "y",   "z",   "qw",  "qx",  "qy",      "qz",  "dx",
                                     "dy", "dz", "dqw", "dqx", "dqy", "dqz", "gripper", "mode"};

/// Throws at the header's line:column for a column a recording does not have (docs/FORMATS.md:
/// any other column is an error; `grip` for `gripper` would otherwise be ignored).
void CheckColumns(const core::CsvTable& table, const std::string& text) {
  // the header: the first line neither blank nor a '#' comment, as core::ParseCsv reads it
  std::size_t begin = 0;
  int line = 1;
  for (;; ++line) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::size_t first = text.find_first_not_of(" \t\r", begin);
    if (end == text.size() || (first < end && text[first] != '#')) break;
    begin = end + 1;
  }
  std::size_t at = begin;  // start of the current field in the header line
  for (const std::string& column : table.columns) {
    const std::size_t start = text.find_first_not_of(" \t", at);
    bool known = false;
    for (const char* k : kKnownColumns) known = known || column == k;
    if (!known) {
      throw core::FileFormatError(
          table.file, std::to_string(line) + ":" + std::to_string(start - begin + 1),
          "unknown column '" + core::EchoValue(column) +
              "' (a recording has t,x,y,z,qw,qx,qy,qz and optionally gripper, mode and "
              "dx,dy,dz,dqw,dqx,dqy,dqz (ignored))");
    }
    at = text.find(',', at) + 1;
  }
}

Recording FromTable(const core::CsvTable& table, const std::string& text) {
  const std::string& file = table.file;
  // required columns first, so a missing one is reported before any row
  const int it = table.ColumnIndex("t");
  const int ix = table.ColumnIndex("x"), iy = table.ColumnIndex("y"), iz = table.ColumnIndex("z");
  const int iqw = table.ColumnIndex("qw"), iqx = table.ColumnIndex("qx");
  const int iqy = table.ColumnIndex("qy"), iqz = table.ColumnIndex("qz");
  CheckColumns(table, text);
  const int igripper = table.HasColumn("gripper") ? table.ColumnIndex("gripper") : -1;
  const int imode = table.HasColumn("mode") ? table.ColumnIndex("mode") : -1;

  Recording rec;
  rec.source = file;
  const int n = static_cast<int>(table.values.rows());
  rec.t.reserve(n);
  rec.pose.reserve(n);
  for (int r = 0; r < n; ++r) {
    const std::string line = std::to_string(table.line_of_row[r]);
    const auto value = [&](int c) { return table.values(r, c); };
    const double t = value(it);
    if (r > 0 && !(t > rec.t.back())) {
      throw core::FileFormatError(
          file, line,
          "column 't': time " + core::FormatNumber(t) + " is not after the previous sample's " +
              core::FormatNumber(rec.t.back()) + " (times must increase strictly)");
    }
    core::Pose X;
    X.p << value(ix), value(iy), value(iz);
    const core::Quat4 q(value(iqw), value(iqx), value(iqy), value(iqz));
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kRecordingQuatNormTolerance)) {
      throw core::FileFormatError(file, line,
                                  "quaternion (qw, qx, qy, qz) has norm " +
                                      core::FormatNumber(norm) + ", expected 1 (within " +
                                      core::FormatNumber(kRecordingQuatNormTolerance) + ")");
    }
    X.q = q / norm;
    if (!rec.pose.empty()) X.q = core::QuatSameHemisphere(X.q, rec.pose.back().q);
    if (igripper >= 0) {
      const double g = value(igripper);
      if (g != 0.0 && g != 1.0) {
        throw core::FileFormatError(
            file, line,
            "column 'gripper': expected 0 (open) or 1 (closed), got " + core::FormatNumber(g));
      }
      rec.gripper.push_back(g == 1.0);
    }
    if (imode >= 0) {
      const double m = value(imode);
      if (!(m >= 0.0 && m < 1e6 && m == std::floor(m))) {
        throw core::FileFormatError(
            file, line,
            "column 'mode': expected a mode index (0 dc, 1 sc, 2 ac, 3 vfc, "
            "then the other registered modes), got " +
                core::FormatNumber(m));
      }
      rec.mode.push_back(static_cast<int>(m));
    }
    rec.t.push_back(t);
    rec.pose.push_back(X);
  }
  if (n < 2) {
    throw core::FileFormatError(
        file, "",
        std::to_string(n) + (n == 1 ? " sample" : " samples") + ": a recording needs at least 2");
  }
  return rec;
}

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("RecordedOperator::Reset(): " + what);
}

}  // namespace

Recording ReadRecording(const std::filesystem::path& path) {
  return ParseRecording(core::ReadFile(path), path.string());
}

Recording ParseRecording(const std::string& text, const std::string& file) {
  return FromTable(core::ParseCsv(text, file), text);
}

void CheckRecordingModes(const Recording& recording, const teleop::ModeNames& modes) {
  for (std::size_t i = 0; i < recording.mode.size(); ++i) {
    const int m = recording.mode[i];
    if (m >= 0 && m < static_cast<int>(modes.size())) continue;
    std::string known;
    for (std::size_t k = 0; k < modes.size(); ++k) {
      known += (known.empty() ? "" : ", ") + std::to_string(k) + " " + modes[k];
    }
    throw core::FileFormatError(recording.source, "",
                                "column 'mode': sample " + std::to_string(i + 1) +
                                    " (t = " + core::FormatNumber(recording.t[i]) +
                                    " s) requests mode " + std::to_string(m) +
                                    ", which is not registered (" + known + ")");
  }
}

Recording LoadRecording(const RecordedOptions& options, DerivedGrip* grip) {
  Recording rec = ReadRecording(options.file);
  if (grip != nullptr) *grip = DerivedGrip{};
  if (!options.derive_gripper || !rec.gripper.empty()) return rec;
  const int demo = options.demo > 0 ? options.demo : DemoIndexFromName(options.file);
  if (demo < 1) {
    throw core::FileFormatError(options.file.string(), "",
                                "cannot derive the gripper: which demonstration of the frames "
                                "file is this? (name it demo_N.csv or set operator.recorded.demo)");
  }
  const std::filesystem::path frames =
      options.frames.empty() ? options.file.parent_path() / "frames.csv" : options.frames;
  const RecordingFrames f = ReadRecordingFrames(frames, demo);
  const DerivedGrip g = DeriveGripper(&rec, f.handle.p, f.open.p, options.derivation);
  if (grip != nullptr) *grip = g;
  return rec;
}

namespace {

std::filesystem::path ResolveAgainst(const core::ConfigNode& node, const std::string& key) {
  const std::filesystem::path file = node.GetString(key);
  return file.is_absolute() ? file : std::filesystem::path(node.file()).parent_path() / file;
}

// gripper, frames, demo, dwell, posture
void ParseDerivation(const core::ConfigNode& node, RecordedOptions* o) {
  const std::string gripper = node.GetString("gripper", "column");
  if (gripper != "column" && gripper != "derive") {
    node.Child("gripper").Fail("unknown gripper source '" + gripper +
                               "' (expected one of: column, derive)");
  }
  o->derive_gripper = gripper == "derive";
  if (node.Has("frames")) o->frames = ResolveAgainst(node, "frames");
  o->demo = node.GetInt("demo", o->demo);
  if (o->demo < 0)
    node.Child("demo").Fail("must be a demonstration number >= 1 (0: from the name)");
  if (node.Has("dwell")) {
    const core::ConfigNode dwell = node.Child("dwell");
    dwell.ExpectKeys({"speed_m_s", "time_s", "distance_m"});
    GripperDerivation& d = o->derivation;
    d.speed_m_s = dwell.GetDouble("speed_m_s", d.speed_m_s);
    d.dwell_s = dwell.GetDouble("time_s", d.dwell_s);
    d.distance_m = dwell.GetDouble("distance_m", d.distance_m);
    if (!(d.speed_m_s > 0.0)) dwell.Child("speed_m_s").Fail("must be > 0");
    if (!(d.dwell_s >= 0.0)) dwell.Child("time_s").Fail("must be >= 0");
    if (!(d.distance_m > 0.0)) dwell.Child("distance_m").Fail("must be > 0");
  }
  const std::string posture = node.GetString("posture", "config");
  if (posture != "config" && posture != "path") {
    node.Child("posture").Fail("unknown posture source '" + posture +
                               "' (expected one of: config, path)");
  }
  o->posture_from_path = posture == "path";
}

}  // namespace

RecordedOptions ParseRecordedOptions(const core::ConfigNode& node, const teleop::ModeNames& modes) {
  node.ExpectKeys({"file", "start_s", "time_scale", "interpolation", "schedule", "gripper",
                   "frames", "demo", "dwell", "posture"});
  RecordedOptions o;
  o.file = ResolveAgainst(node, "file");
  o.start_s = node.GetDouble("start_s", o.start_s);
  if (!(o.start_s >= 0.0)) {
    node.Child("start_s").Fail("must be a time >= 0 s, got " + core::FormatNumber(o.start_s));
  }
  o.time_scale = node.GetDouble("time_scale", o.time_scale);
  if (!(o.time_scale > 0.0)) {
    node.Child("time_scale")
        .Fail("must be a playback rate > 0, got " + core::FormatNumber(o.time_scale));
  }
  const std::string interpolation = node.GetString("interpolation", "linear");
  if (interpolation != "linear" && interpolation != "hold") {
    node.Child("interpolation")
        .Fail("unknown interpolation '" + interpolation + "' (expected one of: linear, hold)");
  }
  o.hold = interpolation == "hold";
  if (node.Has("schedule")) o.schedule = ParseModeSchedule(node.Child("schedule"), {}, modes);
  ParseDerivation(node, &o);
  return o;
}

void RecordedOperator::Reset(const Recording& recording, const RecordedOptions& options) {
  const std::size_t n = recording.t.size();
  Require(n >= 2, "the recording has " + std::to_string(n) + " samples, needs at least 2");
  Require(recording.pose.size() == n, "pose and t differ in length");
  Require(recording.gripper.empty() || recording.gripper.size() == n,
          "gripper and t differ in length");
  Require(recording.mode.empty() || recording.mode.size() == n, "mode and t differ in length");
  for (std::size_t i = 0; i < n; ++i) {
    Require(std::isfinite(recording.t[i]) && (i == 0 || recording.t[i] > recording.t[i - 1]),
            "times must be finite and strictly increasing (sample " + std::to_string(i) + ")");
    Require(std::abs(recording.pose[i].q.norm() - 1.0) <= kRecordingQuatNormTolerance,
            "quaternion of sample " + std::to_string(i) + " is not unit");
    Require(recording.mode.empty() || recording.mode[i] >= 0,
            "negative mode in sample " + std::to_string(i));
  }
  Require(options.time_scale > 0.0 && std::isfinite(options.time_scale),
          "time_scale must be finite and > 0");
  Require(options.start_s >= 0.0 && std::isfinite(options.start_s),
          "start_s must be finite and >= 0");
  for (const ModeSwitch& s : options.schedule) {
    Require(s.after_phase.empty(),
            "a recorded operator's schedule is by time only (after '" + s.after_phase + "')");
    Require(s.time_s >= 0.0, "a scheduled switch needs time_s >= 0");
  }
  recording_ = recording;
  // normalised and each in the hemisphere of the previous, so the slerp takes the shorter way
  for (std::size_t i = 0; i < n; ++i) {
    recording_.pose[i].q = core::QuatNormalized(recording_.pose[i].q);
    if (i > 0) {
      recording_.pose[i].q =
          core::QuatSameHemisphere(recording_.pose[i].q, recording_.pose[i - 1].q);
    }
  }
  options_ = options;
  scheduler_.Reset(options.schedule, std::vector<int>(options.schedule.size(), -1));
  last_mode_ = -1;
  reset_ = true;
}

int RecordedOperator::SampleAtOrBefore(double t_rec) const {
  const std::vector<double>& t = recording_.t;
  const auto it = std::upper_bound(t.begin(), t.end(), t_rec);
  if (it == t.begin()) return 0;
  return static_cast<int>(it - t.begin()) - 1;
}

void RecordedOperator::EvaluateAt(double t_rec, core::Pose* X, teleop::Vector6d* V) const {
  const int n = static_cast<int>(recording_.t.size());
  const int i = SampleAtOrBefore(t_rec);
  if (t_rec <= recording_.t.front() || i >= n - 1) {
    // hold the first pose before the recording, the last after it
    if (X != nullptr)
      *X = t_rec <= recording_.t.front() ? recording_.pose.front() : recording_.pose.back();
    if (V != nullptr) V->setZero();
    return;
  }
  const core::Pose& a = recording_.pose[i];
  const core::Pose& b = recording_.pose[i + 1];
  const double dt = recording_.t[i + 1] - recording_.t[i];
  const double u = (t_rec - recording_.t[i]) / dt;
  // linear position, slerp orientation: q(u) = Exp(u r) ⊗ q_a with r = Log(q_b ⊗ q_a*) in W
  const Eigen::Vector3d dp = b.p - a.p;
  const Eigen::Vector3d r = core::QuatLog(core::QuatMultiply(b.q, core::QuatConjugate(a.q)));
  if (X != nullptr) {
    X->p = a.p + u * dp;
    X->q = core::QuatMultiply(core::QuatExp(u * r), a.q);
  }
  if (V != nullptr) {
    V->head<3>() = dp / dt;
    V->tail<3>() = r / dt;
  }
}

core::Pose RecordedOperator::PoseAt(double t_rec) const {
  core::Pose X;
  EvaluateAt(t_rec, &X, nullptr);
  return X;
}

double RecordedOperator::duration_s() const {
  return options_.start_s + (recording_.t.back() - recording_.t.front()) / options_.time_scale;
}

core::Status RecordedOperator::Step(const OperatorInput& input, OperatorOutput* output) {
  if (!reset_) return core::Status::kNotReset;
  const double t = input.time;
  if (!std::isfinite(t)) return core::Status::kNotFinite;
  const double t_rec = recording_.t.front() + options_.time_scale * (t - options_.start_s);
  if (options_.hold) {
    output->X_cmd = recording_.pose[SampleAtOrBefore(t_rec)];
    output->V_cmd.setZero();
  } else {
    EvaluateAt(t_rec, &output->X_cmd, &output->V_cmd);
    output->V_cmd *= options_.time_scale;
  }
  if (t < options_.start_s) {
    output->phase = 0;
    output->done = false;
  } else if (t_rec < recording_.t.back()) {
    output->phase = 1;
    output->done = false;
  } else {
    output->phase = 2;
    output->done = true;
  }
  // gripper and mode: sample-and-hold
  const int i = SampleAtOrBefore(t_rec);
  output->gripper_closed = !recording_.gripper.empty() && recording_.gripper[i];
  output->mode_request = -1;
  if (!recording_.mode.empty() && recording_.mode[i] != last_mode_) {
    last_mode_ = recording_.mode[i];
    output->mode_request = last_mode_;
  } else {
    output->mode_request = scheduler_.Poll(t);
  }
  return core::Status::kOk;
}

const char* RecordedOperator::PhaseName(int index) const {
  switch (index) {
    case 0:
      return "hold";
    case 1:
      return "replay";
    case 2:
      return "done";
    default:
      return "unknown";
  }
}

}  // namespace teleassist::operators
