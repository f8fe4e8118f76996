// The composed workcell in MuJoCo: limits read back exactly, forward kinematics against the DH
// table, gravity compensation, reachability of the task objects, a contact-free start.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "teleassist/core/arm_state.hpp"
#include "teleassist/robot/arm_description.hpp"
#include "teleassist/robot/dh.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/handlers.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist {
namespace {

/// MuJoCo's kinematics vs. the DH product: both are ~8 rigid-transform products in double.
constexpr double kFkTolerance = 1e-9;
/// BAXTER.md prints the q = 0 hand position to 4 decimals.
constexpr double kFourDecimals = 5e-5;
/// The brief's hold criterion for gravity compensation.
constexpr double kHoldTolerance = 1e-3;
/// Reachability: the IK below converges to 1e-5 m where a pose is reachable; 1 mm leaves margin.
constexpr double kReachTolerance = 1e-3;
/// Tool axis alignment for reachability (rad).
constexpr double kAxisTolerance = 1e-2;

const char* const kJoints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
using Vector7d = Eigen::Matrix<double, 7, 1>;

/// BAXTER.md's comfortable start pose (right arm; the left one mirrored).
Vector7d StartPose(bool remote) {
  Vector7d q;
  if (remote) {
    q << 0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269;
  } else {
    q << -0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269;
  }
  return q;
}

class Workcell : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_ = new robot::ComposeOptions(robot::ComposeOptions::Defaults(testing::SourceDir()));
    model_ =
        new sim::Model(sim::Model::FromString(robot::ComposeWorkcell(*options_), "composed.xml"));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete options_;
  }
  void SetUp() override { warnings_before_ = sim::WarningCount(); }
  // a test fails on any MuJoCo warning
  void TearDown() override {
    EXPECT_EQ(sim::WarningCount(), warnings_before_) << "MuJoCo warned: " << sim::LastWarning();
  }
  const mjModel* m() const { return model_->get(); }

  static robot::ComposeOptions* options_;
  static sim::Model* model_;
  long warnings_before_ = 0;
};
robot::ComposeOptions* Workcell::options_ = nullptr;
sim::Model* Workcell::model_ = nullptr;

/// The arm's number of robot-robot or robot-world contacts (valve geoms do not touch the robot).
int RobotContacts(const mjModel* m, const mjData* d) {
  int n = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const std::string a = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[d->contact[c].geom1]);
    const std::string b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[d->contact[c].geom2]);
    const auto robot = [](const std::string& s) {
      return s.rfind("master_", 0) == 0 || s.rfind("remote_", 0) == 0 || s == "torso";
    };
    n += robot(a) || robot(b);
  }
  return n;
}

TEST_F(Workcell, ArmHingesAndActuatorsCarryExactlyTheUrdfLimits) {
  const robot::ArmDescription arm = robot::LoadArmUrdf(options_->arm_urdf);
  int arm_hinges = 0;
  for (int j = 0; j < m()->njnt; ++j) {
    const std::string name = mj_id2name(m(), mjOBJ_JOINT, j);
    arm_hinges += m()->jnt_type[j] == mjJNT_HINGE &&
                  (name.rfind("master_", 0) == 0 || name.rfind("remote_", 0) == 0);
  }
  EXPECT_EQ(arm_hinges, 14);
  EXPECT_EQ(m()->nu, 14);
  for (const std::string prefix : {"master_", "remote_"}) {
    const sim::Arm sim_arm(m(), prefix, prefix + "ee");
    for (int i = 0; i < 7; ++i) {
      const robot::Joint& joint = *arm.MovableJoints()[i];
      const std::string name = prefix + joint.name;
      SCOPED_TRACE(name);
      const int j = mj_name2id(m(), mjOBJ_JOINT, name.c_str());
      const int u = mj_name2id(m(), mjOBJ_ACTUATOR, name.c_str());
      ASSERT_GE(j, 0);
      ASSERT_GE(u, 0);
      EXPECT_TRUE(m()->jnt_limited[j]);
      EXPECT_EQ(m()->jnt_range[2 * j], joint.lower);
      EXPECT_EQ(m()->jnt_range[2 * j + 1], joint.upper);
      EXPECT_TRUE(m()->actuator_ctrllimited[u]);
      EXPECT_EQ(m()->actuator_ctrlrange[2 * u], -joint.effort);
      EXPECT_EQ(m()->actuator_ctrlrange[2 * u + 1], joint.effort);
      EXPECT_EQ(m()->actuator_trnid[2 * u], j);
      EXPECT_EQ(m()->dof_damping[m()->jnt_dofadr[j]], joint.damping);
      EXPECT_EQ(m()->dof_armature[m()->jnt_dofadr[j]], 0.01);
      EXPECT_EQ(sim_arm.limits().q_min(i), joint.lower);
      EXPECT_EQ(sim_arm.limits().tau_max(i), joint.effort);
      EXPECT_EQ(sim_arm.limits().qd_max(i), joint.velocity);
    }
  }
  EXPECT_EQ(m()->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m()->opt.timestep, 0.001);
}

TEST_F(Workcell, PublishedJointSpaceInertiaAtZero) {
  sim::Data data(*model_);
  sim::Forward(m(), data.get());
  core::ArmState state;
  state.Resize(7);
  // BAXTER.md, 3 decimals, armature 0.01 included; the master arm (the remote one carries the tool)
  const sim::Arm master(m(), "master_", "master_ee");
  master.Read(m(), data.get(), &state);
  Vector7d published;
  published << 3.925, 3.102, 0.074, 0.638, 0.019, 0.037, 0.011;
  EXPECT_TRUE(testing::CompareMatrices(state.M.diagonal(), published, 5e-4));
  // gravity at the stretched pose: s1 52.9 N·m (more than the faithful 50), e1 15.6 N·m
  EXPECT_NEAR(std::abs(state.bias(1)), 52.9, 0.05);
  EXPECT_NEAR(std::abs(state.bias(3)), 15.6, 0.05);
}

TEST_F(Workcell, HandMatchesTheDhTableOverRandomConfigurations) {
  sim::Data data(*model_);
  mjData* d = data.get();
  const std::vector<robot::DhRow> table = robot::BaxterDhTable();
  double worst = 0.0;
  for (const auto& [prefix, sign] : {std::pair<std::string, double>{"master_", 1.0},
                                     std::pair<std::string, double>{"remote_", -1.0}}) {
    SCOPED_TRACE(prefix);
    // DH base = upper_shoulder at q = 0 in the torso (world) frame, from BAXTER.md's figures
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translate(Eigen::Vector3d(0.024645, sign * 0.219645, 0.118588));
    X_WB.rotate(Eigen::AngleAxisd(sign * 0.7854, Eigen::Vector3d::UnitZ()));
    X_WB.translate(Eigen::Vector3d(0.055695, 0.0, 0.011038));
    const sim::Arm arm(m(), prefix, prefix + "ee");
    const int site = arm.site_id();
    // q = 0: BAXTER.md's hand position, and the constant DH-to-hand rotation offset
    data.Reset(*model_);
    arm.SetPositions(m(), d, Vector7d::Zero());
    sim::Forward(m(), d);
    const core::Pose X_WE0 = sim::SitePose(d, site);
    EXPECT_TRUE(testing::CompareMatrices(X_WE0.p, Eigen::Vector3d(0.7975, sign * 0.9925, 0.3210),
                                         kFourDecimals));
    const Eigen::Matrix3d R_offset =
        (X_WB * robot::DhForwardKinematics(table, Vector7d::Zero())).linear().transpose() *
        core::QuatToRotation(X_WE0.q);
    std::mt19937 rng(42);
    for (int trial = 0; trial < 100; ++trial) {
      Vector7d q;
      for (int i = 0; i < 7; ++i) {
        std::uniform_real_distribution<double> in_range(arm.limits().q_min(i),
                                                        arm.limits().q_max(i));
        q(i) = in_range(rng);
      }
      arm.SetPositions(m(), d, q);
      sim::Forward(m(), d);
      const core::Pose X_WE = sim::SitePose(d, site);
      const Eigen::Isometry3d X_dh = X_WB * robot::DhForwardKinematics(table, q);
      const double error = (X_WE.p - X_dh.translation()).norm();
      worst = std::max(worst, error);
      EXPECT_LT(error, kFkTolerance);
      EXPECT_TRUE(testing::CompareMatrices(core::QuatToRotation(X_WE.q), X_dh.linear() * R_offset,
                                           kFkTolerance));
    }
  }
  RecordProperty("worst_fk_error_m", std::to_string(worst));
  std::printf("worst |p_mujoco - p_dh| over 200 configurations: %.3g m\n", worst);
}

TEST_F(Workcell, StartsWithoutContactsAtZeroAndAtTheStartPose) {
  sim::Data data(*model_);
  sim::Forward(m(), data.get());
  EXPECT_EQ(RobotContacts(m(), data.get()), 0);
  for (const bool remote : {false, true}) {
    sim::Arm(m(), remote ? "remote_" : "master_", remote ? "remote_ee" : "master_ee")
        .SetPositions(m(), data.get(), StartPose(remote));
  }
  sim::Forward(m(), data.get());
  EXPECT_EQ(RobotContacts(m(), data.get()), 0);
}

TEST_F(Workcell, GravityCompensationHoldsTheStartPoseWithinLimits) {
  sim::Data data(*model_);
  mjData* d = data.get();
  std::vector<sim::Arm> arms = {sim::Arm(m(), "master_", "master_ee"),
                                sim::Arm(m(), "remote_", "remote_tool_tip")};
  std::vector<core::ArmState> states(2);
  std::vector<Eigen::Vector3d> start(2);
  for (int a = 0; a < 2; ++a) {
    states[a].Resize(7);
    arms[a].SetPositions(m(), d, StartPose(a == 1));
  }
  sim::Forward(m(), d);
  for (int a = 0; a < 2; ++a) {
    arms[a].Read(m(), d, &states[a]);
    start[a] = states[a].X_WE.p;
    // no torque exceeds its limit in that pose
    const Eigen::VectorXd ratio = states[a].bias.cwiseAbs().cwiseQuotient(arms[a].limits().tau_max);
    EXPECT_LT(ratio.maxCoeff(), 1.0) << "gravity torques " << states[a].bias.transpose();
  }
  const int steps = static_cast<int>(std::lround(2.0 / m()->opt.timestep));
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    // τ = qfrc_bias of the current state, then one step
    for (int a = 0; a < 2; ++a) {
      arms[a].Read(m(), d, &states[a]);
      arms[a].WriteTorques(d, states[a].bias);
      worst = std::max(worst, (states[a].X_WE.p - start[a]).norm());
    }
    sim::Step(m(), d, 1);
    sim::Forward(m(), d);
  }
  for (int a = 0; a < 2; ++a) {
    arms[a].Read(m(), d, &states[a]);
    worst = std::max(worst, (states[a].X_WE.p - start[a]).norm());
  }
  EXPECT_NEAR(d->time, 2.0, 1e-9);
  EXPECT_LT(worst, kHoldTolerance);
  std::printf("gravity compensation: worst drift over 2 s %.3g m\n", worst);
}

/// Damped least-squares IK of a site's position and z axis over one arm's joints, clamped to the
/// joint limits. Returns the final position error; `axis_error` gets the z-axis angle (rad).
double SolveIk(const mjModel* m, mjData* d, const sim::Arm& arm, const Eigen::Vector3d& p_des,
               const Eigen::Vector3d& z_des, Vector7d* q, double* axis_error) {
  constexpr double kAxisWeight = 0.3;  // m per rad: makes the two error parts comparable
  constexpr double kDamping = 1e-4;
  constexpr int kIterations = 400;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> Jp(3, m->nv), Jr(3, m->nv);
  double position_error = 1e9;
  for (int it = 0; it <= kIterations; ++it) {
    arm.SetPositions(m, d, *q);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const core::Pose X = sim::SitePose(d, arm.site_id());
    const Eigen::Vector3d z = core::QuatToRotation(X.q).col(2);
    Eigen::Matrix<double, 6, 1> e;
    e << p_des - X.p, kAxisWeight * z.cross(z_des);
    position_error = e.head<3>().norm();
    *axis_error = std::acos(std::clamp(z.dot(z_des), -1.0, 1.0));
    if (it == kIterations || (position_error < 1e-6 && *axis_error < 1e-5)) break;
    mj_jacSite(m, d, Jp.data(), Jr.data(), arm.site_id());
    Eigen::Matrix<double, 6, 7> J;
    for (int i = 0; i < 7; ++i) {
      J.block<3, 1>(0, i) = Jp.col(arm.dof_ids()[i]);
      J.block<3, 1>(3, i) = kAxisWeight * Jr.col(arm.dof_ids()[i]);
    }
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + kDamping * Eigen::Matrix<double, 6, 6>::Identity();
    *q += 0.5 * J.transpose() * A.ldlt().solve(e);
    *q = q->cwiseMax(arm.limits().q_min).cwiseMin(arm.limits().q_max);
  }
  return position_error;
}

TEST_F(Workcell, RemoteToolReachesTheValveHandleAllRoundAndTheTarget) {
  sim::Data data(*model_);
  mjData* d = data.get();
  const sim::Arm remote(m(), "remote_", "remote_tool_tip");
  const int handle = sim::ObjectId(m(), mjOBJ_SITE, "valve_handle");
  const int frame = sim::ObjectId(m(), mjOBJ_SITE, "valve_frame");
  const int target = sim::ObjectId(m(), mjOBJ_SITE, "target_site");
  const int hinge = m()->jnt_qposadr[sim::ObjectId(m(), mjOBJ_JOINT, "valve_hinge")];
  std::mt19937 rng(3);
  std::normal_distribution<double> perturb(0.0, 0.6);
  for (int k = -1; k < 8; ++k) {
    // goal: the target (tool along its z) or the handle at angle kπ/4 (tool along the valve axis)
    data.Reset(*model_);
    if (k >= 0) d->qpos[hinge] = k * std::numbers::pi / 4.0;
    mj_kinematics(m(), d);
    const int goal_site = k < 0 ? target : handle;
    const Eigen::Vector3d p_goal = sim::SitePose(d, goal_site).p;
    const Eigen::Vector3d z_goal =
        core::QuatToRotation(sim::SitePose(d, k < 0 ? target : frame).q).col(2);
    SCOPED_TRACE(k < 0 ? std::string("target") : "valve angle " + std::to_string(k) + "π/4");
    double best = 1e9, best_axis = 1e9;
    int contacts = -1;
    for (int attempt = 0; attempt < 20 && !(best < kReachTolerance); ++attempt) {
      Vector7d q = StartPose(true);
      if (attempt > 0) {
        for (int i = 0; i < 7; ++i) q(i) += perturb(rng);
      }
      double axis = 0.0;
      const double error = SolveIk(m(), d, remote, p_goal, z_goal, &q, &axis);
      if (error < best) {
        best = error;
        best_axis = axis;
        sim::Forward(m(), d);
        contacts = RobotContacts(m(), d);
      }
    }
    EXPECT_LT(best, kReachTolerance);
    EXPECT_LT(best_axis, kAxisTolerance);
    EXPECT_EQ(contacts, 0);
  }
}

TEST_F(Workcell, ValveAngleOptionTurnsTheHandleAndStartsTheHingeThere) {
  for (const double angle : {0.0, std::numbers::pi / 2.0, std::numbers::pi}) {
    SCOPED_TRACE(angle);
    robot::ComposeOptions options = *options_;
    options.workcell.valve_angle = angle;
    const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(options), "angle.xml");
    sim::Data data(model);
    sim::Forward(model.get(), data.get());
    const int hinge =
        model.get()->jnt_qposadr[sim::ObjectId(model.get(), mjOBJ_JOINT, "valve_hinge")];
    EXPECT_EQ(data.get()->qpos[hinge], angle);
    // handle on a circle of 0.175 m about the axis (0.59, ·, 0.26): open (0) at +x, π/2 below, π at
    // −x
    const Eigen::Vector3d p = sim::SitePose(model.get(), data.get(), "valve_handle").p;
    const Eigen::Vector3d expected(0.59 + 0.175 * std::cos(angle), -1.085,
                                   0.26 - 0.175 * std::sin(angle));
    EXPECT_TRUE(testing::CompareMatrices(p, expected, 1e-12));
  }
}

}  // namespace
}  // namespace teleassist
