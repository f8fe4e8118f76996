#pragma once
/// @file
/// When the gripper closed and opened in a valve recording that has no gripper column (the real
/// Baxter recordings in data/baxter_valve), derived from the hand's path and the recording's two
/// task frames (frames.csv: frame 1 the handle where it was grasped, frame 2 the open pose):
///
/// - the hand *dwells* at a point over a run of consecutive samples whose speed is at most
///   `speed_m_s` and whose distance to the point is at most `distance_m`, lasting at least
///   `dwell_s` (last sample's time − first's). The speed of sample i is the central difference
///   |p(i+1) − p(i−1)| / (t(i+1) − t(i−1)) (one-sided at the ends), so one noisy sample neither
///   makes nor breaks a dwell;
/// - the gripper **closes** at the first sample of the first dwell at the handle (frame 1): the
///   hand has arrived and stays;
/// - it **opens** at the last sample of the last dwell at the open pose (frame 2) after that: the
///   hand has turned the valve open, rests, and leaves the arc from there.
///
/// The defaults come from the eight real recordings (sampled at 10 Hz): there the hand rests at
/// the handle and at the open pose for 0.5 s or more, within 1.5 cm of the frame and mostly below
/// 2 cm/s, and moves at 4–20 cm/s in between; docs/FORMATS.md lists the derived times
/// (tests/operators/gripper_derivation_test.cpp checks them against labels read off the path).

#include <Eigen/Core>
#include <filesystem>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::operators {

struct Recording;

struct GripperDerivation {
  double speed_m_s = 0.02;   ///< the hand dwells while its speed is at most this (m/s)
  double dwell_s = 0.3;      ///< for at least this long (s)
  double distance_m = 0.02;  ///< within this of the handle or the open pose (m)
};

/// The derived grasp and release (sample indices into the recording and their times).
struct DerivedGrip {
  int close_index = -1, open_index = -1;
  double close_t = 0.0, open_t = 0.0;
};

/// The grasp and the release of `recording` (see the file comment), with the handle at `handle`
/// and the open pose at `open` (W, m).
/// @throws core::FileFormatError naming the recording when the hand never dwells at the handle, or
///   never at the open pose after the grasp (what is missing, with the closest approach);
///   std::invalid_argument on a non-positive option.
DerivedGrip DeriveGrip(const Recording& recording, const Eigen::Vector3d& handle,
                       const Eigen::Vector3d& open, const GripperDerivation& options = {});

/// Sets recording->gripper from DeriveGrip (closed from close_index to open_index inclusive).
DerivedGrip DeriveGripper(Recording* recording, const Eigen::Vector3d& handle,
                          const Eigen::Vector3d& open, const GripperDerivation& options = {});

/// The two frames of demonstration `demo` (1-based) in a frames file (docs/FORMATS.md: columns
/// demo, frame, x, y, z, qw, qx, qy, qz; frame 1 the handle at the start, frame 2 the open pose).
struct RecordingFrames {
  core::Pose handle, open;
};
/// @throws core::MissingInputError; core::FileFormatError naming file:line for a missing column or
///   a bad number, and naming the file when demo `demo` has no frame 1 or 2.
RecordingFrames ReadRecordingFrames(const std::filesystem::path& frames_csv, int demo);

/// N of a file named `demo_N.csv` (N >= 1), else 0.
int DemoIndexFromName(const std::filesystem::path& file);

}  // namespace teleassist::operators
