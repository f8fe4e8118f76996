#include "teleassist/robot/arm_description.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::robot {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

/// Round-off of a product of 8 rigid transforms (each exact to ~1e-16).
constexpr double kChainTolerance = 1e-12;
/// BAXTER.md prints the q = 0 hand position to 4 decimals.
constexpr double kFourDecimals = 5e-5;
/// urdfdom stores colours as float.
constexpr double kFloatColour = 1e-7;

std::filesystem::path BaxterUrdf() {
  return testing::SourceDir() / "models" / "baxter" / "baxter_arm.urdf";
}
std::filesystem::path Data(const std::string& name) {
  return testing::SourceDir() / "tests" / "data" / "robot" / name;
}

/// The message of the FileFormatError that loading `file` throws ("" if none is thrown).
std::string LoadError(const std::filesystem::path& file) {
  try {
    LoadArmUrdf(file);
  } catch (const core::FileFormatError& e) {
    return e.what();
  }
  return "";
}
std::string ParseError(const std::string& xml) {
  try {
    ParseArmUrdf(xml, "inline.urdf");
  } catch (const core::FileFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(BaxterUrdf, ChainNamesLimitsAndDynamicsAreThePublishedOnes) {
  const ArmDescription arm = LoadArmUrdf(BaxterUrdf());
  ASSERT_EQ(arm.dof(), 7);
  EXPECT_EQ(arm.root().name, "arm_mount");
  EXPECT_EQ(arm.end_effector().name, "hand");
  const std::vector<std::string> links = {"arm_mount",     "upper_shoulder", "lower_shoulder",
                                          "upper_elbow",   "lower_elbow",    "upper_forearm",
                                          "lower_forearm", "wrist",          "hand"};
  ASSERT_EQ(arm.links.size(), links.size());
  for (std::size_t i = 0; i < links.size(); ++i) EXPECT_EQ(arm.links[i].name, links[i]);
  // BAXTER.md table; s1 effort deliberately 100 N·m (see the URDF header comment)
  struct Row {
    const char* name;
    double lower, upper, velocity, effort;
  };
  const Row rows[] = {{"s0", -1.70167993878, 1.70167993878, 1.5, 50},
                      {"s1", -2.147, 1.047, 1.5, 100},
                      {"e0", -3.05417993878, 3.05417993878, 1.5, 50},
                      {"e1", -0.05, 2.618, 1.5, 50},
                      {"w0", -3.059, 3.059, 4.0, 15},
                      {"w1", -1.57079632679, 2.094, 4.0, 15},
                      {"w2", -3.059, 3.059, 4.0, 15}};
  const std::vector<const Joint*> joints = arm.MovableJoints();
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE(rows[i].name);
    EXPECT_EQ(joints[i]->name, rows[i].name);
    EXPECT_EQ(joints[i]->type, JointType::kRevolute);
    EXPECT_EQ(joints[i]->lower, rows[i].lower);
    EXPECT_EQ(joints[i]->upper, rows[i].upper);
    EXPECT_EQ(joints[i]->velocity, rows[i].velocity);
    EXPECT_EQ(joints[i]->effort, rows[i].effort);
    EXPECT_EQ(joints[i]->damping, 0.7);
    EXPECT_EQ(joints[i]->friction, 0.0);
    EXPECT_EQ(joints[i]->axis, Eigen::Vector3d::UnitZ());
  }
  EXPECT_EQ(arm.joints.back().name, "hand_joint");
  EXPECT_FALSE(arm.joints.back().movable());
}

TEST(BaxterUrdf, InertialsAreInTheRightOrderAndTheMovingMassIsPublished) {
  const ArmDescription arm = LoadArmUrdf(BaxterUrdf());
  double moving_mass = 0.0;
  for (std::size_t i = 1; i < arm.links.size(); ++i) {
    ASSERT_TRUE(arm.links[i].inertial) << arm.links[i].name;
    moving_mass += arm.links[i].inertial->mass;
  }
  EXPECT_NEAR(moving_mass, 19.71, 0.005);  // BAXTER.md: 19.71 kg, printed to 2 decimals
  // upper_shoulder, table order Ixx Iyy Izz Ixy Ixz Iyz: a swap of URDF's ixz/iyy would show here
  const Inertial& us = *arm.links[1].inertial;
  EXPECT_EQ(us.mass, 5.70044);
  EXPECT_EQ(us.p_LC, Eigen::Vector3d(0.01783, 0.00086, 0.19127));
  Eigen::Matrix3d I;
  I << 0.04709102262, 0.00012787556, 0.00614870039,  //
      0.00012787556, 0.03766976455, 0.00078086899,   //
      0.00614870039, 0.00078086899, 0.03595988478;
  EXPECT_TRUE(testing::CompareMatrices(us.I_C, I, 0.0));
}

TEST(BaxterUrdf, StretchedHandPositionMatchesBaxterMd) {
  const ArmDescription arm = LoadArmUrdf(BaxterUrdf());
  const MountDescription torso =
      LoadMountUrdf(testing::SourceDir() / "models" / "baxter" / "baxter_torso.urdf");
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  for (const auto& [mount, sign] : {std::pair<std::string, double>{"left_arm_mount", 1.0},
                                    std::pair<std::string, double>{"right_arm_mount", -1.0}}) {
    SCOPED_TRACE(mount);
    const Eigen::Isometry3d X_TM = torso.X_BF.at(mount);
    const Eigen::Vector3d s0 = (X_TM * ForwardKinematics(arm, q0, 1)).translation();
    EXPECT_TRUE(testing::CompareMatrices(s0, Eigen::Vector3d(0.064027, sign * 0.259027, 0.129626),
                                         5e-7));  // printed to 6 decimals
    const Eigen::Vector3d hand = (X_TM * ForwardKinematics(arm, q0)).translation();
    EXPECT_TRUE(testing::CompareMatrices(hand, Eigen::Vector3d(0.7975, sign * 0.9925, 0.3210),
                                         kFourDecimals));
  }
}

TEST(BaxterUrdf, TorsoIsAMountDescriptionWithTwoFrames) {
  const MountDescription torso =
      LoadMountUrdf(testing::SourceDir() / "models" / "baxter" / "baxter_torso.urdf");
  EXPECT_EQ(torso.base.name, "torso");
  ASSERT_TRUE(torso.base.inertial);
  EXPECT_EQ(torso.base.inertial->mass, 35.336455);
  EXPECT_EQ(torso.X_BF.size(), 2u);
  EXPECT_TRUE(testing::CompareMatrices(torso.X_BF.at("right_arm_mount").translation(),
                                       Eigen::Vector3d(0.024645, -0.219645, 0.118588), 0.0));
}

TEST(GenericUrdf, InertialFrameRotationIsAppliedToTheInertia) {
  const ArmDescription arm = LoadArmUrdf(Data("three_link_arm.urdf"));
  ASSERT_EQ(arm.dof(), 3);
  EXPECT_EQ(arm.MovableJoints()[2]->type, JointType::kPrismatic);
  EXPECT_EQ(arm.end_effector().name, "tip");
  // URDF rpy is fixed-axis X-Y-Z: R = Rz(yaw) Ry(pitch) Rx(roll)
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d I_principal = Eigen::Vector3d(0.002, 0.012, 0.013).asDiagonal();
  const Eigen::Matrix3d expected = R * I_principal * R.transpose();
  EXPECT_TRUE(testing::CompareMatrices(arm.links[2].inertial->I_C, expected, 1e-15));
  EXPECT_EQ(arm.links[3].collisions.front().type, Shape::Type::kSphere);
  ASSERT_TRUE(arm.links[1].visuals.front().rgba);
  EXPECT_TRUE(testing::CompareMatrices(*arm.links[1].visuals.front().rgba,
                                       Eigen::Vector4d(0.1, 0.2, 0.8, 1.0), kFloatColour));
}

TEST(GenericUrdf, ForwardKinematicsMovesAlongPrismaticAxes) {
  const ArmDescription arm = LoadArmUrdf(Data("three_link_arm.urdf"));
  const Eigen::Vector3d q0_tip = ForwardKinematics(arm, Eigen::Vector3d::Zero()).translation();
  const Eigen::Vector3d slid = ForwardKinematics(arm, Eigen::Vector3d(0, 0, 0.07)).translation();
  // j2 turns link2's x axis into the base x axis at q = 0, so j3 slides along base x
  EXPECT_TRUE(
      testing::CompareMatrices(slid - q0_tip, Eigen::Vector3d(0.07, 0, 0), kChainTolerance));
  EXPECT_TRUE(testing::CompareMatrices(q0_tip, Eigen::Vector3d(0.34, 0, 0.25), kChainTolerance));
  EXPECT_THROW(ForwardKinematics(arm, Eigen::Vector2d::Zero()), std::invalid_argument);
}

TEST(UrdfErrors, EachBrokenFileNamesTheFileThePlaceAndTheProblem) {
  EXPECT_THAT(LoadError(Data("branch.urdf")),
              HasSubstr("branch.urdf:link 'link2': has 2 child links"));
  EXPECT_THAT(LoadError(Data("branch.urdf")), HasSubstr("single serial chain"));
  EXPECT_THAT(LoadError(Data("disconnected.urdf")),
              HasSubstr("disconnected.urdf:link 'orphan': not connected"));
  EXPECT_THAT(LoadError(Data("missing_effort.urdf")),
              HasSubstr("missing_effort.urdf:joint 'j2': no <limit> effort"));
  EXPECT_THAT(LoadError(Data("missing_limit.urdf")),
              HasSubstr("missing_limit.urdf:joint 'j1': no <limit>"));
  EXPECT_THAT(LoadError(Data("non_pd_inertia.urdf")),
              HasSubstr("non_pd_inertia.urdf:link 'link2': inertia is not positive definite"));
  EXPECT_THAT(LoadError(Data("zero_mass.urdf")),
              HasSubstr("zero_mass.urdf:8: link 'link1': mass 0 is not a finite positive number"));
  EXPECT_THAT(LoadError(Data("malformed.urdf")), ContainsRegex("malformed.urdf:[0-9]+: "));
  EXPECT_THAT(LoadError(Data("malformed.urdf")), HasSubstr("malformed XML: XML_ERROR_"));
}

TEST(UrdfErrors, MissingFileIsMissingInput) {
  try {
    LoadArmUrdf(Data("no_such_arm.urdf"));
    FAIL() << "expected MissingInputError";
  } catch (const core::MissingInputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_arm.urdf"));
    EXPECT_EQ(e.code(), core::ExitCode::kNoInput);
  }
}

const char* const kOneJoint = R"(<robot name="one">
  <link name="base"/>
  <link name="moving">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    GEOMETRY
  </link>
  <joint name="j" type="TYPE">
    <parent link="base"/><child link="moving"/>
    <axis xyz="AXIS"/>
    <limit lower="LOWER" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>)";

std::string OneJoint(const std::string& type = "revolute", const std::string& axis = "0 0 1",
                     const std::string& lower = "-1", const std::string& geometry = "") {
  std::string xml = kOneJoint;
  const auto replace = [&xml](const std::string& key, const std::string& value) {
    xml.replace(xml.find(key), key.size(), value);
  };
  replace("TYPE", type);
  replace("AXIS", axis);
  replace("LOWER", lower);
  replace("GEOMETRY", geometry);
  return xml;
}

TEST(UrdfErrors, JointAndGeometryProblems) {
  EXPECT_EQ(ParseError(OneJoint()), "");
  EXPECT_THAT(ParseError(OneJoint("continuous")),
              HasSubstr("inline.urdf:joint 'j': type 'continuous' is not supported"));
  EXPECT_THAT(ParseError(OneJoint("revolute", "0 0 2")),
              HasSubstr("inline.urdf:joint 'j': axis (0 0 2) is not a unit vector (norm 2)"));
  EXPECT_THAT(ParseError(OneJoint("revolute", "0 0 1", "1")),
              HasSubstr("inline.urdf:joint 'j': <limit> lower 1 is not below upper 1"));
  EXPECT_THAT(ParseError(OneJoint(
                  "revolute", "0 0 1", "-1",
                  R"(<collision><geometry><mesh filename="arm.dae"/></geometry></collision>)")),
              HasSubstr("inline.urdf:link 'moving': mesh geometry is not supported"));
  std::string no_inertial = OneJoint();
  no_inertial.erase(no_inertial.find("<inertial>"),
                    no_inertial.find("</inertial>") + 11 - no_inertial.find("<inertial>"));
  EXPECT_THAT(ParseError(no_inertial), HasSubstr("inline.urdf:link 'moving': no <inertial>"));
  std::string triangle = OneJoint();
  triangle.replace(triangle.find("izz=\"0.01\""), 10, "izz=\"0.03\"");
  EXPECT_THAT(ParseError(triangle),
              HasSubstr("inline.urdf:link 'moving': inertia violates the triangle inequality"));
  EXPECT_THAT(ParseError("<urdf/>"), HasSubstr("inline.urdf: no <robot> element"));
}

TEST(UrdfErrors, NonFiniteNumbersNameTheLineOfTheirElement) {
  // urdfdom gives no line numbers, and read a mass of nan as 0 ("mass 0 is not positive")
  const auto with = [](const std::string& from, const std::string& to) {
    std::string xml = OneJoint();
    xml.replace(xml.find(from), from.size(), to);
    return xml;
  };
  EXPECT_EQ(ParseError(with("<mass value=\"1\"/>", "<mass value=\"nan\"/>")),
            "inline.urdf:4: link 'moving': mass nan is not a finite positive number");
  EXPECT_EQ(ParseError(with("<mass value=\"1\"/>", "<mass value=\"-inf\"/>")),
            "inline.urdf:4: link 'moving': mass -inf is not a finite positive number");
  EXPECT_EQ(ParseError(with("<mass value=\"1\"/>", "<mass value=\"-2\"/>")),
            "inline.urdf:4: link 'moving': mass -2 is not a finite positive number");
  EXPECT_EQ(ParseError(with("ixx=\"0.01\"", "ixx=\"INF\"")),
            "inline.urdf:4: link 'moving': <inertia ixx=\"INF\">: INF is not a finite number");
  EXPECT_EQ(ParseError(with("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 NaN 1\"/>")),
            "inline.urdf:9: joint 'j': <axis xyz=\"0 NaN 1\">: NaN is not a finite number");
  EXPECT_EQ(ParseError(with("lower=\"-1\"", "lower=\"-1e999\"")),
            "inline.urdf:10: joint 'j': <limit lower=\"-1e999\">: -1e999 is not a finite number");
  EXPECT_EQ(ParseError(OneJoint("revolute", "0 0 1", "-1",
                                "<visual><origin rpy=\"0 0 nan\"/><geometry><box size=\"1 1 1\"/>"
                                "</geometry></visual>")),
            "inline.urdf:5: link 'moving': <origin rpy=\"0 0 nan\">: nan is not a finite number");
  EXPECT_EQ(ParseError(OneJoint("revolute", "0 0 1", "-1",
                                "<collision><geometry>\n<sphere radius=\"inf\"/></geometry>"
                                "</collision>")),
            "inline.urdf:6: link 'moving': <sphere radius=\"inf\">: inf is not a finite number");
  // a name that reads as a number is still a name
  std::string named_nan = with("name=\"moving\"", "name=\"nan\"");
  named_nan.replace(named_nan.find("link=\"moving\""), 13, "link=\"nan\"");
  EXPECT_EQ(ParseError(named_nan), "");
  // the mount reader makes the same checks
  EXPECT_THROW(ParseMountUrdf(R"(<robot name="m"><link name="b"><inertial><mass value="nan"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)",
                              "mount.urdf"),
               core::FileFormatError);
}

TEST(UrdfErrors, UrdfdomFailuresCarryItsMessageAndPrintNothing) {
  // a joint naming an undeclared parent link passes our pre-checks; urdfdom refuses it and logs
  // through console_bridge
  const std::string xml = R"(<robot name="x"><link name="a"/><link name="b"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="k" type="fixed"><parent link="ghost"/><child link="a"/></joint></robot>)";
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const std::string message = ParseError(xml);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(message, HasSubstr("inline.urdf: urdfdom could not parse the file: "));
  EXPECT_THAT(message, HasSubstr("ghost"));
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(MountErrors, MovableJointsAndMassiveFramesAreRefused) {
  try {
    ParseMountUrdf(OneJoint(), "torso.urdf");
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("torso.urdf:joint 'j': a mount description has fixed joints only"));
  }
}

}  // namespace
}  // namespace teleassist::robot
