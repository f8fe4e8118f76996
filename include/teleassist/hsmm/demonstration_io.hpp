#pragma once
/// @file
/// Demonstration files (docs/FORMATS.md): one `demo_<N>.csv` per demonstration with the operator's
/// global pose over time, and one `frames.csv` with the task frames of every demonstration.
///
///   demo_3.csv:  t,x,y,z,qw,qx,qy,qz[,dx,dy,dz,dqw,dqx,dqy,dqz]
///   frames.csv:  demo,frame,x,y,z,qw,qx,qy,qz        (demo and frame are 1-based integers)
///
/// Reading validates everything and names file:line and the problem
/// (`demo_3.csv:57: t = 5.6 does not increase (line 56 has t = 5.6)`). Quaternions within
/// kQuatNormTolerance of unit norm are renormalised (see kQuatRenormaliseAbove), and the samples of
/// one demonstration are put in the hemisphere of their predecessor (q and −q are the same
/// rotation; the Gaussians of the model treat quaternions as 4-vectors, paper Sec. II-B, so a sign
/// jump would split a state).

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/demonstration.hpp"

namespace teleassist::hsmm {

/// Largest accepted |‖q‖ − 1| of a quaternion in a demonstration or frames file. Recordings stored
/// with 9 significant digits deviate by ~1e-6 (1.5e-6 in the valve data); a deviation of 1% means a
/// wrong column order or a corrupted file, not rounding.
inline constexpr double kQuatNormTolerance = 1e-2;
/// Quaternions whose |‖q‖ − 1| is at most this (a few ulps) are kept bit for bit rather than
/// divided by their norm, so that a file written from unit quaternions reads back exactly.
inline constexpr double kQuatRenormaliseAbove = 1e-14;

/// The readers' renormalisation: q itself when |‖q‖ − 1| <= kQuatRenormaliseAbove, else q / ‖q‖.
/// @pre ‖q‖ is within kQuatNormTolerance of 1 (checked by the callers, which know the place).
core::Quat4 RenormaliseQuaternion(const core::Quat4& q);

/// Column names of a demonstration file: the 8 required ones and the 7 optional velocity ones.
extern const std::vector<std::string> kDemoPoseColumns;      // t x y z qw qx qy qz
extern const std::vector<std::string> kDemoVelocityColumns;  // dx dy dz dqw dqx dqy dqz
/// Optional annotation columns of recordings (teleassist demos writes `gripper`): `gripper` is kept
/// in Demonstration::gripper (the learner's per-state gripper), `mode` is read past.
extern const std::vector<std::string> kDemoAnnotationColumns;  // gripper mode
/// Column names of a frames file, in the order they are written.
extern const std::vector<std::string> kFramesColumns;  // demo frame x y z qw qx qy qz
/// Column names of a moving-frames file (one row per demo, frame and sample).
extern const std::vector<std::string> kMovingFramesColumns;  // demo frame t x y z qw qx qy qz
/// File name of the moving frames beside a frames file (`frames_moving.csv`).
extern const char* const kMovingFramesFile;

/// The task frames of every demonstration, as read from a frames file.
struct FramesTable {
  std::string file;                              ///< file name as given, for messages
  std::map<int, std::vector<core::Pose>> poses;  ///< demo id -> P frame poses (frame 1 first)
  std::map<int, int> first_line;                 ///< demo id -> line of its first row
  int num_frames = 0;                            ///< P, the same for every demo
};

/// The moving frames of every demonstration, as read from a moving-frames file: per demo and
/// frame id, the samples in file order.
struct MovingFramesTable {
  struct Track {
    Eigen::VectorXd t;     ///< sample times (s), strictly increasing
    Eigen::MatrixXd pose;  ///< N×7, x y z qw qx qy qz (unit quaternions, each in the hemisphere of
                           ///< its predecessor)
    std::vector<int> line;  ///< line of every sample
  };
  std::string file;
  std::map<int, std::map<int, Track>> tracks;  ///< demo id -> frame id -> samples
};

/// Reads one demonstration file (frames left empty). Column order is free; the velocity columns are
/// all present or all absent.
/// @throws MissingInputError when the file cannot be read; FileFormatError naming file:line on a
///         missing, unknown or partial column, a non-number, non-increasing times, a quaternion
///         far from unit norm, or fewer than 2 samples.
Demonstration ReadDemonstrationCsv(const std::filesystem::path& path);
/// Same, from text in memory; `file` is used in messages and as Demonstration::source.
Demonstration ParseDemonstrationCsv(const std::string& text, const std::string& file);

/// Reads a frames file. Every demo must list frames 1..P exactly once, with the same P for all.
/// Frame quaternions are renormalised but keep their sign (it is the one the frame was given with).
/// @throws MissingInputError, FileFormatError (missing or extra column, non-integer or non-positive
///         id, duplicate (demo, frame) row, a missing frame, different frame counts, bad
///         quaternion).
FramesTable ReadFramesCsv(const std::filesystem::path& path);
/// `moving_ids`: the frame ids a moving-frames file gives; they count as present in the 1..P
/// check and get a placeholder (identity) pose in `poses`. When they are every frame (1..P), the
/// file may have no rows: then `poses` is empty and num_frames = P.
FramesTable ParseFramesCsv(const std::string& text, const std::string& file,
                           const std::set<int>& moving_ids = {});

/// Reads a moving-frames file (`demo,frame,t,x,y,z,qw,qx,qy,qz`, any column order): per demo and
/// frame the rows of its samples, t strictly increasing. The frame ids are those of the frames
/// file's numbering (1..P over both files; a frame is in one file only).
/// @throws MissingInputError, FileFormatError (missing or unknown column, non-integer id, t not
///         increasing within a (demo, frame), bad quaternion, no rows).
MovingFramesTable ReadMovingFramesCsv(const std::filesystem::path& path);
MovingFramesTable ParseMovingFramesCsv(const std::string& text, const std::string& file);

/// The N of a file named `demo_<N>.csv` (N a positive integer), or nothing.
std::optional<int> DemoIdFromFileName(const std::filesystem::path& file);

/// Loads demonstrations and attaches their frames: the static ones from `frames_file`, the moving
/// ones (time-varying task parameters) from `frames_moving.csv` beside it when that file exists.
/// A moving frame must have a row at every sample of its demonstration, with the sample's time
/// (equal to 1e-9 s), and no other rows.
///
/// Which rows of the frames file belong to which file: when every file is named `demo_<N>.csv`,
/// file `demo_<N>.csv` takes the rows with `demo` = N (so a subset such as demo_2.csv demo_5.csv
/// takes frames 2 and 5); otherwise the i-th file of the list (1-based) takes the rows with
/// `demo` = i. Rows of demos not asked for are ignored. The result is in the order of `demo_files`.
/// @pre demo_files is not empty (std::invalid_argument otherwise).
/// @throws MissingInputError for a file that does not exist; FileFormatError for bad contents or a
///         demo without frames in `frames_file`; UsageError when two files have the same demo id.
std::vector<Demonstration> LoadDemonstrations(const std::vector<std::filesystem::path>& demo_files,
                                              const std::filesystem::path& frames_file);

/// The `demo_<N>.csv` files of a folder, sorted by N (numerically: demo_2 before demo_10).
/// @throws MissingInputError when the folder does not exist or holds no demo_<N>.csv file.
std::vector<std::filesystem::path> DemoFilesInFolder(const std::filesystem::path& folder);

/// Loads every `demo_<N>.csv` of a folder (sorted by N) with the folder's `frames.csv`. Here the
/// frames file must describe exactly the demos present: a row for a demo without a file is an
/// error.
/// @throws MissingInputError (no folder, no demo file, no frames.csv), FileFormatError (also for
///         two files with the same id, such as demo_1.csv and demo_01.csv).
std::vector<Demonstration> LoadDemonstrationFolder(const std::filesystem::path& folder);

/// Writes one demonstration file (t, pose and, when `demo.velocity` is not empty, velocity) through
/// core::AtomicFile with round-trip numbers, so that reading it back gives the same values.
/// @pre t has N entries, pose is N×7, velocity is empty or N×7 (std::invalid_argument otherwise).
/// @throws IoError when the file cannot be written.
void WriteDemonstration(const std::filesystem::path& path, const Demonstration& demo);

/// Writes a frames file for `demos`, demo i (1-based position) taking id i: the static frames
/// there, and the moving ones (if any) in `frames_moving.csv` beside it.
/// @pre every demo has the same, non-zero number of frames, moving in the same places, with a
///      pose per sample (std::invalid_argument otherwise).
/// @throws IoError.
void WriteFrames(const std::filesystem::path& path, const std::vector<Demonstration>& demos);

/// Writes `folder/demo_<i>.csv` for every demo and `folder/frames.csv`, creating the folder;
/// LoadDemonstrationFolder(folder) reads them back. @throws IoError.
void WriteDemonstrationFolder(const std::filesystem::path& folder,
                              const std::vector<Demonstration>& demos);

}  // namespace teleassist::hsmm
