#pragma once
/// @file
/// A 3D mouse (3Dconnexion SpaceMouse and the like) through libspnav and the spacenavd daemon,
/// when both are present: its six axes move and turn the hand target, its first two buttons
/// toggle the gripper and bring the hand back to its start. Built with libspnav only when CMake
/// finds it (libspnav-dev); without the library, or without a running spacenavd, Open() returns
/// false and Poll() does nothing: the mouse and keyboard still work.

#include <Eigen/Core>

namespace teleassist::live {

/// What the 3D mouse did since the last Poll().
struct SpaceMouseInput {
  /// The device's latest deflection, each axis in [−1, 1] (full scale 350 counts, libspnav's
  /// usual range): translation along the view's right, up and forward axes, rotation about them.
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotate = Eigen::Vector3d::Zero();
  bool toggle_gripper = false;  ///< button 0 pressed
  bool home = false;            ///< button 1 pressed
};

class SpaceMouse {
 public:
  SpaceMouse() = default;
  ~SpaceMouse();
  SpaceMouse(const SpaceMouse&) = delete;
  SpaceMouse& operator=(const SpaceMouse&) = delete;

  /// Connects to spacenavd. False (and a no-op Poll) without libspnav support or without the
  /// daemon.
  bool Open();
  /// Drains the pending events (non-blocking); the deflection holds until the next motion event.
  void Poll(SpaceMouseInput* input);
  bool open() const { return open_; }
  /// Whether this build has libspnav support at all.
  static bool Supported();

 private:
  bool open_ = false;
  Eigen::Vector3d translate_ = Eigen::Vector3d::Zero(), rotate_ = Eigen::Vector3d::Zero();
};

}  // namespace teleassist::live
