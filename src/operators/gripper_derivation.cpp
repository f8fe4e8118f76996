// The grasp and the release of a recording without a gripper column (gripper_derivation.hpp).
#include "teleassist/operators/gripper_derivation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/operators/recorded_operator.hpp"

namespace teleassist::operators {
namespace {

// central-difference speed of every sample (one-sided at the ends)
std::vector<double> Speeds(const Recording& r) {
  const std::size_t n = r.t.size();
  std::vector<double> v(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
    if (b > a) v[i] = (r.pose[b].p - r.pose[a].p).norm() / (r.t[b] - r.t[a]);
  }
  return v;
}

struct Run {
  int first = -1, last = -1;
};

// the dwells at `point` from sample `from` on, in order
std::vector<Run> Dwells(const Recording& r, const std::vector<double>& speed,
                        const Eigen::Vector3d& point, int from, const GripperDerivation& o) {
  std::vector<Run> runs;
  const int n = static_cast<int>(r.t.size());
  int first = -1;
  for (int i = from; i <= n; ++i) {
    const bool in = i < n && speed[static_cast<std::size_t>(i)] <= o.speed_m_s &&
                    (r.pose[static_cast<std::size_t>(i)].p - point).norm() <= o.distance_m;
    if (in && first < 0) first = i;
    if (!in && first >= 0) {
      const int last = i - 1;
      if (r.t[static_cast<std::size_t>(last)] - r.t[static_cast<std::size_t>(first)] >=
          o.dwell_s - 1e-9) {
        runs.push_back({first, last});
      }
      first = -1;
    }
  }
  return runs;
}

double ClosestApproach(const Recording& r, const Eigen::Vector3d& point, int from) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = static_cast<std::size_t>(from); i < r.pose.size(); ++i)
    d = std::min(d, (r.pose[i].p - point).norm());
  return d;
}

std::string Describe(const GripperDerivation& o) {
  return "speed <= " + core::FormatNumber(o.speed_m_s) +
         " m/s for >= " + core::FormatNumber(o.dwell_s) + " s within " +
         core::FormatNumber(o.distance_m) + " m";
}

}  // namespace

DerivedGrip DeriveGrip(const Recording& recording, const Eigen::Vector3d& handle,
                       const Eigen::Vector3d& open, const GripperDerivation& o) {
  if (!(o.speed_m_s > 0.0) || !(o.dwell_s >= 0.0) || !(o.distance_m > 0.0))
    throw std::invalid_argument("DeriveGrip(): speed_m_s and distance_m must be > 0, dwell_s >= 0");
  const std::vector<double> speed = Speeds(recording);
  const std::vector<Run> at_handle = Dwells(recording, speed, handle, 0, o);
  if (at_handle.empty()) {
    throw core::FileFormatError(
        recording.source, "",
        "cannot derive the grasp: the hand never dwells at the handle (frame 1; " + Describe(o) +
            "; closest approach " + core::FormatNumber(ClosestApproach(recording, handle, 0)) +
            " m)");
  }
  DerivedGrip g;
  g.close_index = at_handle.front().first;
  const std::vector<Run> at_open = Dwells(recording, speed, open, at_handle.front().last + 1, o);
  if (at_open.empty()) {
    throw core::FileFormatError(
        recording.source, "",
        "cannot derive the release: after the grasp at t = " +
            core::FormatNumber(recording.t[static_cast<std::size_t>(g.close_index)]) +
            " s the hand never dwells at the open pose (frame 2; " + Describe(o) +
            "; closest approach " +
            core::FormatNumber(ClosestApproach(recording, open, at_handle.front().last + 1)) +
            " m)");
  }
  g.open_index = at_open.back().last;
  g.close_t = recording.t[static_cast<std::size_t>(g.close_index)];
  g.open_t = recording.t[static_cast<std::size_t>(g.open_index)];
  return g;
}

DerivedGrip DeriveGripper(Recording* recording, const Eigen::Vector3d& handle,
                          const Eigen::Vector3d& open, const GripperDerivation& options) {
  const DerivedGrip g = DeriveGrip(*recording, handle, open, options);
  recording->gripper.assign(recording->t.size(), false);
  for (int i = g.close_index; i <= g.open_index; ++i)
    recording->gripper[static_cast<std::size_t>(i)] = true;
  return g;
}

RecordingFrames ReadRecordingFrames(const std::filesystem::path& frames_csv, int demo) {
  const core::CsvTable table = core::ReadCsv(frames_csv);
  const int idemo = table.ColumnIndex("demo"), iframe = table.ColumnIndex("frame");
  const int ix = table.ColumnIndex("x"), iy = table.ColumnIndex("y"), iz = table.ColumnIndex("z");
  const int iqw = table.ColumnIndex("qw"), iqx = table.ColumnIndex("qx");
  const int iqy = table.ColumnIndex("qy"), iqz = table.ColumnIndex("qz");
  RecordingFrames f;
  bool have[2] = {false, false};
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    const auto v = [&](int c) { return table.values(r, c); };
    const double frame = v(iframe);
    if (v(idemo) != demo || (frame != 1.0 && frame != 2.0)) continue;
    core::Pose X;
    X.p << v(ix), v(iy), v(iz);
    X.q = core::Quat4(v(iqw), v(iqx), v(iqy), v(iqz));
    if (!(X.q.norm() > 0.0)) {
      throw core::FileFormatError(frames_csv.string(),
                                  std::to_string(table.line_of_row[static_cast<std::size_t>(r)]),
                                  "quaternion (qw, qx, qy, qz) is zero");
    }
    X.q.normalize();
    const int k = frame == 1.0 ? 0 : 1;
    (k == 0 ? f.handle : f.open) = X;
    have[k] = true;
  }
  for (int k = 0; k < 2; ++k) {
    if (!have[k]) {
      throw core::FileFormatError(frames_csv.string(), "",
                                  "demonstration " + std::to_string(demo) + " has no frame " +
                                      std::to_string(k + 1) +
                                      " (the gripper is derived from frame 1, the handle, and "
                                      "frame 2, the open pose)");
    }
  }
  return f;
}

int DemoIndexFromName(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  const std::string prefix = "demo_", suffix = ".csv";
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return 0;
  }
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.empty() || digits.size() > 6 ||
      digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') {
    return 0;
  }
  return std::stoi(digits);
}

}  // namespace teleassist::operators
