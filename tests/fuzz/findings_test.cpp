// What the fuzz campaigns found (docs/FUZZING.md), each as the error a user now gets. The inputs
// themselves are in regressions/<target>/ and replay in every build (fuzz_replay.<target>), under
// the sanitizers in the asan preset; these tests pin the messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "teleassist/core/error.hpp"
#include "teleassist/robot/arm_description.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

using ::testing::HasSubstr;

std::filesystem::path Regression(const std::string& target, const std::string& name) {
  return testing::SourceDir() / "tests" / "fuzz" / "regressions" / target / name;
}

template <class Read>
std::string DataError(Read&& read) {
  try {
    read();
  } catch (const core::FileFormatError& e) {
    return e.what();
  }
  return "";
}

// urdf: a joint whose child already has a parent made urdfdom link the links in a cycle of
// shared pointers that it never freed (LeakSanitizer: 5 kB per file), and report "two root links"
TEST(FuzzFindings, UrdfLinkWithTwoParentJointsIsRefusedNamingBoth) {
  const std::filesystem::path file = Regression("urdf", "joint_loop_leak.urdf");
  EXPECT_THAT(DataError([&] { robot::LoadArmUrdf(file); }),
              HasSubstr("joint_loop_leak.urdf:joint 'j3': link 'link1' is already the child of "
                        "joint 'j1'"));
  EXPECT_THAT(DataError([&] { robot::LoadMountUrdf(file); }),
              HasSubstr("joint 'j3': link 'link1' is already the child of joint 'j1'"));
}

// urdf: the same cycle without a second parent (every link has one parent, so urdfdom finds no
// root link)
TEST(FuzzFindings, UrdfLoopOfJointsIsRefusedAtTheJointThatClosesIt) {
  const std::string xml = R"(<robot name="loop">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="ca" type="fixed"><parent link="c"/><child link="a"/></joint>
</robot>)";
  EXPECT_THAT(DataError([&] { robot::ParseMountUrdf(xml, "loop.urdf"); }),
              HasSubstr("loop.urdf:joint 'ca': closes a loop of joints (link 'a' would be its "
                        "own ancestor)"));
  const std::string self = R"(<robot name="self">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bb" type="fixed"><parent link="b"/><child link="b"/></joint>
</robot>)";
  EXPECT_THAT(DataError([&] { robot::ParseMountUrdf(self, "self.urdf"); }),
              HasSubstr("self.urdf:joint 'bb': link 'b' is already the child of joint 'ab'"));
}

}  // namespace
}  // namespace teleassist
