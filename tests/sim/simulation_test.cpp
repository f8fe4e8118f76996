#include "teleassist/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_fixture.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sim/model.hpp"
#include "testing.hpp"

namespace teleassist::sim {
namespace {

using testing::MujocoTest;

// a pendulum, a box dropped on a floor (contacts: the solver warm start matters), a mocap body
constexpr char kScene[] = R"(<mujoco model="scene">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="bob" pos="0 0 1.5">
      <joint name="swing" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.03" mass="1" contype="0" conaffinity="0"/>
      <site name="tip" pos="0 0 -0.5"/>
    </body>
    <body name="box" pos="0.5 0 0.3" euler="0.3 0.2 0.1">
      <freejoint/>
      <geom type="box" size="0.05 0.07 0.09" mass="0.5"/>
    </body>
    <body name="target" mocap="true" pos="0 0.5 0.5">
      <geom type="sphere" size="0.02" contype="0" conaffinity="0"/>
      <site name="target_site" pos="0.1 0 0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="swing" joint="swing" ctrllimited="true" ctrlrange="-5 5"/>
  </actuator>
</mujoco>
)";

// an undamped stiff spring on a slide joint: ω·dt = 1e4 · 0.01 = 100 >> 2, so semi-implicit Euler
// multiplies the amplitude by about (ω·dt)² per step and overflows within a few steps
constexpr char kUnstableSpring[] = R"(<mujoco model="spring">
  <option timestep="0.01" gravity="0 0 0"/>
  <worldbody>
    <body name="mass">
      <joint name="x" type="slide" axis="1 0 0" stiffness="1e8"/>
      <geom type="sphere" size="0.1" mass="1"/>
    </body>
  </worldbody>
</mujoco>
)";

class SimulationTest : public MujocoTest {
 protected:
  Model model_ = Model::FromString(kScene, "scene.xml");
};

// runs `steps` steps with a deterministic control pattern and records qpos and qvel
std::vector<double> Trajectory(const Model& model, Data* data, int steps) {
  const mjModel* m = model.get();
  mjData* d = data->get();
  std::vector<double> out;
  for (int i = 0; i < steps; ++i) {
    d->ctrl[0] = 3.0 * std::sin(0.01 * i);
    Step(m, d, 1);
    out.insert(out.end(), d->qpos, d->qpos + m->nq);
    out.insert(out.end(), d->qvel, d->qvel + m->nv);
  }
  return out;
}

TEST_F(SimulationTest, StepAdvancesTimeByTheStepCount) {
  Data data(model_);
  Step(model_.get(), data.get(), 250);
  EXPECT_DOUBLE_EQ(data.get()->time, 250 * 0.002);
  Step(model_.get(), data.get(), 0);
  EXPECT_DOUBLE_EQ(data.get()->time, 250 * 0.002);
  EXPECT_THROW(Step(model_.get(), data.get(), -1), std::invalid_argument);
}

TEST_F(SimulationTest, HugeVelocityIsReportedWithItsTime) {
  Data data(model_);
  Step(model_.get(), data.get(), 50);
  const double time_before = data.get()->time;
  ASSERT_GT(time_before, 0.09);
  data.get()->qvel[0] = 1e20;
  ExpectWarnings(1);
  try {
    Step(model_.get(), data.get(), 10);
    FAIL() << "expected DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kInternal);
    EXPECT_EQ(e.time(), time_before);
    EXPECT_EQ(e.warning(), mjWARN_BADQVEL);
    EXPECT_EQ(e.info(), 0);  // dof 0: the pendulum
    EXPECT_EQ(std::string(e.what()).rfind("simulation diverged at t = 0.1 s: BADQVEL (", 0), 0u)
        << e.what();
  }
}

TEST_F(SimulationTest, UnstableSpringIsReportedNotSilentlyReset) {
  const Model spring = Model::FromString(kUnstableSpring, "spring.xml");
  Data data(spring);
  data.get()->qpos[0] = 0.01;
  ExpectWarnings(1);
  try {
    Step(spring.get(), data.get(), 1000);
    FAIL() << "expected DivergenceError";
  } catch (const DivergenceError& e) {
    // the spring overflows after a few steps, not at the start
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LT(e.time(), 0.2);
    EXPECT_TRUE(e.warning() == mjWARN_BADQACC || e.warning() == mjWARN_BADQVEL ||
                e.warning() == mjWARN_BADQPOS)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("simulation diverged at t = "), std::string::npos);
  }
}

TEST_F(SimulationTest, BadControlIsReported) {
  Data data(model_);
  Step(model_.get(), data.get(), 5);
  data.get()->ctrl[0] = std::nan("");
  ExpectWarnings(1);
  try {
    Step(model_.get(), data.get(), 1);
    FAIL() << "expected DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.warning(), mjWARN_BADCTRL);
    EXPECT_NE(std::string(e.what()).find("s: BADCTRL ("), std::string::npos) << e.what();
  }
}

TEST_F(SimulationTest, FatalMujocoErrorBecomesAnExceptionAndDataStaysUsable) {
  Model broken = model_.Copy();
  Data data(broken);
  const int pstack = data.get()->pstack;
  broken.get_mutable()->opt.integrator = 99;  // not an mjtIntegrator
  try {
    Step(broken.get(), data.get(), 1);
    FAIL() << "expected MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_EQ(e.code(), core::ExitCode::kInternal);
    EXPECT_EQ(std::string(e.what()).rfind("mj_step at t = 0 s: ", 0), 0u) << e.what();
  }
  EXPECT_EQ(data.get()->pstack, pstack);
  // after a reset the same data steps normally again
  broken.get_mutable()->opt.integrator = mjINT_EULER;
  data.Reset(broken);
  Step(broken.get(), data.get(), 10);
  EXPECT_DOUBLE_EQ(data.get()->time, 10 * 0.002);
}

TEST_F(SimulationTest, SameTrialTwiceIsBitIdentical) {
  Data first(model_);
  Data second(model_);
  const std::vector<double> a = Trajectory(model_, &first, 600);
  const std::vector<double> b = Trajectory(model_, &second, 600);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "trajectories differ";
  // the box has landed on the floor, so the contact solver (and its warm start) took part
  EXPECT_GT(first.get()->ncon, 0);
}

TEST_F(SimulationTest, CopyFromIsAnExactRestart) {
  Data original(model_);
  Trajectory(model_, &original, 300);
  Data restarted(model_);
  restarted.CopyFrom(model_, original);
  EXPECT_EQ(restarted.get()->time, original.get()->time);
  const std::vector<double> a = Trajectory(model_, &original, 300);
  const std::vector<double> b = Trajectory(model_, &restarted, 300);
  EXPECT_TRUE(a == b) << "a restart from a full copy must continue bit-identically";
}

TEST_F(SimulationTest, ForwardDoesNotChangeTheTrajectory) {
  Data plain(model_);
  Data with_forward(model_);
  std::vector<double> a, b;
  for (int i = 0; i < 200; ++i) {
    Step(model_.get(), plain.get(), 1);
    Step(model_.get(), with_forward.get(), 1);
    Forward(model_.get(), with_forward.get());
  }
  for (int i = 0; i < model_.get()->nq; ++i) {
    EXPECT_EQ(plain.get()->qpos[i], with_forward.get()->qpos[i]) << "qpos " << i;
  }
}

TEST_F(SimulationTest, SiteBodyAndMocapPoses) {
  Data data(model_);
  mjData* d = data.get();
  const mjModel* m = model_.get();
  core::Pose X_WT;
  X_WT.p = Eigen::Vector3d(0.2, -0.1, 0.7);
  const double half = 0.5 * M_PI / 2;  // 90° about z
  X_WT.q = core::Quat4(std::cos(half), 0, 0, std::sin(half));
  SetMocapPose(m, d, "target", X_WT);
  Forward(m, d);
  const core::Pose body = BodyPose(m, d, "target");
  EXPECT_TRUE(testing::CompareMatrices(body.p, X_WT.p, 1e-15));
  EXPECT_TRUE(testing::CompareMatrices(body.q, X_WT.q, 1e-15));
  // the site sits 0.1 m along the body's x axis, which now points along world y
  const core::Pose site = SitePose(m, d, "target_site");
  EXPECT_TRUE(testing::CompareMatrices(site.p, Eigen::Vector3d(0.2, 0.0, 0.7), 1e-12));
  EXPECT_TRUE(testing::CompareMatrices(site.q, X_WT.q, 1e-12));
}

TEST_F(SimulationTest, UnknownNamesListTheModelsNames) {
  Data data(model_);
  try {
    SitePose(model_.get(), data.get(), "valve_frame");
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(), "model 'scene': no site 'valve_frame' (sites: tip, target_site)");
  }
  try {
    SetMocapPose(model_.get(), data.get(), "box", core::Pose());
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(), "model 'scene': body 'box' is not a mocap body");
  }
}

}  // namespace
}  // namespace teleassist::sim
