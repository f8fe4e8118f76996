#include "teleassist/robot/workcell.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/robot/arm_description.hpp"
#include "testing.hpp"

namespace teleassist::robot {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

/// Round-off of composing two rotations written with 17 significant digits.
constexpr double kRotationTolerance = 1e-15;

std::filesystem::path Data(const std::string& name) {
  return testing::SourceDir() / "tests" / "data" / "robot" / name;
}

ComposeOptions Defaults() { return ComposeOptions::Defaults(testing::SourceDir()); }

Eigen::VectorXd Numbers(const XMLElement* e, const char* attribute) {
  const char* text = e->Attribute(attribute);
  EXPECT_NE(text, nullptr) << e->Name() << " has no " << attribute;
  std::vector<double> values;
  std::istringstream in(text != nullptr ? text : "");
  std::string token;
  while (in >> token) values.push_back(std::strtod(token.c_str(), nullptr));
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

void Collect(XMLElement* root, const std::string& tag, std::vector<XMLElement*>* out) {
  for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    if (tag == e->Name()) out->push_back(e);
    Collect(e, tag, out);
  }
}

/// The composed MJCF, parsed, with look-ups by tag and name.
class Composed {
 public:
  explicit Composed(const std::string& xml) {
    EXPECT_EQ(doc_.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << xml;
  }
  std::vector<XMLElement*> All(const std::string& tag) {
    std::vector<XMLElement*> out;
    Collect(doc_.RootElement(), tag, &out);
    return out;
  }
  XMLElement* Named(const std::string& tag, const std::string& name) {
    for (XMLElement* e : All(tag)) {
      if (e->Attribute("name") != nullptr && name == e->Attribute("name")) return e;
    }
    return nullptr;
  }

 private:
  XMLDocument doc_;
};

Eigen::Quaterniond Quat(const XMLElement* e) {
  if (e->Attribute("quat") == nullptr) return Eigen::Quaterniond::Identity();
  const Eigen::VectorXd q = Numbers(e, "quat");
  return Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized();
}

TEST(ComposeBaxter, FourteenPrefixedHingesWithExactlyTheUrdfLimits) {
  const ComposeOptions options = Defaults();
  Composed mjcf(ComposeWorkcell(options));
  const ArmDescription arm = LoadArmUrdf(options.arm_urdf);
  int hinges = 0;
  for (XMLElement* j : mjcf.All("joint")) hinges += std::string(j->Attribute("type")) == "hinge";
  EXPECT_EQ(hinges, 14 + 1);  // + valve_hinge of the stage
  for (const std::string prefix : {"master_", "remote_"}) {
    for (const Joint* joint : arm.MovableJoints()) {
      SCOPED_TRACE(prefix + joint->name);
      XMLElement* j = mjcf.Named("joint", prefix + joint->name);
      ASSERT_NE(j, nullptr);
      EXPECT_STREQ(j->Attribute("type"), "hinge");
      EXPECT_STREQ(j->Attribute("limited"), "true");
      EXPECT_EQ(Numbers(j, "range"), Eigen::Vector2d(joint->lower, joint->upper));  // exact
      EXPECT_EQ(Numbers(j, "damping")(0), 0.7);
      EXPECT_EQ(Numbers(j, "armature")(0), 0.01);
      EXPECT_STREQ(j->Parent()->ToElement()->Attribute("name"), (prefix + joint->child).c_str());
      XMLElement* motor = mjcf.Named("motor", prefix + joint->name);
      ASSERT_NE(motor, nullptr);
      EXPECT_STREQ(motor->Attribute("joint"), (prefix + joint->name).c_str());
      EXPECT_STREQ(motor->Attribute("ctrllimited"), "true");
      EXPECT_EQ(Numbers(motor, "ctrlrange"), Eigen::Vector2d(-joint->effort, joint->effort));
      EXPECT_EQ(Numbers(motor, "gear")(0), 1.0);
      XMLElement* speed = mjcf.Named("numeric", prefix + joint->name + "_qd_max");
      ASSERT_NE(speed, nullptr);
      EXPECT_EQ(Numbers(speed, "data")(0), joint->velocity);
    }
  }
  EXPECT_EQ(mjcf.All("motor").size(), 14u);
  EXPECT_EQ(Numbers(mjcf.Named("motor", "remote_s1"), "ctrlrange"), Eigen::Vector2d(-100, 100));
}

TEST(ComposeBaxter, ContactExclusionsCoverLinksUpToTwoJointsApartAndTheTorso) {
  Composed mjcf(ComposeWorkcell(Defaults()));
  std::set<std::pair<std::string, std::string>> got;
  for (XMLElement* e : mjcf.All("exclude"))
    got.emplace(e->Attribute("body1"), e->Attribute("body2"));
  // rigid groups of the Baxter arm, root to tip: wrist, hand (fixed joint) and the tool are one
  const std::vector<std::vector<std::string>> groups = {
      {"arm_mount"},   {"upper_shoulder"}, {"lower_shoulder"}, {"upper_elbow"},
      {"lower_elbow"}, {"upper_forearm"},  {"lower_forearm"},  {"wrist", "hand"}};
  std::set<std::pair<std::string, std::string>> expected;
  for (const std::string prefix : {"master_", "remote_"}) {
    std::vector<std::vector<std::string>> g = groups;
    if (prefix == "remote_") g.back().push_back("screwdriver");
    for (int a = 0; a < 3; ++a) {
      for (const std::string& link : g[a]) expected.emplace("torso", prefix + link);
    }
    for (std::size_t a = 0; a < g.size(); ++a) {
      for (std::size_t b = a + 1; b <= a + 2 && b < g.size(); ++b) {
        for (const std::string& x : g[a]) {
          for (const std::string& y : g[b]) expected.emplace(prefix + x, prefix + y);
        }
      }
    }
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(got.size(), 38u);
}

TEST(ComposeBaxter, InertialsSitesToolAndWeld) {
  Composed mjcf(ComposeWorkcell(Defaults()));
  // fullinertia in MJCF order Ixx Iyy Izz Ixy Ixz Iyz = BAXTER.md's table order
  XMLElement* us = mjcf.Named("body", "remote_upper_shoulder");
  ASSERT_NE(us, nullptr);
  const XMLElement* inertial = us->FirstChildElement("inertial");
  ASSERT_NE(inertial, nullptr);
  Eigen::VectorXd expected(6);
  expected << 0.04709102262, 0.03766976455, 0.03595988478, 0.00012787556, 0.00614870039,
      0.00078086899;
  EXPECT_EQ(Numbers(inertial, "fullinertia"), expected);
  EXPECT_EQ(Numbers(inertial, "mass")(0), 5.70044);
  // mounts
  XMLElement* mount = mjcf.Named("body", "master_arm_mount");
  EXPECT_EQ(Numbers(mount, "pos"), Eigen::Vector3d(0.024645, 0.219645, 0.118588));
  EXPECT_TRUE(Quat(mount).isApprox(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7854, Eigen::Vector3d::UnitZ())), kRotationTolerance));
  EXPECT_STREQ(mount->Parent()->ToElement()->Attribute("name"), "torso");
  // end-effector sites at the hand origins; the tool on the remote hand only
  for (const std::string prefix : {"master_", "remote_"}) {
    XMLElement* site = mjcf.Named("site", prefix + "ee");
    ASSERT_NE(site, nullptr);
    EXPECT_STREQ(site->Parent()->ToElement()->Attribute("name"), (prefix + "hand").c_str());
    EXPECT_EQ(Numbers(site, "pos"), Eigen::Vector3d::Zero());
  }
  XMLElement* tool = mjcf.Named("body", "remote_screwdriver");
  ASSERT_NE(tool, nullptr);
  EXPECT_STREQ(tool->Parent()->ToElement()->Attribute("name"), "remote_hand");
  XMLElement* tip = mjcf.Named("site", "remote_tool_tip");
  ASSERT_NE(tip, nullptr);
  EXPECT_EQ(tip->Parent(), tool);
  EXPECT_EQ(mjcf.Named("body", "master_screwdriver"), nullptr);
  EXPECT_NE(mjcf.Named("geom", "remote_screwdriver_shaft"), nullptr);
  XMLElement* weld = mjcf.Named("weld", "grasp_weld");
  ASSERT_NE(weld, nullptr);
  EXPECT_STREQ(weld->Attribute("body1"), "remote_hand");
  EXPECT_STREQ(weld->Attribute("body2"), "valve");
  EXPECT_STREQ(weld->Attribute("active"), "false");
  // collision geoms collide (in the full-contact model), visual ones do not; no geom adds mass
  // to a URDF link
  for (XMLElement* g : mjcf.All("geom")) {
    const std::string name = g->Attribute("name") != nullptr ? g->Attribute("name") : "";
    if (name.find("_visual") != std::string::npos) {
      EXPECT_STREQ(g->Attribute("contype"), "0");
    }
    if (name.find("_collision") != std::string::npos) {
      EXPECT_STREQ(g->Attribute("contype"), "1");
      EXPECT_STREQ(g->Attribute("mass"), "0");
    }
  }
  // the grasp sites: on both hands, grasp_offset along the hand's z axis, hand orientation
  for (const std::string prefix : {"master_", "remote_"}) {
    XMLElement* grasp = mjcf.Named("site", prefix + "grasp");
    ASSERT_NE(grasp, nullptr);
    EXPECT_STREQ(grasp->Parent()->ToElement()->Attribute("name"), (prefix + "hand").c_str());
    EXPECT_EQ(Numbers(grasp, "pos"), Eigen::Vector3d(0.0, 0.0, Defaults().grasp_offset));
    EXPECT_EQ(grasp->Attribute("quat"), nullptr);
  }
  ComposeOptions offset = Defaults();
  offset.grasp_offset = 0.125;
  Composed moved(ComposeWorkcell(offset));
  EXPECT_EQ(Numbers(moved.Named("site", "remote_grasp"), "pos"), Eigen::Vector3d(0, 0, 0.125));
  EXPECT_STREQ(mjcf.All("compiler").front()->Attribute("angle"), "radian");
}

std::set<std::pair<std::string, std::string>> Pairs(Composed& mjcf) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (XMLElement* e : mjcf.All("pair"))
    pairs.emplace(e->Attribute("geom1"), e->Attribute("geom2"));
  return pairs;
}

TEST(ComposeBaxter, OnlyTheTaskPairsAreCheckedTheDistalLinksAgainstTheTableTop) {
  Composed mjcf(ComposeWorkcell(Defaults()));
  EXPECT_STREQ(mjcf.All("option").front()->Attribute("collision"), "predefined");
  // the collision geoms of the links after e1 (lower_elbow on) and the tool, of both arms
  const std::vector<std::string> distal = {"lower_elbow", "upper_forearm", "lower_forearm", "wrist",
                                           "hand"};
  std::set<std::pair<std::string, std::string>> expected;
  for (const std::string prefix : {"master_", "remote_"}) {
    for (XMLElement* g : mjcf.All("geom")) {
      const std::string name = g->Attribute("name");
      for (const std::string& link : distal) {
        if (name.rfind(prefix + link + "_collision", 0) == 0) expected.emplace("table_top", name);
      }
    }
  }
  expected.emplace("table_top", "remote_screwdriver_handle");
  expected.emplace("table_top", "remote_screwdriver_shaft");
  EXPECT_EQ(Pairs(mjcf), expected);
  EXPECT_EQ(expected.size(), 14u);  // 6 collision geoms per Baxter arm from lower_elbow on, + 2

  // arm contacts: and every distal geom of one arm against every one of the other
  ComposeOptions with_arms = Defaults();
  with_arms.arm_contacts = true;
  Composed arms(ComposeWorkcell(with_arms));
  const std::set<std::pair<std::string, std::string>> arm_pairs = Pairs(arms);
  EXPECT_EQ(arm_pairs.size(), 14u + 6u * 8u);
  EXPECT_EQ(arm_pairs.count({"master_hand_collision0", "remote_screwdriver_shaft"}), 1u);
  // no arm geom after the last joint; the full-contact model has no pairs and the stage's option
  ComposeOptions none = Defaults();
  none.collide_from_joint = 8;
  Composed quiet(ComposeWorkcell(none));
  EXPECT_TRUE(Pairs(quiet).empty());
  ComposeOptions all = Defaults();
  all.all_contacts = true;
  Composed full(ComposeWorkcell(all));
  EXPECT_TRUE(Pairs(full).empty());
  EXPECT_EQ(full.All("option").front()->Attribute("collision"), nullptr);
  EXPECT_EQ(full.All("exclude").size(), 38u);
  // an obstacle the stage does not have
  ComposeOptions missing = Defaults();
  missing.obstacle_geoms = {"table_top", "shelf"};
  try {
    ComposeWorkcell(missing);
    ADD_FAILURE() << "expected a FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("geom 'shelf'"));
    EXPECT_THAT(e.what(), HasSubstr("not found (an obstacle of the arms' contact pairs)"));
  }
}

TEST(ComposeBaxter, WorkcellOptionsMoveTheValveAndTheTarget) {
  ComposeOptions options = Defaults();
  options.workcell.valve_position = Eigen::Vector3d(0.6, -1.0, 0.3);
  options.workcell.valve_angle = std::numbers::pi;
  options.workcell.target_position = Eigen::Vector3d(0.7, -0.5, -0.05);
  options.workcell.target_orientation = Eigen::Vector4d(0.0, 0.0, 1.0, 0.0);
  Composed mjcf(ComposeWorkcell(options));
  XMLElement* base = mjcf.Named("body", "valve_base");
  EXPECT_EQ(Numbers(base, "pos"), Eigen::Vector3d(0.6, -1.0, 0.3));
  // orientation kept from the stage: R_x(90°)
  EXPECT_TRUE(Quat(base).isApprox(
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX())),
      kRotationTolerance));
  // the valve body turned about the hinge axis (−z of valve_base) to π, and the hinge starts there
  XMLElement* hinge = mjcf.Named("joint", "valve_hinge");
  EXPECT_EQ(Numbers(hinge, "ref")(0), std::numbers::pi);
  const double angle = Quat(mjcf.Named("body", "valve"))
                           .angularDistance(Eigen::Quaterniond(
                               Eigen::AngleAxisd(std::numbers::pi, -Eigen::Vector3d::UnitZ())));
  EXPECT_LT(angle, 1e-15);
  XMLElement* target = mjcf.Named("body", "target");
  EXPECT_EQ(Numbers(target, "pos"), Eigen::Vector3d(0.7, -0.5, -0.05));
  EXPECT_TRUE(Quat(target).isApprox(Eigen::Quaterniond(0, 0, 1, 0), kRotationTolerance));
  EXPECT_STREQ(target->Attribute("mocap"), "true");
}

TEST(ComposeGeneric, AThreeLinkArmComposesTheSameWay) {
  ComposeOptions options = Defaults();
  options.arm_urdf = Data("three_link_arm.urdf");
  Composed mjcf(ComposeWorkcell(options));
  const ArmDescription arm = LoadArmUrdf(options.arm_urdf);
  for (const std::string prefix : {"master_", "remote_"}) {
    SCOPED_TRACE(prefix);
    for (const Joint* joint : arm.MovableJoints()) {
      XMLElement* j = mjcf.Named("joint", prefix + joint->name);
      ASSERT_NE(j, nullptr);
      EXPECT_STREQ(j->Attribute("type"), joint->type == JointType::kPrismatic ? "slide" : "hinge");
      EXPECT_EQ(Numbers(j, "range"), Eigen::Vector2d(joint->lower, joint->upper));
      EXPECT_EQ(Numbers(j, "axis"), joint->axis);
      EXPECT_EQ(Numbers(mjcf.Named("motor", prefix + joint->name), "ctrlrange"),
                Eigen::Vector2d(-joint->effort, joint->effort));
    }
    EXPECT_STREQ(mjcf.Named("site", prefix + "ee")->Parent()->ToElement()->Attribute("name"),
                 (prefix + "tip").c_str());
    // rotated inertial frame: fullinertia is R I R^T in the link axes
    const Eigen::Matrix3d& I = arm.links[2].inertial->I_C;
    Eigen::VectorXd expected(6);
    expected << I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2);
    const Eigen::VectorXd got =
        Numbers(mjcf.Named("body", prefix + "link2")->FirstChildElement("inertial"), "fullinertia");
    EXPECT_TRUE(testing::CompareMatrices(got, expected, 0.0));
    EXPECT_NE(expected(3), 0.0);  // the rotation really made it non-diagonal
  }
  EXPECT_STREQ(mjcf.Named("body", "remote_screwdriver")->Parent()->ToElement()->Attribute("name"),
               "remote_tip");
  EXPECT_EQ(mjcf.All("motor").size(), 6u);
  XMLElement* weld = mjcf.Named("weld", "grasp_weld");
  EXPECT_STREQ(weld->Attribute("body1"), "remote_tip");
  // a box geom gets half extents, a cylinder radius and half length
  const XMLElement* box = mjcf.Named("geom", "master_link2_collision0");
  EXPECT_EQ(Numbers(box, "size"), Eigen::Vector3d(0.15, 0.025, 0.025));
  const XMLElement* cylinder = mjcf.Named("geom", "master_link1_collision0");
  EXPECT_EQ(Numbers(cylinder, "size"), Eigen::Vector2d(0.04, 0.1));
}

/// The FileFormatError message of composing, or "".
std::string ComposeError(const ComposeOptions& options) {
  try {
    ComposeWorkcell(options);
  } catch (const core::FileFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(ComposeErrors, BadStagesAndInputsNameTheFile) {
  ComposeOptions options = Defaults();
  options.stage = Data("degree_stage.xml");
  EXPECT_THAT(ComposeError(options),
              HasSubstr("degree_stage.xml:<compiler>: the stage must declare <compiler "
                        "angle=\"radian\">"));
  options.stage = Data("malformed_stage.xml");
  EXPECT_THAT(ComposeError(options), ContainsRegex("malformed_stage.xml:[0-9]+: "));
  EXPECT_THAT(ComposeError(options), HasSubstr("malformed XML"));
  options.stage = Data("empty_stage.xml");
  EXPECT_THAT(ComposeError(options),
              HasSubstr("empty_stage.xml:body 'valve': not found (grasp_weld attaches it"));
  options.grasp_body.clear();
  EXPECT_EQ(ComposeError(options),
            Data("empty_stage.xml").string() +
                ":geom 'table_top': not found (an obstacle of the arms' contact pairs)");
  options.obstacle_geoms.clear();
  EXPECT_EQ(ComposeError(options), "");
  options.workcell.valve_angle = 1.0;
  EXPECT_THAT(ComposeError(options), HasSubstr("empty_stage.xml:joint 'valve_hinge': not found"));
  options = Defaults();
  options.arms[1].mount_frame = "middle_arm_mount";
  EXPECT_THAT(ComposeError(options),
              HasSubstr("baxter_torso.urdf:link 'middle_arm_mount': not found"));
  options = Defaults();
  options.arm_urdf = Data("missing_effort.urdf");
  EXPECT_THAT(ComposeError(options), HasSubstr("joint 'j2': no <limit> effort"));
  options = Defaults();
  options.stage = Data("no_such_stage.xml");
  EXPECT_THROW(ComposeWorkcell(options), core::MissingInputError);
}

TEST(ComposeErrors, AComposedFileIsNotAStage) {
  const std::filesystem::path dir = testing::MakeTempDir("robot_compose_twice");
  ComposeOptions options = Defaults();
  WriteComposed(dir / "composed.xml", options);
  options.stage = dir / "composed.xml";
  EXPECT_THAT(ComposeError(options), HasSubstr("body 'torso': the stage already contains a robot"));
}

TEST(ComposeStage, AssetFilesBecomeAbsoluteAndIncludesAreRefused) {
  const std::filesystem::path dir = testing::MakeTempDir("robot_stage_assets");
  {
    std::ofstream out(dir / "stage.xml");
    out << R"(<mujoco><compiler angle="radian" texturedir="textures"/>
      <asset><texture name="t" type="2d" file="wood.png"/></asset>
      <worldbody><body name="valve"/></worldbody></mujoco>)";
  }
  ComposeOptions options = Defaults();
  options.stage = dir / "stage.xml";
  options.obstacle_geoms.clear();  // no table
  Composed mjcf(ComposeWorkcell(options));
  EXPECT_EQ(std::string(mjcf.Named("texture", "t")->Attribute("file")),
            (dir / "textures" / "wood.png").lexically_normal().string());
  EXPECT_EQ(mjcf.All("compiler").front()->Attribute("texturedir"), nullptr);
  {
    std::ofstream out(dir / "include.xml");
    out << R"(<mujoco><compiler angle="radian"/><include file="other.xml"/>
      <worldbody/></mujoco>)";
  }
  options.stage = dir / "include.xml";
  EXPECT_THAT(ComposeError(options), HasSubstr("include.xml:1: <include> is not supported"));
}

TEST(ComposeStage, OutputIsDeterministic) {
  EXPECT_EQ(ComposeWorkcell(Defaults()), ComposeWorkcell(Defaults()));
}

TEST(WorkcellConfig, ParsesTheSectionAndRefusesUnknownKeys) {
  const core::ConfigNode root = core::ConfigNode::Parse(
      "workcell:\n"
      "  valve:\n"
      "    position: [0.6, -1.1, 0.25]\n"
      "    orientation: [2, 0, 0, 0]\n"
      "    angle: 2.5\n"
      "  target: {position: [0.7, -0.6, -0.1]}\n",
      "trial.yaml");
  const WorkcellOptions options = ParseWorkcellOptions(root.Child("workcell"));
  EXPECT_EQ(*options.valve_position, Eigen::Vector3d(0.6, -1.1, 0.25));
  EXPECT_EQ(*options.valve_orientation, Eigen::Vector4d(1, 0, 0, 0));  // normalised
  EXPECT_EQ(*options.valve_angle, 2.5);
  EXPECT_EQ(*options.target_position, Eigen::Vector3d(0.7, -0.6, -0.1));
  EXPECT_FALSE(options.target_orientation);

  const auto error = [](const std::string& text) -> std::string {
    try {
      ParseWorkcellOptions(core::ConfigNode::Parse(text, "trial.yaml").Child("workcell"));
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error("workcell:\n  valve:\n    angel: 1\n"),
              HasSubstr("trial.yaml:3:5: unknown key 'workcell.valve.angel'"));
  EXPECT_THAT(error("workcell:\n  valve: {position: [1, 2]}\n"), HasSubstr("trial.yaml:2:"));
  EXPECT_THAT(error("workcell:\n  valve: {position: [1, 2]}\n"), HasSubstr("expected 3 numbers"));
  EXPECT_THAT(error("workcell:\n  target: {orientation: [0, 0, 0, 0]}\n"),
              HasSubstr("quaternion has zero norm"));
}

}  // namespace
}  // namespace teleassist::robot
