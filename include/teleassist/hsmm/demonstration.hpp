#pragma once
/// @file
/// One demonstration as the learner takes it: the operator's pose in the global frame over time,
/// plus the task frames (poses of the objects) that held during it. The learner builds the
/// augmented, task-parameterized data (paper Eq. 1) itself.

#include <Eigen/Core>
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
  std::vector<core::Pose> frames;  ///< P task frames (pose of frame j in the global frame)

  int size() const { return static_cast<int>(pose.rows()); }
};

}  // namespace teleassist::hsmm
