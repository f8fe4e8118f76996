#include "teleassist/hsmm/demonstration_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::hsmm {

const std::vector<std::string> kDemoPoseColumns = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
const std::vector<std::string> kDemoAnnotationColumns = {"gripper", "mode"};
const std::vector<std::string> kDemoVelocityColumns = {"dx",  "dy",  "dz", "dqw",
                                                       "dqx", "dqy", "dqz"};
const std::vector<std::string> kFramesColumns = {"demo", "frame", "x",  "y", "z",
                                                 "qw",   "qx",    "qy", "qz"};
const std::vector<std::string> kMovingFramesColumns = {"demo", "frame", "t",  "x",  "y",
                                                       "z",    "qw",    "qx", "qy", "qz"};
const char* const kMovingFramesFile = "frames_moving.csv";

namespace {

using core::FileFormatError;
using core::FormatNumber;

std::string Join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

/// 1-based line of the header row: the first line that is neither blank nor a '#' comment, as
/// core::ParseCsv reads it.
int HeaderLine(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') return number;
  }
  return 1;
}

bool Contains(const std::vector<std::string>& items, const std::string& item) {
  return std::find(items.begin(), items.end(), item) != items.end();
}

/// The quaternion (w, x, y, z) of row r, normalised; throws when its norm is far from 1.
core::Quat4 CheckedUnitQuaternion(const core::CsvTable& table, const int columns[4],
                                  Eigen::Index r) {
  const core::Quat4 q(table.values(r, columns[0]), table.values(r, columns[1]),
                      table.values(r, columns[2]), table.values(r, columns[3]));
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kQuatNormTolerance)) {
    throw FileFormatError(table.file, std::to_string(table.line_of_row[r]),
                          "quaternion (qw, qx, qy, qz) has norm " + FormatNumber(norm) +
                              ", expected 1 (within " + FormatNumber(kQuatNormTolerance) + ")");
  }
  return RenormaliseQuaternion(q);
}

/// A value of an id column that must be a positive integer.
int PositiveIntegerId(const core::CsvTable& table, int column, Eigen::Index r) {
  const double value = table.values(r, column);
  if (!(value >= 1.0 && value <= 1e9 && value == std::floor(value))) {
    throw FileFormatError(table.file, std::to_string(table.line_of_row[r]),
                          "column '" + table.columns[column] + "': " + FormatNumber(value) +
                              " is not a positive integer");
  }
  return static_cast<int>(value);
}

std::string OrdinalSuffix(int n) {
  if (n % 100 >= 11 && n % 100 <= 13) return "th";
  switch (n % 10) {
    case 1:
      return "st";
    case 2:
      return "nd";
    case 3:
      return "rd";
    default:
      return "th";
  }
}

void CheckDemonstrationShape(const Demonstration& demo, const char* caller) {
  const Eigen::Index n = demo.pose.rows();
  if (demo.t.size() != n || demo.pose.cols() != 7) {
    throw std::invalid_argument(
        fmt::format("{}(): t has {} entries and pose is {}x{}, expected {} "
                    "entries and {}x7",
                    caller, demo.t.size(), n, demo.pose.cols(), n, n));
  }
  if (demo.velocity.size() != 0 && (demo.velocity.rows() != n || demo.velocity.cols() != 7)) {
    throw std::invalid_argument(fmt::format("{}(): velocity is {}x{}, expected empty or {}x7",
                                            caller, demo.velocity.rows(), demo.velocity.cols(), n));
  }
  if (demo.gripper.size() != 0 && demo.gripper.size() != n) {
    throw std::invalid_argument(fmt::format("{}(): gripper has {} entries, expected empty or {}",
                                            caller, demo.gripper.size(), n));
  }
}

/// The frame ids of a moving-frames table (over every demo).
std::set<int> MovingIds(const MovingFramesTable& moving) {
  std::set<int> ids;
  for (const auto& [demo, by_frame] : moving.tracks) {
    for (const auto& entry : by_frame) ids.insert(entry.first);
  }
  return ids;
}

/// Puts the moving frames of demo `id` into `demo` (frame_tracks, and frames[j] = the first
/// sample), checking that each track has exactly the demo's sample times.
void AttachMoving(const MovingFramesTable& moving, const std::set<int>& moving_ids, int id,
                  const std::string& how_named, Demonstration* demo) {
  if (moving_ids.empty()) return;
  const auto found = moving.tracks.find(id);
  demo->frame_tracks.assign(demo->frames.size(), Eigen::MatrixXd());
  for (const int frame : moving_ids) {
    const bool have = found != moving.tracks.end() && found->second.count(frame) != 0;
    if (!have) {
      throw FileFormatError(moving.file, "",
                            fmt::format("no rows for demo {} frame {} ({}), which is a moving "
                                        "frame in other demos",
                                        id, frame, how_named));
    }
    const MovingFramesTable::Track& tr = found->second.at(frame);
    const Eigen::Index n = demo->t.size();
    if (tr.t.size() != n) {
      throw FileFormatError(moving.file, std::to_string(tr.line.front()),
                            fmt::format("demo {} frame {} has {} samples, {} has {} (a moving "
                                        "frame needs a row at every sample)",
                                        id, frame, tr.t.size(), how_named, n));
    }
    for (Eigen::Index r = 0; r < n; ++r) {
      if (std::abs(tr.t(r) - demo->t(r)) > 1e-9) {
        throw FileFormatError(moving.file, std::to_string(tr.line[static_cast<size_t>(r)]),
                              fmt::format("demo {} frame {}: t = {} but sample {} of {} has "
                                          "t = {}",
                                          id, frame, FormatNumber(tr.t(r)), r + 1, how_named,
                                          FormatNumber(demo->t(r))));
      }
    }
    const size_t j = static_cast<size_t>(frame - 1);
    demo->frame_tracks[j] = tr.pose;
    demo->frames[j] = core::Pose::FromVector(tr.pose.row(0).transpose());
  }
}

/// Attaches frames to demonstrations whose ids are given; `require_all` also refuses rows of
/// demos that have no file (the folder case).
std::vector<Demonstration> AttachFrames(std::vector<Demonstration> demos,
                                        const std::vector<int>& ids,
                                        const std::vector<std::string>& how_named,
                                        const FramesTable& frames, const MovingFramesTable& moving,
                                        bool require_all, const std::filesystem::path& folder) {
  const std::set<int> moving_ids = MovingIds(moving);
  for (size_t i = 0; i < demos.size(); ++i) {
    const auto found = frames.poses.find(ids[i]);
    if (found != frames.poses.end()) {
      demos[i].frames = found->second;
    } else if (frames.poses.empty() && frames.num_frames > 0) {
      // every frame moves: placeholders, each set from its track by AttachMoving()
      demos[i].frames.assign(static_cast<size_t>(frames.num_frames), core::Pose());
    } else {
      throw FileFormatError(
          frames.file, "",
          "no frames for demo " + std::to_string(ids[i]) + " (" + how_named[i] + ")");
    }
    AttachMoving(moving, moving_ids, ids[i], how_named[i], &demos[i]);
  }
  if (require_all) {
    const std::set<int> have(ids.begin(), ids.end());
    for (const std::pair<const int, int>& entry : frames.first_line) {
      if (have.count(entry.first) == 0) {
        throw FileFormatError(
            frames.file, std::to_string(entry.second),
            "frames for demo " + std::to_string(entry.first) + " but there is no " +
                (folder / ("demo_" + std::to_string(entry.first) + ".csv")).string());
      }
    }
    for (const auto& [demo, by_frame] : moving.tracks) {
      if (have.count(demo) == 0) {
        throw FileFormatError(moving.file, std::to_string(by_frame.begin()->second.line.front()),
                              "moving frames for demo " + std::to_string(demo) +
                                  " but there is no " +
                                  (folder / ("demo_" + std::to_string(demo) + ".csv")).string());
      }
    }
  }
  return demos;
}

/// The table of a frames file without rows: every frame moves (the moving ids are 1..P), no demo
/// has static poses; an error when nothing moves.
FramesTable EveryFrameMoving(const std::string& file, const std::set<int>& moving_ids) {
  if (moving_ids.empty()) throw FileFormatError(file, "", "no frame rows");
  FramesTable frames;
  frames.file = file;
  frames.num_frames = static_cast<int>(moving_ids.size());
  if (*moving_ids.rbegin() != frames.num_frames) {
    std::vector<std::string> listed;
    for (const int frame : moving_ids) listed.push_back(std::to_string(frame));
    throw FileFormatError(file, "",
                          fmt::format("no frame rows, and {} has frames {} (frames are numbered "
                                      "1..P over both files)",
                                      kMovingFramesFile, Join(listed, ", ")));
  }
  return frames;
}

/// The moving frames beside a frames file, or an empty table when there is no such file.
MovingFramesTable MovingBeside(const std::filesystem::path& frames_file) {
  const std::filesystem::path file = frames_file.parent_path() / kMovingFramesFile;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return {};
  return ReadMovingFramesCsv(file);
}

}  // namespace

core::Quat4 RenormaliseQuaternion(const core::Quat4& q) {
  // quaternions already unit to rounding are kept bit for bit, so written files read back exactly
  const double norm = q.norm();
  return std::abs(norm - 1.0) <= kQuatRenormaliseAbove ? q : core::Quat4(q / norm);
}

Demonstration ParseDemonstrationCsv(const std::string& text, const std::string& file) {
  const core::CsvTable table = core::ParseCsv(text, file);
  const std::string header_line = std::to_string(HeaderLine(text));

  // columns: the pose ones are required, the velocity ones all or none, the annotations (what a
  // recording also carries, ignored by the learner) optional, nothing else
  for (const std::string& column : table.columns) {
    if (!Contains(kDemoPoseColumns, column) && !Contains(kDemoVelocityColumns, column) &&
        !Contains(kDemoAnnotationColumns, column)) {
      throw FileFormatError(file, header_line,
                            "unknown column '" + column + "' (a demonstration has " +
                                Join(kDemoPoseColumns, ",") + " and optionally " +
                                Join(kDemoVelocityColumns, ",") + " and " +
                                Join(kDemoAnnotationColumns, ","));
    }
  }
  for (const std::string& column : kDemoPoseColumns) {
    if (!table.HasColumn(column)) {
      throw FileFormatError(file, header_line,
                            "missing column '" + column + "' (a demonstration needs " +
                                Join(kDemoPoseColumns, ",") + ")");
    }
  }
  std::vector<std::string> velocity_present, velocity_missing;
  for (const std::string& column : kDemoVelocityColumns) {
    (table.HasColumn(column) ? velocity_present : velocity_missing).push_back(column);
  }
  const bool has_velocity = velocity_missing.empty();
  if (!velocity_present.empty() && !has_velocity) {
    throw FileFormatError(file, header_line,
                          "has velocity columns " + Join(velocity_present, ",") + " but not " +
                              Join(velocity_missing, ",") + " (give all seven or none)");
  }

  const Eigen::Index n = table.values.rows();
  if (n < 2) {
    throw FileFormatError(file, "",
                          "has " + std::to_string(n) + (n == 1 ? " sample" : " samples") +
                              ", a demonstration needs at least 2");
  }

  Demonstration demo;
  demo.source = file;
  demo.t = table.Column("t");
  demo.pose.resize(n, 7);
  for (int c = 0; c < 7; ++c) demo.pose.col(c) = table.Column(kDemoPoseColumns[c + 1]);
  if (has_velocity) {
    demo.velocity.resize(n, 7);
    for (int c = 0; c < 7; ++c) demo.velocity.col(c) = table.Column(kDemoVelocityColumns[c]);
  }
  if (table.HasColumn("gripper")) {
    demo.gripper = table.Column("gripper");
    for (Eigen::Index r = 0; r < n; ++r) {
      if (demo.gripper(r) != 0.0 && demo.gripper(r) != 1.0) {
        throw FileFormatError(file, std::to_string(table.line_of_row[r]),
                              "column 'gripper': " + FormatNumber(demo.gripper(r)) +
                                  " is neither 0 (open) nor 1 (closed)");
      }
    }
  }

  // times strictly increasing
  for (Eigen::Index r = 1; r < n; ++r) {
    if (!(demo.t(r) > demo.t(r - 1))) {
      throw FileFormatError(file, std::to_string(table.line_of_row[r]),
                            "t = " + FormatNumber(demo.t(r)) + " does not increase (line " +
                                std::to_string(table.line_of_row[r - 1]) +
                                " has t = " + FormatNumber(demo.t(r - 1)) + ")");
    }
  }

  // unit quaternions, each in the hemisphere of its predecessor (velocity sign follows)
  const int quaternion_columns[4] = {table.ColumnIndex("qw"), table.ColumnIndex("qx"),
                                     table.ColumnIndex("qy"), table.ColumnIndex("qz")};
  core::Quat4 previous = core::Quat4::Zero();
  for (Eigen::Index r = 0; r < n; ++r) {
    core::Quat4 q = CheckedUnitQuaternion(table, quaternion_columns, r);
    if (r > 0 && q.dot(previous) < 0.0) {
      q = -q;
      if (has_velocity) demo.velocity.block<1, 4>(r, 3) *= -1.0;
    }
    demo.pose.block<1, 4>(r, 3) = q.transpose();
    previous = q;
  }
  return demo;
}

Demonstration ReadDemonstrationCsv(const std::filesystem::path& path) {
  return ParseDemonstrationCsv(core::ReadFile(path), path.string());
}

FramesTable ParseFramesCsv(const std::string& text, const std::string& file,
                           const std::set<int>& moving_ids) {
  const core::CsvTable table = core::ParseCsv(text, file);
  const std::string header_line = std::to_string(HeaderLine(text));
  for (const std::string& column : table.columns) {
    if (!Contains(kFramesColumns, column)) {
      throw FileFormatError(
          file, header_line,
          "unknown column '" + column + "' (a frames file has " + Join(kFramesColumns, ",") + ")");
    }
  }
  for (const std::string& column : kFramesColumns) {
    if (!table.HasColumn(column)) {
      throw FileFormatError(
          file, header_line,
          "missing column '" + column + "' (a frames file has " + Join(kFramesColumns, ",") + ")");
    }
  }
  if (table.values.rows() == 0) return EveryFrameMoving(file, moving_ids);

  const int demo_column = table.ColumnIndex("demo");
  const int frame_column = table.ColumnIndex("frame");
  const int position_columns[3] = {table.ColumnIndex("x"), table.ColumnIndex("y"),
                                   table.ColumnIndex("z")};
  const int quaternion_columns[4] = {table.ColumnIndex("qw"), table.ColumnIndex("qx"),
                                     table.ColumnIndex("qy"), table.ColumnIndex("qz")};

  // collect rows by (demo, frame), refusing duplicates
  std::map<int, std::map<int, core::Pose>> rows;
  std::map<std::pair<int, int>, int> line_of;
  FramesTable frames;
  frames.file = file;
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    const int demo = PositiveIntegerId(table, demo_column, r);
    const int frame = PositiveIntegerId(table, frame_column, r);
    const int line = table.line_of_row[r];
    if (moving_ids.count(frame) != 0) {
      throw FileFormatError(file, std::to_string(line),
                            fmt::format("frame {} is also a moving frame in {} (a frame is "
                                        "either static, here, or moving, there)",
                                        frame, kMovingFramesFile));
    }
    const auto [it, inserted] = line_of.emplace(std::make_pair(demo, frame), line);
    if (!inserted) {
      throw FileFormatError(file, std::to_string(line),
                            "demo " + std::to_string(demo) + " frame " + std::to_string(frame) +
                                " appears again (first on line " + std::to_string(it->second) +
                                ")");
    }
    core::Pose pose;
    for (int k = 0; k < 3; ++k) pose.p(k) = table.values(r, position_columns[k]);
    pose.q = CheckedUnitQuaternion(table, quaternion_columns, r);
    rows[demo][frame] = pose;
    frames.first_line.emplace(demo, line);
  }

  // every demo: frames 1..P (the moving ones count as present), the same P for all
  int reference_demo = 0;
  for (auto& [demo, by_frame] : rows) {
    for (const int frame : moving_ids) by_frame.emplace(frame, core::Pose());
    const int count = static_cast<int>(by_frame.size());
    const std::string place = std::to_string(frames.first_line.at(demo));
    for (int frame = 1; frame <= count; ++frame) {
      if (by_frame.count(frame) == 0) {
        std::vector<std::string> listed;
        for (const auto& entry : by_frame) listed.push_back(std::to_string(entry.first));
        throw FileFormatError(file, place,
                              "demo " + std::to_string(demo) + " has frames " + Join(listed, ", ") +
                                  " but no frame " + std::to_string(frame) +
                                  " (frames are numbered 1..P)");
      }
    }
    if (reference_demo == 0) {
      reference_demo = demo;
      frames.num_frames = count;
    } else if (count != frames.num_frames) {
      throw FileFormatError(file, place,
                            "demo " + std::to_string(demo) + " has " + std::to_string(count) +
                                " frames, demo " + std::to_string(reference_demo) + " has " +
                                std::to_string(frames.num_frames) +
                                " (every demo needs the same frames)");
    }
    std::vector<core::Pose>& poses = frames.poses[demo];
    for (const auto& entry : by_frame) poses.push_back(entry.second);
  }
  return frames;
}

FramesTable ReadFramesCsv(const std::filesystem::path& path) {
  return ParseFramesCsv(core::ReadFile(path), path.string());
}

MovingFramesTable ParseMovingFramesCsv(const std::string& text, const std::string& file) {
  const core::CsvTable table = core::ParseCsv(text, file);
  const std::string header_line = std::to_string(HeaderLine(text));
  for (const std::string& column : table.columns) {
    if (!Contains(kMovingFramesColumns, column)) {
      throw FileFormatError(file, header_line,
                            "unknown column '" + column + "' (a moving-frames file has " +
                                Join(kMovingFramesColumns, ",") + ")");
    }
  }
  for (const std::string& column : kMovingFramesColumns) {
    if (!table.HasColumn(column)) {
      throw FileFormatError(file, header_line,
                            "missing column '" + column + "' (a moving-frames file has " +
                                Join(kMovingFramesColumns, ",") + ")");
    }
  }
  if (table.values.rows() == 0) throw FileFormatError(file, "", "no frame rows");
  const int demo_column = table.ColumnIndex("demo"), frame_column = table.ColumnIndex("frame");
  const int t_column = table.ColumnIndex("t");
  const int position_columns[3] = {table.ColumnIndex("x"), table.ColumnIndex("y"),
                                   table.ColumnIndex("z")};
  const int quaternion_columns[4] = {table.ColumnIndex("qw"), table.ColumnIndex("qx"),
                                     table.ColumnIndex("qy"), table.ColumnIndex("qz")};
  // rows by (demo, frame) in file order
  std::map<int, std::map<int, std::vector<Eigen::Index>>> rows;
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    rows[PositiveIntegerId(table, demo_column, r)][PositiveIntegerId(table, frame_column, r)]
        .push_back(r);
  }
  MovingFramesTable out;
  out.file = file;
  for (const auto& [demo, by_frame] : rows) {
    for (const auto& [frame, list] : by_frame) {
      MovingFramesTable::Track& tr = out.tracks[demo][frame];
      const Eigen::Index n = static_cast<Eigen::Index>(list.size());
      tr.t.resize(n);
      tr.pose.resize(n, 7);
      core::Quat4 previous = core::Quat4::Zero();
      for (Eigen::Index k = 0; k < n; ++k) {
        const Eigen::Index r = list[static_cast<size_t>(k)];
        const int line = table.line_of_row[r];
        tr.line.push_back(line);
        tr.t(k) = table.values(r, t_column);
        if (!std::isfinite(tr.t(k)) || (k > 0 && !(tr.t(k) > tr.t(k - 1)))) {
          throw FileFormatError(file, std::to_string(line),
                                fmt::format("demo {} frame {}: t = {} does not increase (line {} "
                                            "has t = {})",
                                            demo, frame, FormatNumber(tr.t(k)),
                                            k > 0 ? tr.line[static_cast<size_t>(k - 1)] : line,
                                            FormatNumber(k > 0 ? tr.t(k - 1) : tr.t(k))));
        }
        for (int c = 0; c < 3; ++c) {
          tr.pose(k, c) = table.values(r, position_columns[c]);
          if (!std::isfinite(tr.pose(k, c))) {
            throw FileFormatError(
                file, std::to_string(line),
                "column '" + table.columns[position_columns[c]] + "': not a finite number");
          }
        }
        core::Quat4 q = CheckedUnitQuaternion(table, quaternion_columns, r);
        if (k > 0 && q.dot(previous) < 0.0) q = -q;
        tr.pose.block<1, 4>(k, 3) = q.transpose();
        previous = q;
      }
    }
  }
  return out;
}

MovingFramesTable ReadMovingFramesCsv(const std::filesystem::path& path) {
  return ParseMovingFramesCsv(core::ReadFile(path), path.string());
}

std::optional<int> DemoIdFromFileName(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  const std::string prefix = "demo_", suffix = ".csv";
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  const int id = std::stoi(digits);
  if (id < 1) return std::nullopt;
  return id;
}

std::vector<Demonstration> LoadDemonstrations(const std::vector<std::filesystem::path>& demo_files,
                                              const std::filesystem::path& frames_file) {
  if (demo_files.empty())
    throw std::invalid_argument("LoadDemonstrations(): no demonstration files");

  // demo ids: from the names when every file is demo_<N>.csv, else the position in the list
  bool all_named = true;
  for (const std::filesystem::path& file : demo_files)
    all_named &= DemoIdFromFileName(file).has_value();
  std::vector<int> ids;
  std::vector<std::string> how_named;
  std::map<int, std::string> file_of_id;
  for (size_t i = 0; i < demo_files.size(); ++i) {
    const int position = static_cast<int>(i) + 1;
    const int id = all_named ? *DemoIdFromFileName(demo_files[i]) : position;
    const std::string name = demo_files[i].string();
    const auto [it, inserted] = file_of_id.emplace(id, name);
    if (!inserted) {
      throw core::UsageError(name + ": demo " + std::to_string(id) + " is given twice (also " +
                             it->second + ")");
    }
    ids.push_back(id);
    how_named.push_back(all_named ? name
                                  : name + ", " + std::to_string(position) +
                                        OrdinalSuffix(position) + " in the list");
  }

  std::vector<Demonstration> demos;
  demos.reserve(demo_files.size());
  for (const std::filesystem::path& file : demo_files) demos.push_back(ReadDemonstrationCsv(file));
  const MovingFramesTable moving = MovingBeside(frames_file);
  const FramesTable frames =
      ParseFramesCsv(core::ReadFile(frames_file), frames_file.string(), MovingIds(moving));
  return AttachFrames(std::move(demos), ids, how_named, frames, moving, /*require_all=*/false, {});
}

std::vector<std::filesystem::path> DemoFilesInFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) {
    throw core::MissingInputError(folder.string(), "no such folder");
  }
  if (!std::filesystem::is_directory(folder, ec)) {
    throw core::MissingInputError(folder.string(), "is a file, expected a folder of demo_<N>.csv");
  }
  std::vector<std::pair<int, std::filesystem::path>> found;
  for (const std::filesystem::directory_entry& entry :
       std::filesystem::directory_iterator(folder, ec)) {
    const std::optional<int> id = DemoIdFromFileName(entry.path());
    if (id && entry.is_regular_file()) found.emplace_back(*id, entry.path());
  }
  if (ec) throw core::MissingInputError(folder.string(), "cannot list the folder: " + ec.message());
  if (found.empty())
    throw core::MissingInputError(folder.string(), "no demo_<N>.csv file in the folder");
  std::sort(found.begin(), found.end());
  for (size_t i = 1; i < found.size(); ++i) {
    if (found[i].first == found[i - 1].first) {
      throw FileFormatError(folder.string(), "",
                            found[i - 1].second.filename().string() + " and " +
                                found[i].second.filename().string() + " are both demo " +
                                std::to_string(found[i].first));
    }
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : found) files.push_back(entry.second);
  return files;
}

std::vector<Demonstration> LoadDemonstrationFolder(const std::filesystem::path& folder) {
  const std::vector<std::filesystem::path> files = DemoFilesInFolder(folder);
  std::vector<int> ids;
  std::vector<std::string> how_named;
  std::vector<Demonstration> demos;
  for (const std::filesystem::path& file : files) {
    ids.push_back(*DemoIdFromFileName(file));
    how_named.push_back(file.string());
    demos.push_back(ReadDemonstrationCsv(file));
  }
  const std::filesystem::path frames_file = folder / "frames.csv";
  const MovingFramesTable moving = MovingBeside(frames_file);
  const FramesTable frames =
      ParseFramesCsv(core::ReadFile(frames_file), frames_file.string(), MovingIds(moving));
  return AttachFrames(std::move(demos), ids, how_named, frames, moving, /*require_all=*/true,
                      folder);
}

void WriteDemonstration(const std::filesystem::path& path, const Demonstration& demo) {
  CheckDemonstrationShape(demo, "WriteDemonstration");
  const bool has_velocity = demo.velocity.size() != 0;
  const bool has_gripper = demo.gripper.size() != 0;
  std::vector<std::string> columns = kDemoPoseColumns;
  if (has_velocity)
    columns.insert(columns.end(), kDemoVelocityColumns.begin(), kDemoVelocityColumns.end());
  if (has_gripper) columns.push_back("gripper");
  core::AtomicFile out(path);
  core::WriteCsvHeader(out.stream(), columns);
  Eigen::VectorXd row(static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index r = 0; r < demo.pose.rows(); ++r) {
    row(0) = demo.t(r);
    row.segment<7>(1) = demo.pose.row(r).transpose();
    if (has_velocity) row.segment<7>(8) = demo.velocity.row(r).transpose();
    if (has_gripper) row(row.size() - 1) = demo.gripper(r);
    core::WriteCsvRow(out.stream(), row);
  }
  out.Commit();
}

void WriteFrames(const std::filesystem::path& path, const std::vector<Demonstration>& demos) {
  if (demos.empty() || demos.front().frames.empty()) {
    throw std::invalid_argument("WriteFrames(): no demonstrations or no frames");
  }
  const size_t num_frames = demos.front().frames.size();
  for (size_t d = 0; d < demos.size(); ++d) {
    if (demos[d].frames.size() != num_frames) {
      throw std::invalid_argument(fmt::format("WriteFrames(): demo {} has {} frames, demo 1 has {}",
                                              d + 1, demos[d].frames.size(), num_frames));
    }
  }
  bool any_moving = false;
  for (size_t j = 0; j < num_frames; ++j) {
    const bool moving = demos.front().moving(static_cast<int>(j));
    any_moving |= moving;
    for (size_t d = 0; d < demos.size(); ++d) {
      if (demos[d].moving(static_cast<int>(j)) != moving ||
          (moving && demos[d].frame_tracks[j].rows() != demos[d].t.size())) {
        throw std::invalid_argument(fmt::format(
            "WriteFrames(): frame {} of demo {} is {} (demo 1: {}), or its track does not have "
            "a pose per sample",
            j + 1, d + 1, demos[d].moving(static_cast<int>(j)) ? "moving" : "static",
            moving ? "moving" : "static"));
      }
    }
  }
  core::AtomicFile out(path);
  core::WriteCsvHeader(out.stream(), kFramesColumns);
  Eigen::Matrix<double, 9, 1> row;
  for (size_t d = 0; d < demos.size(); ++d) {
    for (size_t j = 0; j < num_frames; ++j) {
      if (demos[d].moving(static_cast<int>(j))) continue;
      row(0) = static_cast<double>(d + 1);
      row(1) = static_cast<double>(j + 1);
      row.segment<7>(2) = demos[d].frames[j].AsVector();
      core::WriteCsvRow(out.stream(), row);
    }
  }
  if (!any_moving) {
    out.Commit();
    return;
  }
  core::AtomicFile moving(path.parent_path() / kMovingFramesFile);
  core::WriteCsvHeader(moving.stream(), kMovingFramesColumns);
  Eigen::Matrix<double, 10, 1> sample;
  for (size_t d = 0; d < demos.size(); ++d) {
    for (size_t j = 0; j < num_frames; ++j) {
      if (!demos[d].moving(static_cast<int>(j))) continue;
      for (Eigen::Index n = 0; n < demos[d].t.size(); ++n) {
        sample(0) = static_cast<double>(d + 1);
        sample(1) = static_cast<double>(j + 1);
        sample(2) = demos[d].t(n);
        sample.segment<7>(3) = demos[d].frame_tracks[j].row(n).transpose();
        core::WriteCsvRow(moving.stream(), sample);
      }
    }
  }
  out.Commit();
  moving.Commit();
}

void WriteDemonstrationFolder(const std::filesystem::path& folder,
                              const std::vector<Demonstration>& demos) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw core::IoError(folder.string(), "cannot create the folder: " + ec.message());
  for (size_t d = 0; d < demos.size(); ++d) {
    WriteDemonstration(folder / ("demo_" + std::to_string(d + 1) + ".csv"), demos[d]);
  }
  WriteFrames(folder / "frames.csv", demos);
}

}  // namespace teleassist::hsmm
