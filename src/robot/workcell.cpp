#include "teleassist/robot/workcell.hpp"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/robot/arm_description.hpp"

namespace teleassist::robot {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

/// A rotation is written as a quaternion unless it is the identity to this precision (cleaner
/// MJCF).
constexpr double kIdentityRotationTolerance = 1e-15;
/// Torso contacts are excluded for the arm links up to (and including) this rigid group: the mount,
/// the first and the second moving link touch the torso by construction.
constexpr int kTorsoExcludedGroups = 2;

std::string Num(double v) { return core::FormatNumber(v); }

std::string Vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ' ';
    out += Num(v(i));
  }
  return out;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

/// The first element named `tag` (any depth, document order) whose name attribute is `name`.
XMLElement* FindNamed(XMLElement* root, const char* tag, const std::string& name) {
  for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const char* n = e->Attribute("name");
    if (std::string(e->Name()) == tag && n != nullptr && name == n) return e;
    if (XMLElement* found = FindNamed(e, tag, name)) return found;
  }
  return nullptr;
}

void ForEachElement(XMLElement* root, const std::function<void(XMLElement*)>& visit) {
  for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    visit(e);
    ForEachElement(e, visit);
  }
}

XMLElement* FindOrAppend(XMLDocument& doc, XMLElement* mujoco, const char* tag) {
  XMLElement* e = mujoco->FirstChildElement(tag);
  if (e == nullptr) e = mujoco->InsertNewChildElement(tag);
  (void)doc;
  return e;
}

Eigen::VectorXd ParseNumbers(const XMLElement* e, const char* attribute, int expected,
                             const Eigen::VectorXd& fallback, const std::string& file) {
  const char* text = e->Attribute(attribute);
  if (text == nullptr) return fallback;
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
      values.clear();
      break;
    }
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != expected) {
    throw core::FileFormatError(file, std::to_string(e->GetLineNum()),
                                std::string("<") + e->Name() + "> " + attribute + "=\"" + text +
                                    "\": expected " + std::to_string(expected) + " numbers");
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), expected);
}

/// The pose of a body element in its parent (pos + quat; other orientation forms are refused).
Eigen::Isometry3d ReadPose(const XMLElement* body, const std::string& file) {
  for (const char* other : {"euler", "axisangle", "xyaxes", "zaxis"}) {
    if (body->Attribute(other) != nullptr) {
      throw core::FileFormatError(file, std::to_string(body->GetLineNum()),
                                  std::string("body ") + Quote(body->Attribute("name")) +
                                      ": give its orientation as quat (not " + other +
                                      ") so that the composer can move it");
    }
  }
  const Eigen::Vector3d p = ParseNumbers(body, "pos", 3, Eigen::Vector3d::Zero(), file);
  const Eigen::Vector4d q =
      ParseNumbers(body, "quat", 4, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0), file);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

void SetPose(XMLElement* e, const Eigen::Vector3d& p, const Eigen::Quaterniond& q_in) {
  for (const char* other : {"euler", "axisangle", "xyaxes", "zaxis"}) e->DeleteAttribute(other);
  e->SetAttribute("pos", Vec(p).c_str());
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // one sign: the same rotation always gives the same text
  if (std::abs(q.w() - 1.0) <= kIdentityRotationTolerance &&
      q.vec().norm() <= kIdentityRotationTolerance) {
    e->DeleteAttribute("quat");
  } else {
    e->SetAttribute("quat", Vec(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())).c_str());
  }
}

void SetPose(XMLElement* e, const Eigen::Isometry3d& X) {
  SetPose(e, X.translation(), Eigen::Quaterniond(X.linear()));
}

Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3));
}

XMLElement* RequireBody(XMLElement* worldbody, const std::string& name, const std::string& file,
                        const std::string& why) {
  XMLElement* body = FindNamed(worldbody, "body", name);
  if (body == nullptr) {
    throw core::FileFormatError(file, "body " + Quote(name), "not found (" + why + ")");
  }
  return body;
}

// ---------------------------------------------------------------------------------------------
// stage checks and task-object placement

void CheckStage(XMLElement* mujoco, const std::filesystem::path& stage_path) {
  const std::string file = stage_path.string();
  // angles: MuJoCo 2.2 defaults to degrees; everything we emit is in radians
  bool radian = false;
  std::string mesh_dir, texture_dir, asset_dir;
  for (XMLElement* c = mujoco->FirstChildElement("compiler"); c != nullptr;
       c = c->NextSiblingElement("compiler")) {
    if (const char* angle = c->Attribute("angle")) {
      if (std::string(angle) != "radian") {
        throw core::FileFormatError(
            file, std::to_string(c->GetLineNum()),
            "<compiler angle=\"" + std::string(angle) + "\">: the stage must use angle=\"radian\"");
      }
      radian = true;
    }
    if (const char* inertia = c->Attribute("inertiafromgeom");
        inertia != nullptr && std::string(inertia) == "true") {
      throw core::FileFormatError(file, std::to_string(c->GetLineNum()),
                                  "<compiler inertiafromgeom=\"true\"> would replace the URDF "
                                  "inertials: use \"auto\" (the default)");
    }
    if (const char* d = c->Attribute("meshdir")) mesh_dir = d;
    if (const char* d = c->Attribute("texturedir")) texture_dir = d;
    if (const char* d = c->Attribute("assetdir")) asset_dir = d;
    for (const char* a : {"meshdir", "texturedir", "assetdir"}) c->DeleteAttribute(a);
  }
  if (!radian) {
    throw core::FileFormatError(file, "<compiler>",
                                "the stage must declare <compiler angle=\"radian\"> (MuJoCo 2.2 "
                                "reads angles in degrees by default)");
  }
  // the composed text must load from any folder: no includes, absolute asset files
  const std::filesystem::path stage_dir = std::filesystem::absolute(stage_path).parent_path();
  ForEachElement(mujoco, [&](XMLElement* e) {
    const std::string tag = e->Name();
    if (tag == "include") {
      throw core::FileFormatError(file, std::to_string(e->GetLineNum()),
                                  "<include> is not supported: the composed model must load from "
                                  "any folder, so inline the included file");
    }
    const char* f = e->Attribute("file");
    if (f == nullptr) return;
    std::filesystem::path asset(f);
    if (asset.is_absolute()) return;
    const std::string& dir = tag == "texture" ? (texture_dir.empty() ? asset_dir : texture_dir)
                                              : (mesh_dir.empty() ? asset_dir : mesh_dir);
    e->SetAttribute("file", (stage_dir / dir / asset).lexically_normal().string().c_str());
  });
}

// moves a stage body to the given position and/or orientation, keeping what is not given
void PlaceBody(XMLElement* worldbody, const char* name,
               const std::optional<Eigen::Vector3d>& position,
               const std::optional<Eigen::Vector4d>& orientation, const std::string& file) {
  if (!position && !orientation) return;
  XMLElement* body = RequireBody(worldbody, name, file, "the workcell options place it");
  const Eigen::Isometry3d X = ReadPose(body, file);
  const Eigen::Vector3d p = position.value_or(X.translation());
  const Eigen::Quaterniond q =
      orientation ? ToQuaternion(*orientation) : Eigen::Quaterniond(X.linear());
  SetPose(body, p, q);
}

void ApplyWorkcellOptions(XMLElement* worldbody, const WorkcellOptions& options,
                          const std::string& file) {
  PlaceBody(worldbody, "valve_base", options.valve_position, options.valve_orientation, file);
  if (options.valve_angle) {
    XMLElement* hinge = FindNamed(worldbody, "joint", "valve_hinge");
    if (hinge == nullptr) {
      throw core::FileFormatError(file, "joint 'valve_hinge'",
                                  "not found (the workcell options set its initial angle)");
    }
    XMLElement* valve = hinge->Parent()->ToElement();
    const double ref = ParseNumbers(hinge, "ref", 1, Eigen::VectorXd::Zero(1), file)(0);
    const Eigen::Vector3d axis =
        ParseNumbers(hinge, "axis", 3, Eigen::Vector3d::UnitZ(), file).normalized();
    const Eigen::Vector3d p_BJ = ParseNumbers(hinge, "pos", 3, Eigen::Vector3d::Zero(), file);
    // X_PB' = X_PB · T(p_BJ) · R(axis, θ0 − ref) · T(−p_BJ): the body turned about the hinge axis
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(*options.valve_angle - ref, axis).toRotationMatrix();
    const Eigen::Isometry3d X_PB = ReadPose(valve, file);
    const Eigen::Isometry3d X_new =
        X_PB * Eigen::Translation3d(p_BJ) * turn * Eigen::Translation3d(-p_BJ);
    SetPose(valve, X_new);
    hinge->SetAttribute("ref", Num(*options.valve_angle).c_str());
  }
  PlaceBody(worldbody, "target", options.target_position, options.target_orientation, file);
}

// ---------------------------------------------------------------------------------------------
// robot emission

/// Geom attributes of a primitive shape (MJCF sizes are half-lengths).
void SetShape(XMLElement* geom, const Shape& shape) {
  switch (shape.type) {
    case Shape::Type::kBox:
      geom->SetAttribute("type", "box");
      geom->SetAttribute("size", Vec(0.5 * shape.size).c_str());
      break;
    case Shape::Type::kCylinder:
      geom->SetAttribute("type", "cylinder");
      geom->SetAttribute("size", Vec(Eigen::Vector2d(shape.size(0), 0.5 * shape.size(1))).c_str());
      break;
    case Shape::Type::kSphere:
      geom->SetAttribute("type", "sphere");
      geom->SetAttribute("size", Num(shape.size(0)).c_str());
      break;
  }
  SetPose(geom, shape.X_LS);
}

/// Inertial, collision and visual geoms of one link into `body`. Appends the collision geoms'
/// names to `collision_names` when given.
void EmitLinkContents(XMLElement* body, const Link& link, const std::string& body_name,
                      std::vector<std::string>* collision_names) {
  if (link.inertial) {
    const Inertial& in = *link.inertial;
    XMLElement* inertial = body->InsertNewChildElement("inertial");
    inertial->SetAttribute("pos", Vec(in.p_LC).c_str());
    inertial->SetAttribute("mass", Num(in.mass).c_str());
    const Eigen::Matrix3d& I = in.I_C;
    const Eigen::Matrix<double, 6, 1> full =
        (Eigen::Matrix<double, 6, 1>() << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2))
            .finished();  // MJCF order Ixx Iyy Izz Ixy Ixz Iyz
    inertial->SetAttribute("fullinertia", Vec(full).c_str());
  }
  for (std::size_t k = 0; k < link.collisions.size(); ++k) {
    XMLElement* geom = body->InsertNewChildElement("geom");
    geom->SetAttribute("name", (body_name + "_collision" + std::to_string(k)).c_str());
    SetShape(geom, link.collisions[k]);
    geom->SetAttribute("contype", 1);
    geom->SetAttribute("conaffinity", 1);
    geom->SetAttribute("group", 3);
    geom->SetAttribute("mass", 0);
    geom->SetAttribute("rgba", "0.5 0.5 0.5 0.4");
    if (collision_names != nullptr) collision_names->push_back(geom->Attribute("name"));
  }
  for (std::size_t k = 0; k < link.visuals.size(); ++k) {
    XMLElement* geom = body->InsertNewChildElement("geom");
    geom->SetAttribute("name", (body_name + "_visual" + std::to_string(k)).c_str());
    SetShape(geom, link.visuals[k]);
    geom->SetAttribute("contype", 0);
    geom->SetAttribute("conaffinity", 0);
    geom->SetAttribute("group", 1);
    geom->SetAttribute("mass", 0);
    const Eigen::Vector4d rgba = link.visuals[k].rgba.value_or(Eigen::Vector4d(0.6, 0.6, 0.6, 1.0));
    geom->SetAttribute("rgba", Vec(rgba).c_str());
  }
}

void Exclude(XMLElement* contact, const std::string& a, const std::string& b) {
  XMLElement* e = contact->InsertNewChildElement("exclude");
  e->SetAttribute("body1", a.c_str());
  e->SetAttribute("body2", b.c_str());
}

struct EmitContext {
  const ComposeOptions& options;
  const ArmDescription& arm;
  XMLDocument& doc;
  XMLElement* actuator;
  XMLElement* contact;
  XMLElement* custom;
  const XMLElement* tool_body;  // fragment body, or nullptr
  std::string torso_name;
  std::string tool_file;
};

/// Emits one arm; returns the names of its collision geoms that the task pairs use (links from
/// ComposeOptions::collide_from_joint on, and the tool).
std::vector<std::string> EmitArm(const EmitContext& ctx, XMLElement* torso,
                                 const ArmPlacement& placement, const Eigen::Isometry3d& X_TM) {
  const ArmDescription& arm = ctx.arm;
  const std::string& prefix = placement.prefix;
  std::vector<std::string> distal_geoms;
  std::vector<std::string> body_names;
  std::vector<int> group;  // rigid group of every link: increments at every movable joint
  XMLElement* parent = torso;
  for (std::size_t i = 0; i < arm.links.size(); ++i) {
    const Link& link = arm.links[i];
    const std::string name = prefix + link.name;
    XMLElement* body = parent->InsertNewChildElement("body");
    body->SetAttribute("name", name.c_str());
    if (i == 0) {
      SetPose(body, X_TM);
      group.push_back(0);
    } else {
      const Joint& joint = arm.joints[i - 1];
      SetPose(body, joint.X_PC);
      group.push_back(group.back() + (joint.movable() ? 1 : 0));
      if (joint.movable()) {
        const std::string joint_name = prefix + joint.name;
        XMLElement* j = body->InsertNewChildElement("joint");
        j->SetAttribute("name", joint_name.c_str());
        j->SetAttribute("type", joint.type == JointType::kRevolute ? "hinge" : "slide");
        j->SetAttribute("pos", "0 0 0");
        j->SetAttribute("axis", Vec(joint.axis).c_str());
        j->SetAttribute("limited", "true");
        j->SetAttribute("range", Vec(Eigen::Vector2d(joint.lower, joint.upper)).c_str());
        j->SetAttribute("damping", Num(joint.damping).c_str());
        j->SetAttribute("frictionloss", Num(joint.friction).c_str());
        j->SetAttribute("armature", Num(ctx.options.armature).c_str());
        XMLElement* motor = ctx.actuator->InsertNewChildElement("motor");
        motor->SetAttribute("name", joint_name.c_str());
        motor->SetAttribute("joint", joint_name.c_str());
        motor->SetAttribute("gear", "1");
        motor->SetAttribute("ctrllimited", "true");
        motor->SetAttribute("ctrlrange", Vec(Eigen::Vector2d(-joint.effort, joint.effort)).c_str());
        // MJCF has no joint speed limit: carried as a custom numeric that module sim reads
        XMLElement* speed = ctx.custom->InsertNewChildElement("numeric");
        speed->SetAttribute("name", (joint_name + "_qd_max").c_str());
        speed->SetAttribute("data", Num(joint.velocity).c_str());
      }
    }
    EmitLinkContents(body, link, name,
                     group.back() >= ctx.options.collide_from_joint ? &distal_geoms : nullptr);
    body_names.push_back(name);
    parent = body;
  }
  // end-effector site at the last link's origin (z along its axis)
  XMLElement* site = parent->InsertNewChildElement("site");
  site->SetAttribute("name", (prefix + "ee").c_str());
  site->SetAttribute("pos", "0 0 0");
  site->SetAttribute("size", "0.01");
  site->SetAttribute("group", 3);
  site->SetAttribute("rgba", "0.1 0.8 0.1 1");
  // grasp point: on the hand axis, beyond the flange (what the recordings and the grasp refer to)
  XMLElement* grasp = parent->InsertNewChildElement("site");
  grasp->SetAttribute("name", (prefix + "grasp").c_str());
  grasp->SetAttribute("pos", Vec(Eigen::Vector3d(0.0, 0.0, ctx.options.grasp_offset)).c_str());
  grasp->SetAttribute("size", "0.008");
  grasp->SetAttribute("group", 3);
  grasp->SetAttribute("rgba", "0.9 0.5 0.1 1");
  // tool: a copy of the fragment's body with prefixed names, rigidly part of the end effector
  if (placement.carries_tool && ctx.tool_body != nullptr) {
    XMLElement* tool = ctx.tool_body->DeepClone(&ctx.doc)->ToElement();
    bool has_tip = false;
    const auto prefix_name = [&](XMLElement* e) {
      if (const char* n = e->Attribute("name")) {
        const std::string original = n;
        if (std::string(e->Name()) == "site" && original == ctx.options.tool_tip_site) {
          has_tip = true;
        }
        e->SetAttribute("name", (prefix + original).c_str());
      }
    };
    prefix_name(tool);
    ForEachElement(tool, prefix_name);
    // the tool collides as the link that carries it; its geoms need names for the pairs
    int unnamed = 0;
    ForEachElement(tool, [&](XMLElement* e) {
      if (std::string(e->Name()) != "geom") return;
      if (e->Attribute("name") == nullptr) {
        e->SetAttribute(
            "name",
            (std::string(tool->Attribute("name")) + "_geom" + std::to_string(unnamed++)).c_str());
      }
      const int contype = e->IntAttribute("contype", 1),
                conaffinity = e->IntAttribute("conaffinity", 1);
      if (group.back() >= ctx.options.collide_from_joint && (contype != 0 || conaffinity != 0)) {
        distal_geoms.push_back(e->Attribute("name"));
      }
    });
    if (!has_tip) {
      throw core::FileFormatError(ctx.tool_file, "",
                                  "the tool has no site " + Quote(ctx.options.tool_tip_site));
    }
    parent->InsertEndChild(tool);
    body_names.push_back(tool->Attribute("name"));
    group.push_back(group.back());
  }
  // contacts between links that touch by construction: rigid groups a few joints apart (a group
  // never collides with itself: MuJoCo skips bodies welded together), and the torso with the links
  // near the mount
  for (std::size_t a = 0; a < body_names.size(); ++a) {
    if (group[a] <= kTorsoExcludedGroups) Exclude(ctx.contact, ctx.torso_name, body_names[a]);
    for (std::size_t b = a + 1; b < body_names.size(); ++b) {
      const int distance = group[b] - group[a];
      if (distance >= 1 && distance <= ctx.options.exclude_joint_distance) {
        Exclude(ctx.contact, body_names[a], body_names[b]);
      }
    }
  }
  return distal_geoms;
}

void Pair(XMLElement* contact, const std::string& a, const std::string& b) {
  XMLElement* e = contact->InsertNewChildElement("pair");
  e->SetAttribute("geom1", a.c_str());
  e->SetAttribute("geom2", b.c_str());
}

// only the pairs the tasks need, and no broadphase: MuJoCo 2.2's collision="predefined"
void EmitTaskPairs(XMLDocument& doc, XMLElement* mujoco, XMLElement* contact,
                   const ComposeOptions& options,
                   const std::vector<std::vector<std::string>>& distal_geoms) {
  for (const std::string& obstacle : options.obstacle_geoms) {
    for (const std::vector<std::string>& arm : distal_geoms) {
      for (const std::string& geom : arm) Pair(contact, obstacle, geom);
    }
  }
  if (options.arm_contacts) {
    for (std::size_t a = 0; a < distal_geoms.size(); ++a) {
      for (std::size_t b = a + 1; b < distal_geoms.size(); ++b) {
        for (const std::string& x : distal_geoms[a]) {
          for (const std::string& y : distal_geoms[b]) Pair(contact, x, y);
        }
      }
    }
  }
  FindOrAppend(doc, mujoco, "option")->SetAttribute("collision", "predefined");
}

const XMLElement* LoadToolBody(XMLDocument& tool_doc, const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = core::ReadFile(path);
  if (tool_doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw core::FileFormatError(file, std::to_string(tool_doc.ErrorLineNum()),
                                std::string("malformed XML: ") + tool_doc.ErrorName());
  }
  const XMLElement* mujoco = tool_doc.FirstChildElement("mujoco");
  const XMLElement* worldbody = mujoco ? mujoco->FirstChildElement("worldbody") : nullptr;
  const XMLElement* body = worldbody ? worldbody->FirstChildElement("body") : nullptr;
  if (body == nullptr || body->NextSiblingElement("body") != nullptr ||
      mujoco->FirstChildElement("asset") != nullptr) {
    throw core::FileFormatError(file, "",
                                "a tool fragment is <mujoco><worldbody> with exactly one <body> "
                                "and no assets");
  }
  return body;
}

}  // namespace

WorkcellOptions ParseWorkcellOptions(const core::ConfigNode& workcell) {
  workcell.ExpectKeys({"valve", "target"});
  WorkcellOptions out;
  const auto quaternion = [](const core::ConfigNode& node, const std::string& key) {
    const Eigen::Vector4d q = node.GetVector(key, 4);
    const double norm = q.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) node.Child(key).Fail("quaternion has zero norm");
    return Eigen::Vector4d(q / norm);
  };
  if (workcell.Has("valve")) {
    const core::ConfigNode valve = workcell.Child("valve");
    valve.ExpectKeys({"position", "orientation", "angle"});
    if (valve.Has("position")) out.valve_position = valve.GetVector("position", 3);
    if (valve.Has("orientation")) out.valve_orientation = quaternion(valve, "orientation");
    if (valve.Has("angle")) out.valve_angle = valve.GetDouble("angle");
  }
  if (workcell.Has("target")) {
    const core::ConfigNode target = workcell.Child("target");
    target.ExpectKeys({"position", "orientation"});
    if (target.Has("position")) out.target_position = target.GetVector("position", 3);
    if (target.Has("orientation")) out.target_orientation = quaternion(target, "orientation");
  }
  return out;
}

ComposeOptions ComposeOptions::Defaults(const std::filesystem::path& source_dir) {
  ComposeOptions options;
  options.stage = source_dir / "scenes" / "workcell.xml";
  options.arm_urdf = source_dir / "models" / "baxter" / "baxter_arm.urdf";
  options.torso_urdf = source_dir / "models" / "baxter" / "baxter_torso.urdf";
  options.tool_mjcf = source_dir / "models" / "tools" / "screwdriver.xml";
  return options;
}

std::string ComposeWorkcell(const ComposeOptions& options) {
  // inputs first: a missing or broken robot file is reported before the stage is touched
  const ArmDescription arm = LoadArmUrdf(options.arm_urdf);
  const MountDescription mount = LoadMountUrdf(options.torso_urdf);
  XMLDocument tool_doc;
  const XMLElement* tool_body = nullptr;
  if (!options.tool_mjcf.empty()) tool_body = LoadToolBody(tool_doc, options.tool_mjcf);

  const std::string stage_file = options.stage.string();
  const std::string stage_text = core::ReadFile(options.stage);
  XMLDocument doc;
  if (doc.Parse(stage_text.c_str(), stage_text.size()) != tinyxml2::XML_SUCCESS) {
    throw core::FileFormatError(stage_file, std::to_string(doc.ErrorLineNum()),
                                std::string("malformed XML: ") + doc.ErrorName());
  }
  XMLElement* mujoco = doc.FirstChildElement("mujoco");
  if (mujoco == nullptr) throw core::FileFormatError(stage_file, "", "no <mujoco> element");
  XMLElement* worldbody = mujoco->FirstChildElement("worldbody");
  if (worldbody == nullptr) throw core::FileFormatError(stage_file, "", "no <worldbody> element");
  CheckStage(mujoco, options.stage);
  if (FindNamed(worldbody, "body", options.torso_body) != nullptr) {
    throw core::FileFormatError(stage_file, "body " + Quote(options.torso_body),
                                "the stage already contains a robot");
  }
  ApplyWorkcellOptions(worldbody, options.workcell, stage_file);

  // torso at the world origin: world coordinates are robot-base coordinates
  XMLElement* torso = worldbody->InsertNewChildElement("body");
  torso->SetAttribute("name", options.torso_body.c_str());
  torso->SetAttribute("pos", "0 0 0");
  EmitLinkContents(torso, mount.base, options.torso_body, nullptr);

  XMLElement* contact = FindOrAppend(doc, mujoco, "contact");
  XMLElement* actuator = FindOrAppend(doc, mujoco, "actuator");
  XMLElement* custom = FindOrAppend(doc, mujoco, "custom");
  const EmitContext ctx{options,
                        arm,
                        doc,
                        actuator,
                        contact,
                        custom,
                        tool_body,
                        options.torso_body,
                        options.tool_mjcf.string()};
  if (!std::isfinite(options.grasp_offset)) {
    throw std::invalid_argument("ComposeWorkcell(): grasp_offset is not finite");
  }
  std::set<std::string> prefixes;
  std::vector<std::vector<std::string>> distal_geoms;  // per arm
  for (const ArmPlacement& placement : options.arms) {
    if (!prefixes.insert(placement.prefix).second || placement.prefix.empty()) {
      throw std::invalid_argument("ComposeWorkcell(): arm prefixes must be distinct and non-empty");
    }
    const auto mount_frame = mount.X_BF.find(placement.mount_frame);
    if (mount_frame == mount.X_BF.end()) {
      throw core::FileFormatError(mount.file, "link " + Quote(placement.mount_frame),
                                  "not found: the " + placement.prefix + " arm is mounted there");
    }
    distal_geoms.push_back(EmitArm(ctx, torso, placement, mount_frame->second));
  }

  if (!options.grasp_body.empty()) {
    RequireBody(worldbody, options.grasp_body, stage_file, "grasp_weld attaches it to the hand");
    XMLElement* equality = FindOrAppend(doc, mujoco, "equality");
    XMLElement* weld = equality->InsertNewChildElement("weld");
    weld->SetAttribute("name", options.grasp_weld.c_str());
    weld->SetAttribute("body1", (options.grasp_prefix + arm.end_effector().name).c_str());
    weld->SetAttribute("body2", options.grasp_body.c_str());
    weld->SetAttribute("active", "false");
  }

  if (!options.all_contacts) {
    for (const std::string& obstacle : options.obstacle_geoms) {
      if (FindNamed(worldbody, "geom", obstacle) == nullptr) {
        throw core::FileFormatError(stage_file, "geom " + Quote(obstacle),
                                    "not found (an obstacle of the arms' contact pairs)");
      }
    }
    EmitTaskPairs(doc, mujoco, contact, options, distal_geoms);
  }

  doc.InsertFirstChild(doc.NewComment(
      (" generated by teleassist scene compose from " + stage_file + ", " + arm.file + ", " +
       mount.file + (options.tool_mjcf.empty() ? "" : ", " + options.tool_mjcf.string()) +
       "; do not edit ")
          .c_str()));
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

void WriteComposed(const std::filesystem::path& out, const ComposeOptions& options) {
  core::WriteFileAtomically(out, ComposeWorkcell(options));
}

}  // namespace teleassist::robot
