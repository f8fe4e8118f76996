#include "teleassist/sim/arm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "sim_fixture.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist::sim {
namespace {

using testing::CompareMatrices;
using testing::MujocoTest;

// a 3-link spatial arm with non-parallel, non-orthogonal axes, offset masses, a geared motor,
// armature and a speed limit in a custom numeric
constexpr char kArm[] = R"(<mujoco model="arm3">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <custom><numeric name="t_j1_qd_max" data="1.5"/></custom>
  <worldbody>
    <body name="t_link1" pos="0.1 -0.2 0.5" quat="0.9 0.1 0.3 0.2">
      <joint name="t_j1" type="hinge" axis="0 0 1" limited="true" range="-2 2" armature="0.02"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.04" mass="1"/>
      <body name="t_link2" pos="0.3 0 0">
        <joint name="t_j2" type="hinge" axis="0 1 0" limited="true" range="-2.5 1"/>
        <geom type="capsule" fromto="0 0 0 0.25 0 0.05" size="0.03" mass="0.7"/>
        <body name="t_link3" pos="0.25 0 0.05" euler="0.2 -0.4 0.1">
          <joint name="t_j3" type="hinge" axis="1 0 1"/>
          <geom type="box" size="0.05 0.02 0.03" pos="0.05 0.01 0" mass="0.3"/>
          <site name="t_ee" pos="0.1 0.02 0.03" euler="0.3 0 0.5"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="t_j1" joint="t_j1" gear="2" ctrllimited="true" ctrlrange="-10 10"/>
    <motor name="t_j2" joint="t_j2" ctrllimited="true" ctrlrange="-8 9"/>
    <motor name="t_j3" joint="t_j3"/>
  </actuator>
</mujoco>
)";

const std::vector<std::string> kJoints = {"j1", "j2", "j3"};

// central differences with step h: truncation ~h²·|f'''|/6 ≈ 1e-13, rounding ~1e-16/h ≈ 1e-10
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-8;
// J̇q̇ is a difference of Jacobians times q̇ (|q̇| ≈ 1): rounding ~1e-16·|J|/h ≈ 1e-10, amplified
constexpr double kJdotTolerance = 1e-7;
// quantities computed two ways by exact arithmetic on the same inputs
constexpr double kExactTolerance = 1e-12;

class ArmTest : public MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    q_ << 0.4, -0.7, 1.1;
    qd_ << 0.9, -1.3, 0.6;
  }
  // state at (q, qd), derived quantities current
  void SetState(const Arm& arm, const Eigen::Vector3d& q, const Eigen::Vector3d& qd) {
    arm.SetPositions(model_.get(), data_.get(), q);
    arm.SetVelocities(model_.get(), data_.get(), qd);
    Forward(model_.get(), data_.get());
  }
  Model model_ = Model::FromString(kArm, "arm3.xml");
  Data data_{model_};
  Eigen::Vector3d q_, qd_;
};

TEST_F(ArmTest, IndicesAndLimits) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  ASSERT_EQ(arm.dof(), 3);
  const double inf = std::numeric_limits<double>::infinity();
  const core::ArmLimits& limits = arm.limits();
  EXPECT_EQ(limits.q_min, Eigen::Vector3d(-2, -2.5, -inf));
  EXPECT_EQ(limits.q_max, Eigen::Vector3d(2, 1, inf));
  // gear 2 × ctrl 10; min(|-8|, 9); unlimited
  EXPECT_EQ(limits.tau_max, Eigen::Vector3d(20, 8, inf));
  EXPECT_EQ(limits.qd_max, Eigen::Vector3d(1.5, inf, inf));
}

TEST_F(ArmTest, JacobianMatchesFiniteDifferencesOfTheSitePose) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  core::ArmState state;
  state.Resize(3);
  SetState(arm, q_, qd_);
  arm.Read(model_.get(), data_.get(), &state);
  EXPECT_EQ(state.q, q_);
  EXPECT_EQ(state.qd, qd_);

  Eigen::MatrixXd J_fd(6, 3);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();
    dq(i) = kFdStep;
    SetState(arm, q_ + dq, qd_);
    const core::Pose plus = SitePose(model_.get(), data_.get(), "t_ee");
    SetState(arm, q_ - dq, qd_);
    const core::Pose minus = SitePose(model_.get(), data_.get(), "t_ee");
    J_fd.block<3, 1>(0, i) = (plus.p - minus.p) / (2 * kFdStep);
    // ω: rotation vector of R+ R−ᵀ over 2h
    const Eigen::Matrix3d dR = plus.AsIsometry().linear() * minus.AsIsometry().linear().transpose();
    const Eigen::AngleAxisd aa(dR);
    J_fd.block<3, 1>(3, i) = aa.angle() * aa.axis() / (2 * kFdStep);
  }
  EXPECT_TRUE(CompareMatrices(state.J, J_fd, kFdTolerance));
  // the twist is J q̇ (fixed base: the arm's dofs are all the chain's dofs)
  EXPECT_TRUE(CompareMatrices(state.V_WE, state.J * qd_, kExactTolerance));
  // the pose is the site's
  SetState(arm, q_, qd_);
  const core::Pose site = SitePose(model_.get(), data_.get(), "t_ee");
  EXPECT_EQ(state.X_WE.p, site.p);
  EXPECT_EQ(state.X_WE.q, site.q);
}

TEST_F(ArmTest, MassMatrixAndBiasMatchMujoco) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  core::ArmState state;
  state.Resize(3);
  SetState(arm, q_, qd_);
  arm.Read(model_.get(), data_.get(), &state);
  const mjModel* m = model_.get();

  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> full;
  mj_fullM(m, full.data(), data_.get()->qM);
  EXPECT_TRUE(CompareMatrices(state.M, full, 0.0));
  EXPECT_TRUE(CompareMatrices(state.M, state.M.transpose(), 0.0));
  EXPECT_EQ(state.bias, Eigen::Map<const Eigen::Vector3d>(data_.get()->qfrc_bias));

  // independent check by inverse dynamics: rne(q̈ = e_i) − rne(q̈ = 0) = M e_i (rne omits armature)
  Data scratch(model_);
  scratch.CopyFrom(model_, data_);
  mjData* s = scratch.get();
  Eigen::Vector3d bias, column;
  mju_zero(s->qacc, m->nv);
  mj_rne(m, s, 1, bias.data());
  EXPECT_TRUE(CompareMatrices(bias, state.bias, kExactTolerance));
  for (int i = 0; i < 3; ++i) {
    mju_zero(s->qacc, m->nv);
    s->qacc[i] = 1.0;
    mj_rne(m, s, 1, column.data());
    column -= bias;
    column(i) += m->dof_armature[i];
    EXPECT_TRUE(CompareMatrices(state.M.col(i), column, kExactTolerance)) << "column " << i;
  }
}

TEST_F(ArmTest, BiasIncludesPassiveForcesAfterStep1) {
  // the same arm with joint damping and a joint spring on two of its joints
  std::string xml = kArm;
  const std::string j1 = R"(<joint name="t_j1" type="hinge")";
  const std::string j2 = R"(<joint name="t_j2" type="hinge")";
  xml.replace(xml.find(j1), j1.size(), j1 + R"( damping="0.7")");
  xml.replace(xml.find(j2), j2.size(), j2 + R"( damping="0.4" stiffness="3" springref="0.2")");
  const Model model = Model::FromString(xml, "arm3_damped.xml");
  Data data(model);
  const mjModel* m = model.get();
  mjData* d = data.get();
  const Arm arm(m, "t_", "t_ee", kJoints);
  core::ArmState state, rne;
  state.Resize(3);
  rne.Resize(3);
  arm.SetPositions(m, d, q_);
  arm.SetVelocities(m, d, Eigen::Vector3d::Zero());
  Forward(m, d);
  // a velocity set after the last Forward: Step1 alone must bring the passive forces up to date
  arm.SetVelocities(m, d, qd_);
  Step1(m, d);
  arm.Read(m, d, &state);
  arm.Read(m, d, &rne, Arm::BiasTerms::kRneOnly);
  // passive force by hand: −damping·q̇ − stiffness·(q − springref)
  const Eigen::Vector3d passive(-0.7 * qd_(0), -0.4 * qd_(1) - 3.0 * (q_(1) - 0.2), 0.0);
  EXPECT_EQ(rne.bias, Eigen::Map<const Eigen::Vector3d>(d->qfrc_bias));
  EXPECT_TRUE(CompareMatrices(state.bias, rne.bias - passive, kExactTolerance));
  // and the bias closes the equation of motion with the actuators alone: M q̈ + bias = τ
  const Eigen::Vector3d tau(1.5, -2.0, 0.7);
  arm.WriteTorques(d, tau);
  Step2(m, d);
  const Eigen::Vector3d qacc = Eigen::Map<const Eigen::Vector3d>(d->qacc);
  EXPECT_TRUE(CompareMatrices(state.M * qacc + state.bias, tau, kExactTolerance));
  EXPECT_GT((rne.M * qacc + rne.bias - tau).norm(), 0.5);  // without the passive forces it is off
}

TEST_F(ArmTest, JdotQdMatchesFiniteDifferenceOfTheJacobian) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  core::ArmState state, plus, minus;
  state.Resize(3);
  plus.Resize(3);
  minus.Resize(3);
  SetState(arm, q_, qd_);
  arm.Read(model_.get(), data_.get(), &state);
  ASSERT_GT(state.Jdot_qd.norm(), 0.1);  // a case where the term matters

  // J̇ = dJ/dq · q̇ ≈ (J(q + h q̇) − J(q − h q̇)) / 2h
  SetState(arm, q_ + kFdStep * qd_, qd_);
  arm.Read(model_.get(), data_.get(), &plus);
  SetState(arm, q_ - kFdStep * qd_, qd_);
  arm.Read(model_.get(), data_.get(), &minus);
  const Eigen::Matrix<double, 6, 1> fd = (plus.J - minus.J) / (2 * kFdStep) * qd_;
  EXPECT_TRUE(CompareMatrices(state.Jdot_qd, fd, kJdotTolerance));

  // and against MuJoCo's own site acceleration at q̈ = 0 (cacc includes −gravity at the root)
  SetState(arm, q_, qd_);
  Data scratch(model_);
  scratch.CopyFrom(model_, data_);
  mju_zero(scratch.get()->qacc, model_.get()->nv);
  mj_rnePostConstraint(model_.get(), scratch.get());
  mjtNum acc[6];  // [rot; lin]
  mj_objectAcceleration(model_.get(), scratch.get(), mjOBJ_SITE, arm.site_id(), acc, 0);
  Eigen::Matrix<double, 6, 1> expected;
  for (int r = 0; r < 3; ++r) {
    expected(r) = acc[3 + r] + model_.get()->opt.gravity[r];
    expected(3 + r) = acc[r];
  }
  EXPECT_TRUE(CompareMatrices(state.Jdot_qd, expected, kExactTolerance));
}

TEST_F(ArmTest, TorquesLandInCtrlAndHoldTheArm) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  core::ArmState state;
  state.Resize(3);
  SetState(arm, q_, Eigen::Vector3d::Zero());
  arm.Read(model_.get(), data_.get(), &state);
  // gravity compensation: τ = bias at rest (all within the ctrl ranges)
  arm.WriteTorques(data_.get(), state.bias);
  EXPECT_EQ(data_.get()->ctrl[0], state.bias(0) / 2.0);  // gear 2
  EXPECT_EQ(data_.get()->ctrl[1], state.bias(1));
  EXPECT_EQ(data_.get()->ctrl[2], state.bias(2));
  Forward(model_.get(), data_.get());
  EXPECT_TRUE(CompareMatrices(Eigen::Map<const Eigen::Vector3d>(data_.get()->qfrc_actuator),
                              state.bias, kExactTolerance));
  // the arm is held: q̈ = M⁻¹ (τ − bias) = 0
  EXPECT_TRUE(CompareMatrices(Eigen::Map<const Eigen::Vector3d>(data_.get()->qacc),
                              Eigen::Vector3d::Zero(), kExactTolerance));
  EXPECT_THROW(arm.WriteTorques(data_.get(), Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

TEST_F(ArmTest, MissingNamesAreNamed) {
  try {
    Arm arm(model_.get(), "remote_", "t_ee", kJoints);
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(),
                 "model 'arm3': arm 'remote_': no joint 'remote_j1' (joints: t_j1, t_j2, t_j3)");
  }
  // the Baxter joint names by default
  try {
    Arm arm(model_.get(), "t_", "t_ee");
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no joint 't_s0'"), std::string::npos) << e.what();
  }
  try {
    Arm arm(model_.get(), "t_", "remote_tool_tip", kJoints);
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_STREQ(e.what(),
                 "model 'arm3': arm 't_': no end-effector site 'remote_tool_tip' "
                 "(sites: t_ee)");
  }
}

TEST_F(ArmTest, ActuatorsMustBeTorqueMotorsOnTheirJoints) {
  // the same arm with a position servo in place of the t_j3 motor
  std::string xml = kArm;
  const std::string motor = R"(<motor name="t_j3" joint="t_j3"/>)";
  xml.replace(xml.find(motor), motor.size(), R"(<position name="t_j3" joint="t_j3" kp="10"/>)");
  const Model servo = Model::FromString(xml, "arm3_servo.xml");
  try {
    Arm arm(servo.get(), "t_", "t_ee", kJoints);
    FAIL() << "expected FileFormatError";
  } catch (const core::FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("actuator 't_j3' is not a torque motor"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ArmTest, WrongSizesAreRejected) {
  const Arm arm(model_.get(), "t_", "t_ee", kJoints);
  core::ArmState state;
  state.Resize(7);
  EXPECT_THROW(arm.Read(model_.get(), data_.get(), &state), std::invalid_argument);
  EXPECT_THROW(arm.SetPositions(model_.get(), data_.get(), Eigen::VectorXd::Zero(7)),
               std::invalid_argument);
}

}  // namespace
}  // namespace teleassist::sim
