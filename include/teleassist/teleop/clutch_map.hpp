#pragma once
/// @file
/// The clutch map: how a pose of the master hand (left arm) becomes a pose of the remote
/// end-effector (right arm) and back. A fixed proper rigid transform of the world frame composed
/// with an optional mirror:
///
///   p_R = R_c (S p_M) + p_c,   R_R = R_c (S R_M S) R_o
///
/// with S = diag(1, −1, 1) the reflection through the robot's sagittal (x–z) plane when `mirror` is
/// set (identity otherwise), (R_c, p_c) a configured rigid offset in W, and R_o a fixed rotation of
/// the end-effector frame (tool frame) on the remote side. S R S is again a proper rotation (det
/// +1), so orientations stay rotations: with the mirror, the left hand moving forward and outward
/// moves the right hand forward and outward, and a left-hand roll becomes the mirrored right-hand
/// roll. Default: the mirror, no offset.

#include "teleassist/core/quaternion.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::core {
class ConfigNode;
}

namespace teleassist::teleop {

struct ClutchOptions {
  bool mirror = true;  ///< reflect through the x–z plane first
  core::Pose offset;   ///< (R_c, p_c), applied after the mirror
  core::Quat4 tool =
      core::Quat4(1, 0, 0, 0);  ///< R_o (w x y z), right-multiplied on the remote side
};

/// Reads a `clutch:` config section {mirror: true, offset: {position: [..], orientation: [..]},
/// tool: [w, x, y, z]}. Every key optional; unknown keys and zero quaternions are ConfigErrors.
ClutchOptions ParseClutchOptions(const core::ConfigNode& node);

class ClutchMap {
 public:
  ClutchMap() = default;
  /// @throws std::invalid_argument on a non-unit (zero or non-finite) quaternion.
  explicit ClutchMap(const ClutchOptions& options);

  /// Master hand pose (W) → remote end-effector pose (W).
  core::Pose MasterToRemote(const core::Pose& X_master) const;
  /// Remote end-effector pose (W) → master hand pose (W); exact inverse of MasterToRemote.
  core::Pose RemoteToMaster(const core::Pose& X_remote) const;
  /// Twists [v; ω] in W: the linear part maps like a position difference, ω like an axial vector
  /// (det S = −1, so ω_R = −R_c S ω_M under the mirror).
  Vector6d MasterToRemoteTwist(const Vector6d& V_master) const;
  Vector6d RemoteToMasterTwist(const Vector6d& V_remote) const;

  const ClutchOptions& options() const { return options_; }

 private:
  ClutchOptions options_;
  Eigen::Matrix3d S_ = Eigen::Vector3d(1, -1, 1).asDiagonal();
  Eigen::Matrix3d R_c_ = Eigen::Matrix3d::Identity(), R_o_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_c_ = Eigen::Vector3d::Zero();
};

}  // namespace teleassist::teleop
