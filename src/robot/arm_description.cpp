#include "teleassist/robot/arm_description.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::robot {
namespace {

/// |‖axis‖ − 1| above this is an authoring error, not rounding (URDF axes are written to ≥ 6
/// digits).
constexpr double kUnitAxisTolerance = 1e-6;
/// Relative slack on the triangle inequality of principal moments: round-off of 11-digit figures.
constexpr double kTriangleSlack = 1e-9;

std::string Quote(const std::string& name) { return "'" + name + "'"; }
std::string JointPlace(const std::string& name) { return "joint " + Quote(name); }
std::string LinkPlace(const std::string& name) { return "link " + Quote(name); }

/// Collects console_bridge output (urdfdom logs its parse errors there) instead of printing it.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      messages_ += (messages_.empty() ? "" : "; ") + text;
    }
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

/// urdfdom's parser, with its console output captured (console_bridge's handler is process-global).
urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const std::string& file) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string text = handler.messages();
    if (!exception_text.empty()) text += (text.empty() ? "" : "; ") + exception_text;
    if (text.empty()) text = "no message";
    throw core::FileFormatError(file, "", "urdfdom could not parse the file: " + text);
  }
  return model;
}

/// Attributes that hold numbers (one or several, space-separated) in the URDF elements urdfdom
/// reads; `value` is the mass.
// clang-format off
const char* const kNumericAttributes[] = {
    "value", "ixx", "ixy", "ixz", "iyy", "iyz", "izz", "xyz", "rpy", "lower", "upper", "velocity",
    "effort", "damping", "friction", "size", "radius", "length", "rgba", "multiplier", "offset",
    "soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity", "rising", "falling",
    "scale"};
// clang-format on

/// `text` as a number, when the whole of it is one (strtod: also nan, inf, and ±HUGE_VAL on
/// overflow); nullopt otherwise, which urdfdom reports itself.
std::optional<double> NumberOf(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

/// Non-finite numbers in the attributes of `e` and, recursively, of its children: urdfdom reads
/// `nan` as 0 in some places and gives no line numbers, tinyxml2 does. `owner` names the link or
/// joint for messages. A mass must also be > 0.
void CheckNumbers(const tinyxml2::XMLElement* e, const std::string& file, std::string owner) {
  const std::string tag = e->Name();
  if ((tag == "link" || tag == "joint") && e->Attribute("name") != nullptr) {
    owner = tag + " " + Quote(e->Attribute("name")) + ": ";
  }
  const std::string line = std::to_string(e->GetLineNum());
  if (tag == "mass") {
    const char* value = e->Attribute("value");
    const std::optional<double> mass = NumberOf(value != nullptr ? value : "");
    if (value != nullptr && (!mass || !std::isfinite(*mass) || !(*mass > 0.0))) {
      throw core::FileFormatError(
          file, line,
          owner + "mass " + core::EchoValue(value) + " is not a finite positive number");
    }
  }
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    bool numeric = false;
    for (const char* name : kNumericAttributes)
      numeric = numeric || std::strcmp(a->Name(), name) == 0;
    if (!numeric) continue;
    std::istringstream tokens(a->Value());
    for (std::string token; tokens >> token;) {
      const std::optional<double> v = NumberOf(token);
      if (v && !std::isfinite(*v)) {
        throw core::FileFormatError(
            file, line,
            owner + "<" + tag + " " + a->Name() + "=\"" + core::EchoValue(a->Value()) +
                "\">: " + core::EchoValue(token) + " is not a finite number");
      }
    }
  }
  for (const tinyxml2::XMLElement* child = e->FirstChildElement(); child != nullptr;
       child = child->NextSiblingElement()) {
    CheckNumbers(child, file, owner);
  }
}

/// Checks on the raw XML that urdfdom does not make (it silently defaults a missing lower/upper to
/// 0) or reports without naming the joint or link.
void PreValidate(const tinyxml2::XMLDocument& doc, const std::string& file) {
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw core::FileFormatError(file, "", "no <robot> element");
  CheckNumbers(robot, file, "");
  std::set<std::string> in_joints;
  for (const tinyxml2::XMLElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* name_attr = joint->Attribute("name");
    const std::string name = name_attr != nullptr ? name_attr : "";
    const char* type_attr = joint->Attribute("type");
    const std::string type = type_attr != nullptr ? type_attr : "";
    for (const char* end : {"parent", "child"}) {
      const tinyxml2::XMLElement* e = joint->FirstChildElement(end);
      if (e != nullptr && e->Attribute("link") != nullptr) in_joints.insert(e->Attribute("link"));
    }
    if (type == "fixed") continue;
    if (type != "revolute" && type != "prismatic") {
      throw core::FileFormatError(file, JointPlace(name),
                                  "type '" + type +
                                      "' is not supported (every movable joint must be revolute or "
                                      "prismatic, with position limits)");
    }
    const tinyxml2::XMLElement* limit = joint->FirstChildElement("limit");
    if (limit == nullptr) throw core::FileFormatError(file, JointPlace(name), "no <limit>");
    for (const char* attribute : {"lower", "upper", "velocity", "effort"}) {
      if (limit->Attribute(attribute) == nullptr) {
        throw core::FileFormatError(file, JointPlace(name), std::string("no <limit> ") + attribute);
      }
    }
  }
  // a link that no joint mentions is disconnected (urdfdom would only say "two root links")
  int link_count = 0;
  for (const tinyxml2::XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    ++link_count;
  }
  if (link_count < 2) return;
  for (const tinyxml2::XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name != nullptr && in_joints.count(name) == 0) {
      throw core::FileFormatError(file, LinkPlace(name),
                                  "not connected: no joint has it as parent or child");
    }
  }
}

/// Refuses a link that is the child of two joints and a loop of joints. urdfdom links a parent to
/// its children through shared pointers, so either makes a cycle that it never frees (a leak per
/// file read, found by tests/fuzz) and reports only as "two root links" or "no root link".
void CheckJointTree(const tinyxml2::XMLElement* robot, const std::string& file) {
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child: parent, joint
  for (const tinyxml2::XMLElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* parent = joint->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = joint->FirstChildElement("child");
    if (parent == nullptr || child == nullptr || parent->Attribute("link") == nullptr ||
        child->Attribute("link") == nullptr) {
      continue;  // urdfdom reports these
    }
    const char* name_attr = joint->Attribute("name");
    const std::string name = name_attr != nullptr ? name_attr : "";
    const std::string child_link = child->Attribute("link");
    const auto [it, inserted] =
        parent_of.emplace(child_link, std::make_pair(parent->Attribute("link"), name));
    if (!inserted) {
      throw core::FileFormatError(file, JointPlace(name),
                                  "link " + Quote(child_link) + " is already the child of joint " +
                                      Quote(it->second.second));
    }
  }
  for (const auto& [child, parent_joint] : parent_of) {
    std::string link = parent_joint.first;
    for (std::size_t steps = 0; steps <= parent_of.size(); ++steps) {
      if (link == child) {
        throw core::FileFormatError(file, JointPlace(parent_joint.second),
                                    "closes a loop of joints (link " + Quote(child) +
                                        " would be its own ancestor)");
      }
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;
      link = up->second.first;
    }
  }
}

urdf::ModelInterfaceSharedPtr ParseChecked(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw core::FileFormatError(file, std::to_string(doc.ErrorLineNum()),
                                std::string("malformed XML: ") + doc.ErrorName());
  }
  PreValidate(doc, file);
  CheckJointTree(doc.FirstChildElement("robot"), file);
  return ParseWithUrdfdom(xml, file);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::string Describe(const Eigen::Vector3d& v) {
  return core::FormatNumber(v.x()) + " " + core::FormatNumber(v.y()) + " " +
         core::FormatNumber(v.z());
}

Inertial ConvertInertial(const urdf::Inertial& in, const std::string& file,
                         const std::string& link) {
  if (!std::isfinite(in.mass) || in.mass <= 0.0) {
    throw core::FileFormatError(file, LinkPlace(link),
                                "mass " + core::FormatNumber(in.mass) + " is not positive");
  }
  Eigen::Matrix3d I_frame;
  I_frame << in.ixx, in.ixy, in.ixz,  //
      in.ixy, in.iyy, in.iyz,         //
      in.ixz, in.iyz, in.izz;
  if (!I_frame.allFinite()) {
    throw core::FileFormatError(file, LinkPlace(link), "inertia has a non-finite entry");
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(I_frame);
  if (llt.info() != Eigen::Success) {
    throw core::FileFormatError(file, LinkPlace(link),
                                "inertia is not positive definite (ixx ixy ixz iyy iyz izz = " +
                                    core::FormatNumber(in.ixx) + " " + core::FormatNumber(in.ixy) +
                                    " " + core::FormatNumber(in.ixz) + " " +
                                    core::FormatNumber(in.iyy) + " " + core::FormatNumber(in.iyz) +
                                    " " + core::FormatNumber(in.izz) + ")");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(I_frame);
  const Eigen::Vector3d moments = eigen.eigenvalues();  // ascending
  if (moments(0) + moments(1) < moments(2) * (1.0 - kTriangleSlack)) {
    throw core::FileFormatError(file, LinkPlace(link),
                                "inertia violates the triangle inequality (principal moments " +
                                    Describe(moments) + "): no rigid body has it");
  }
  Inertial out;
  out.mass = in.mass;
  const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
  out.p_LC = X_LI.translation();
  const Eigen::Matrix3d R = X_LI.linear();
  out.I_C = R * I_frame * R.transpose();
  out.I_C = 0.5 * (out.I_C + out.I_C.transpose()).eval();
  return out;
}

Shape ConvertShape(const urdf::Geometry& geometry, const urdf::Pose& origin,
                   const std::string& file, const std::string& link) {
  Shape shape;
  shape.X_LS = ToIsometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const urdf::Box& box = static_cast<const urdf::Box&>(geometry);
      shape.type = Shape::Type::kBox;
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const urdf::Cylinder& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.type = Shape::Type::kCylinder;
      shape.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const urdf::Sphere& sphere = static_cast<const urdf::Sphere&>(geometry);
      shape.type = Shape::Type::kSphere;
      shape.size = Eigen::Vector3d(sphere.radius, 0.0, 0.0);
      break;
    }
    default:
      throw core::FileFormatError(
          file, LinkPlace(link),
          "mesh geometry is not supported (MuJoCo 2.2 cannot read the usual DAE meshes): use a "
          "cylinder, box or sphere");
  }
  const int used = shape.type == Shape::Type::kBox        ? 3
                   : shape.type == Shape::Type::kCylinder ? 2
                                                          : 1;
  for (int i = 0; i < used; ++i) {
    if (!std::isfinite(shape.size(i)) || shape.size(i) <= 0.0) {
      throw core::FileFormatError(file, LinkPlace(link),
                                  "geometry size " + Describe(shape.size) + " is not positive");
    }
  }
  return shape;
}

Link ConvertLink(const urdf::Link& in, const std::string& file) {
  Link link;
  link.name = in.name;
  if (in.inertial) link.inertial = ConvertInertial(*in.inertial, file, in.name);
  for (const urdf::CollisionSharedPtr& c : in.collision_array) {
    if (c && c->geometry)
      link.collisions.push_back(ConvertShape(*c->geometry, c->origin, file, in.name));
  }
  for (const urdf::VisualSharedPtr& v : in.visual_array) {
    if (!v || !v->geometry) continue;
    Shape shape = ConvertShape(*v->geometry, v->origin, file, in.name);
    if (v->material) {
      const urdf::Color& c = v->material->color;
      shape.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
    }
    link.visuals.push_back(shape);
  }
  return link;
}

Joint ConvertJoint(const urdf::Joint& in, const std::string& file) {
  Joint joint;
  joint.name = in.name;
  joint.parent = in.parent_link_name;
  joint.child = in.child_link_name;
  joint.X_PC = ToIsometry(in.parent_to_joint_origin_transform);
  switch (in.type) {
    case urdf::Joint::REVOLUTE:
      joint.type = JointType::kRevolute;
      break;
    case urdf::Joint::PRISMATIC:
      joint.type = JointType::kPrismatic;
      break;
    case urdf::Joint::FIXED:
      joint.type = JointType::kFixed;
      return joint;
    default:  // PreValidate refused the other types already
      throw core::FileFormatError(file, JointPlace(in.name), "unsupported joint type");
  }
  joint.axis = Eigen::Vector3d(in.axis.x, in.axis.y, in.axis.z);
  const double norm = joint.axis.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > kUnitAxisTolerance) {
    throw core::FileFormatError(file, JointPlace(in.name),
                                "axis (" + Describe(joint.axis) + ") is not a unit vector (norm " +
                                    core::FormatNumber(norm) + ")");
  }
  joint.axis /= norm;
  if (!in.limits) throw core::FileFormatError(file, JointPlace(in.name), "no <limit>");
  joint.lower = in.limits->lower;
  joint.upper = in.limits->upper;
  joint.velocity = in.limits->velocity;
  joint.effort = in.limits->effort;
  if (!(std::isfinite(joint.lower) && std::isfinite(joint.upper) && joint.lower < joint.upper)) {
    throw core::FileFormatError(file, JointPlace(in.name),
                                "<limit> lower " + core::FormatNumber(joint.lower) +
                                    " is not below upper " + core::FormatNumber(joint.upper));
  }
  if (!(std::isfinite(joint.velocity) && joint.velocity > 0.0)) {
    throw core::FileFormatError(
        file, JointPlace(in.name),
        "<limit> velocity " + core::FormatNumber(joint.velocity) + " is not positive");
  }
  if (!(std::isfinite(joint.effort) && joint.effort > 0.0)) {
    throw core::FileFormatError(
        file, JointPlace(in.name),
        "<limit> effort " + core::FormatNumber(joint.effort) + " is not positive");
  }
  if (in.dynamics) {
    joint.damping = in.dynamics->damping;
    joint.friction = in.dynamics->friction;
    if (!(std::isfinite(joint.damping) && joint.damping >= 0.0 && std::isfinite(joint.friction) &&
          joint.friction >= 0.0)) {
      throw core::FileFormatError(file, JointPlace(in.name),
                                  "<dynamics> damping and friction must be finite and >= 0");
    }
  }
  return joint;
}

}  // namespace

int ArmDescription::dof() const {
  int n = 0;
  for (const Joint& j : joints) n += j.movable() ? 1 : 0;
  return n;
}

std::vector<const Joint*> ArmDescription::MovableJoints() const {
  std::vector<const Joint*> out;
  for (const Joint& j : joints) {
    if (j.movable()) out.push_back(&j);
  }
  return out;
}

Eigen::Isometry3d ForwardKinematics(const ArmDescription& arm,
                                    const Eigen::Ref<const Eigen::VectorXd>& q, int link_index) {
  if (q.size() != arm.dof()) {
    throw std::invalid_argument("ForwardKinematics(): q has " + std::to_string(q.size()) +
                                " entries, expected " + std::to_string(arm.dof()));
  }
  const int last = link_index < 0 ? static_cast<int>(arm.links.size()) - 1 : link_index;
  if (last >= static_cast<int>(arm.links.size())) {
    throw std::invalid_argument("ForwardKinematics(): link " + std::to_string(link_index) +
                                " out of range (" + std::to_string(arm.links.size()) + " links)");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Index k = 0;
  for (int i = 0; i < last; ++i) {
    const Joint& joint = arm.joints[static_cast<std::size_t>(i)];
    X = X * joint.X_PC;
    if (joint.type == JointType::kRevolute) {
      X.rotate(Eigen::AngleAxisd(q(k++), joint.axis));
    } else if (joint.type == JointType::kPrismatic) {
      X.translate(q(k++) * joint.axis);
    }
  }
  return X;
}

ArmDescription ParseArmUrdf(const std::string& xml, const std::string& file) {
  const urdf::ModelInterfaceSharedPtr model = ParseChecked(xml, file);
  ArmDescription arm;
  arm.file = file;
  arm.name = model->getName();

  // walk the chain from the root; a branch is an error
  urdf::LinkConstSharedPtr link = model->getRoot();
  arm.links.push_back(ConvertLink(*link, file));
  while (!link->child_links.empty()) {
    if (link->child_links.size() > 1) {
      std::string children;
      for (const urdf::LinkSharedPtr& c : link->child_links) {
        children += (children.empty() ? "" : ", ") + Quote(c->name);
      }
      throw core::FileFormatError(file, LinkPlace(link->name),
                                  "has " + std::to_string(link->child_links.size()) +
                                      " child links (" + children +
                                      "): an arm must be a single serial chain");
    }
    const urdf::LinkConstSharedPtr child = link->child_links.front();
    arm.joints.push_back(ConvertJoint(*child->parent_joint, file));
    arm.links.push_back(ConvertLink(*child, file));
    link = child;
  }
  if (arm.links.size() != model->links_.size()) {
    throw core::FileFormatError(
        file, "", "some links are not on the chain from the root " + Quote(arm.root().name));
  }
  if (arm.dof() == 0) {
    throw core::FileFormatError(file, "", "the chain has no movable joint");
  }

  // every body that a movable joint moves needs mass
  for (std::size_t i = 0; i < arm.joints.size(); ++i) {
    if (arm.joints[i].movable() && !arm.links[i + 1].inertial) {
      throw core::FileFormatError(file, LinkPlace(arm.links[i + 1].name),
                                  "no <inertial>: the child link of movable joint " +
                                      Quote(arm.joints[i].name) +
                                      " needs a positive mass and inertia");
    }
  }
  return arm;
}

ArmDescription LoadArmUrdf(const std::filesystem::path& path) {
  return ParseArmUrdf(core::ReadFile(path), path.string());
}

MountDescription ParseMountUrdf(const std::string& xml, const std::string& file) {
  const urdf::ModelInterfaceSharedPtr model = ParseChecked(xml, file);
  MountDescription mount;
  mount.file = file;
  mount.base = ConvertLink(*model->getRoot(), file);
  // depth-first over fixed joints, accumulating the pose of every mount frame in the base frame
  std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> stack = {
      {model->getRoot(), Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    const auto [link, X_BL] = stack.back();
    stack.pop_back();
    for (const urdf::LinkSharedPtr& child : link->child_links) {
      const Joint joint = ConvertJoint(*child->parent_joint, file);
      if (joint.movable()) {
        throw core::FileFormatError(file, JointPlace(joint.name),
                                    "a mount description has fixed joints only");
      }
      if (child->inertial || !child->collision_array.empty() || !child->visual_array.empty()) {
        throw core::FileFormatError(
            file, LinkPlace(child->name),
            "a mount frame carries no mass or geometry (put them on the root link " +
                Quote(mount.base.name) + ")");
      }
      const Eigen::Isometry3d X_BC = X_BL * joint.X_PC;
      mount.X_BF[child->name] = X_BC;
      stack.emplace_back(child, X_BC);
    }
  }
  return mount;
}

MountDescription LoadMountUrdf(const std::filesystem::path& path) {
  return ParseMountUrdf(core::ReadFile(path), path.string());
}

}  // namespace teleassist::robot
