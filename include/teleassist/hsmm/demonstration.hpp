#pragma once
/// @file
/// One demonstration as the learner takes it: the operator's pose in the global frame over time,
/// plus the task frames (poses of the objects) during it: static frames hold one pose for the whole
/// demonstration, moving frames (time-varying task parameters, e.g. a handle that turns with the
/// valve) one pose per sample. The learner builds the augmented, task-parameterized data (paper
/// Eq. 1) itself, with each sample seen from the frames as they were at that sample.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "teleassist/core/quaternion.hpp"

namespace teleassist::hsmm {

struct Demonstration {
  std::string source;  ///< file it came from (for messages and provenance)
  Eigen::VectorXd t;   ///< sample times (s), N, strictly increasing
  /// N×7 global poses, one row per sample: x y z qw qx qy qz (unit quaternions, one hemisphere).
  Eigen::MatrixXd pose;
  /// N×7 time derivatives (dx .. dqz) when the file has them; empty (0×0) otherwise.
  Eigen::MatrixXd velocity;
  /// P task frames (pose of frame j in the global frame). For a moving frame, its pose at the
  /// first sample (frame_tracks[j] holds the rest).
  std::vector<core::Pose> frames;
  /// Time-varying task parameters: per frame, empty for a static frame, or N×7 (x y z qw qx qy qz
  /// of the frame at every sample) for a moving one. Empty altogether when every frame is static.
  std::vector<Eigen::MatrixXd> frame_tracks;
  /// The gripper annotation (0 open, 1 closed) per sample when the file has it; empty otherwise.
  Eigen::VectorXd gripper;

  int size() const { return static_cast<int>(pose.rows()); }
  /// True when frame j has a pose per sample.
  bool moving(int j) const {
    return static_cast<std::size_t>(j) < frame_tracks.size() &&
           frame_tracks[static_cast<std::size_t>(j)].rows() > 0;
  }
  /// Pose of frame j at sample n (the static pose for a static frame).
  core::Pose FrameAt(int j, int n) const {
    if (!moving(j)) return frames[static_cast<std::size_t>(j)];
    return core::Pose::FromVector(frame_tracks[static_cast<std::size_t>(j)].row(n).transpose());
  }
};

}  // namespace teleassist::hsmm
