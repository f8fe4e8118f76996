#include "teleassist/teleop/clutch_map.hpp"

#include <cmath>
#include <stdexcept>

#include "teleassist/core/config.hpp"

namespace teleassist::teleop {
namespace {

Eigen::Matrix3d RotationOf(const core::Quat4& q, const char* what) {
  const double norm = q.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument(std::string("ClutchMap: ") + what + " quaternion has zero norm");
  }
  return core::QuatToRotation(q / norm);
}

core::Quat4 QuaternionOf(const Eigen::Matrix3d& R) {
  return core::FromEigen(Eigen::Quaterniond(R).normalized());
}

core::Quat4 ConfigQuaternion(const core::ConfigNode& node, const std::string& key) {
  const Eigen::Vector4d q = node.GetVector(key, 4);
  const double norm = q.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) node.Child(key).Fail("quaternion has zero norm");
  return q / norm;
}

}  // namespace

ClutchOptions ParseClutchOptions(const core::ConfigNode& node) {
  node.ExpectKeys({"mirror", "offset", "tool"});
  ClutchOptions out;
  out.mirror = node.GetBool("mirror", out.mirror);
  if (node.Has("offset")) {
    const core::ConfigNode offset = node.Child("offset");
    offset.ExpectKeys({"position", "orientation"});
    if (offset.Has("position")) out.offset.p = offset.GetVector("position", 3);
    if (offset.Has("orientation")) out.offset.q = ConfigQuaternion(offset, "orientation");
  }
  if (node.Has("tool")) out.tool = ConfigQuaternion(node, "tool");
  return out;
}

ClutchMap::ClutchMap(const ClutchOptions& options) : options_(options) {
  S_ = Eigen::Vector3d(1, options.mirror ? -1 : 1, 1).asDiagonal();
  R_c_ = RotationOf(options.offset.q, "offset");
  R_o_ = RotationOf(options.tool, "tool");
  p_c_ = options.offset.p;
  if (!p_c_.allFinite()) throw std::invalid_argument("ClutchMap: offset position is not finite");
}

core::Pose ClutchMap::MasterToRemote(const core::Pose& X_master) const {
  core::Pose out;
  out.p = R_c_ * (S_ * X_master.p) + p_c_;
  // S R S is a proper rotation: the mirror image of the hand frame
  const Eigen::Matrix3d R_M = core::QuatToRotation(X_master.q);
  out.q = QuaternionOf(R_c_ * (S_ * R_M * S_) * R_o_);
  return out;
}

core::Pose ClutchMap::RemoteToMaster(const core::Pose& X_remote) const {
  core::Pose out;
  out.p = S_ * (R_c_.transpose() * (X_remote.p - p_c_));
  const Eigen::Matrix3d R_R = core::QuatToRotation(X_remote.q);
  out.q = QuaternionOf(S_ * (R_c_.transpose() * R_R * R_o_.transpose()) * S_);
  return out;
}

Vector6d ClutchMap::MasterToRemoteTwist(const Vector6d& V_master) const {
  // ω is an axial vector: under a reflection S it maps as det(S)·S ω
  const double det = options_.mirror ? -1.0 : 1.0;
  Vector6d out;
  out.head<3>() = R_c_ * (S_ * V_master.head<3>());
  out.tail<3>() = det * (R_c_ * (S_ * V_master.tail<3>()));
  return out;
}

Vector6d ClutchMap::RemoteToMasterTwist(const Vector6d& V_remote) const {
  const double det = options_.mirror ? -1.0 : 1.0;
  Vector6d out;
  out.head<3>() = S_ * (R_c_.transpose() * V_remote.head<3>());
  out.tail<3>() = det * (S_ * (R_c_.transpose() * V_remote.tail<3>()));
  return out;
}

}  // namespace teleassist::teleop
