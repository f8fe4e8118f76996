#pragma once
/// @file
/// Validated descriptions of a serial arm and of the mount (torso) it sits on, read from URDF with
/// urdfdom. Every check the simulator would otherwise fail on obscurely (a branch in the chain, a
/// missing limit, a non-physical inertia, a mesh) is a FileFormatError naming the URDF file, the
/// link or joint, and the problem: `baxter_arm.urdf:joint 'e1': no <limit> effort`.
///
/// No MuJoCo here: the composer (workcell.hpp) turns these descriptions into MJCF text.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace teleassist::robot {

/// A primitive shape attached to a link.
struct Shape {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kBox;
  /// Pose of the shape frame S in the link frame L (a cylinder's axis is S's z axis).
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  /// Box: full extents (x, y, z); cylinder: (radius, length, 0); sphere: (radius, 0, 0). Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Colour of a visual shape (r, g, b, a in [0, 1]) when the URDF gives one.
  std::optional<Eigen::Vector4d> rgba;
};

/// Mass properties of a link.
struct Inertial {
  double mass = 0.0;                               ///< kg, > 0
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();  ///< centre of mass in the link frame (m)
  /// Rotational inertia about the centre of mass, in the axes of the link frame (kg·m²): the URDF
  /// inertial-frame rotation is already applied (I_L = R I R^T), symmetric positive definite.
  Eigen::Matrix3d I_C = Eigen::Matrix3d::Zero();
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;  ///< absent for massless frames (mounts, tool frames)
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
};

enum class JointType { kRevolute, kPrismatic, kFixed };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent, child;  ///< link names
  /// Pose of the child link frame in the parent link frame at q = 0 (the URDF joint origin).
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the child frame
  // limits and dynamics of a movable joint (rad or m; rad/s or m/s; N·m or N; per unit speed)
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
  double damping = 0.0, friction = 0.0;

  bool movable() const { return type != JointType::kFixed; }
};

/// One serial arm: links[0] is the root (the mount frame), joints[i] connects links[i] (parent) to
/// links[i + 1] (child), and the last link is the end effector. Invariants (checked by
/// LoadArmUrdf): no branches, every movable joint revolute or prismatic with lower < upper and
/// positive velocity and effort limits, unit axes, every child link of a movable joint with
/// positive mass and a positive-definite inertia that satisfies the triangle inequality, primitive
/// geometry only.
struct ArmDescription {
  std::string file;  ///< the URDF file as given (used in messages)
  std::string name;  ///< the URDF robot name
  std::vector<Link> links;
  std::vector<Joint> joints;

  /// Number of movable joints.
  int dof() const;
  /// The movable joints, root to tip.
  std::vector<const Joint*> MovableJoints() const;
  const Link& root() const { return links.front(); }
  const Link& end_effector() const { return links.back(); }
};

/// A fixed base that arms are mounted on (the torso): the root link carries mass and geometry,
/// every other link is a massless mount frame attached through fixed joints.
struct MountDescription {
  std::string file;
  Link base;
  /// Pose of every mount frame F in the base frame B, by link name.
  std::map<std::string, Eigen::Isometry3d> X_BF;
};

/// Pose of link `link_index` in the root frame at joint positions q (dof() entries, root to tip):
/// X_RL = Π_i X_PC,i · Motion_i(q_i) over the joints up to that link (rotation about the axis for a
/// revolute joint, translation along it for a prismatic one). link_index −1 means the end effector.
/// @throws std::invalid_argument when q has the wrong size or link_index is out of range.
Eigen::Isometry3d ForwardKinematics(const ArmDescription& arm,
                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                    int link_index = -1);

/// Reads and validates a serial-arm URDF.
/// @throws core::MissingInputError when the file cannot be read;
///         core::FileFormatError naming the file, the link or joint and the problem otherwise
///         (malformed XML, urdfdom's own parse errors with its message, a broken chain, a missing
///         or inverted limit, a zero mass, a non-positive-definite inertia, a non-unit axis, a
///         mesh).
ArmDescription LoadArmUrdf(const std::filesystem::path& path);
/// Same from text already in memory; `file` is used in messages.
ArmDescription ParseArmUrdf(const std::string& xml, const std::string& file);

/// Reads and validates a mount (torso) URDF: one root with fixed children only.
/// @throws core::MissingInputError, core::FileFormatError as LoadArmUrdf.
MountDescription LoadMountUrdf(const std::filesystem::path& path);
MountDescription ParseMountUrdf(const std::string& xml, const std::string& file);

}  // namespace teleassist::robot
