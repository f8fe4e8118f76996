// The real recordings in the loop where they were recorded (issue 19, item 7): the valve angle of
// a recorded frame, the arm posture the recordings imply, and each of the eight real
// demonstrations, replayed through the master arm at the real placement, opening the valve in
// direct control (configs/replay_real_demo.yaml).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../../src/experiments/start_pose.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/experiments/valve_placement.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path Demo(int k) {
  return testing::ValveDataDir() / ("demo_" + std::to_string(k) + ".csv");
}

// the committed replay config: the real placement, the derived gripper, the path's posture
TrialOptions ReplayConfig() {
  TrialOptions o =
      LoadTrialConfig(testing::SourceDir() / "configs/replay_real_demo.yaml", testing::SourceDir());
  o.quiet = true;
  return o;
}

// demonstration k in its own configuration: frame 1's valve angle
TrialOptions ReplayOf(int k) {
  TrialOptions o = ReplayConfig();
  o.recorded.file = Demo(k);
  const operators::RecordingFrames f =
      operators::ReadRecordingFrames(testing::ValveDataDir() / "frames.csv", k);
  o.valve_angle_rad = ValveAngleToward(o.compose, f.handle.p);
  o.compose.workcell.valve_angle = o.valve_angle_rad;
  o.name = "replay_demo_" + std::to_string(k);
  return o;
}

TEST(ValveAngleToward, InvertsTheComposedHandleWhereverThePointIsOnItsHalfPlane) {
  const TrialOptions base = ReplayConfig();
  for (const double angle : {0.0, 0.5, std::numbers::pi / 2, 2.8, -0.6}) {
    SCOPED_TRACE(angle);
    robot::ComposeOptions c = base.compose;
    c.workcell.valve_angle = angle;
    const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(c), "angle.xml");
    sim::Data data(model);
    mj_kinematics(model.get(), data.get());
    const core::Pose handle = sim::SitePose(model.get(), data.get(), "valve_handle");
    const core::Pose axis = sim::BodyPose(model.get(), data.get(), "valve_base");
    EXPECT_NEAR(ValveAngleToward(base.compose, handle.p), angle, 1e-9);
    // farther out on the same spoke and moved along the axis: the same angle
    const Eigen::Vector3d along = core::QuatToRotation(axis.q).col(2);
    const Eigen::Vector3d out = axis.p + 1.3 * (handle.p - axis.p) + 0.05 * along;
    EXPECT_NEAR(ValveAngleToward(base.compose, out), angle, 1e-9);
  }
  EXPECT_THROW(ValveAngleToward(base.compose, Eigen::Vector3d(0.59, -1.0, 0.26)),
               core::FileFormatError);
}

TEST(JointPathAt, InterpolatesBetweenSamplesAndHoldsOutside) {
  internal::JointPath path;
  path.t = {1.0, 2.0, 4.0};
  path.q = {Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(3.0, -1.0)};
  Eigen::VectorXd q(2);
  internal::JointPathAt(path, 0.0, &q);
  EXPECT_TRUE(q.isApprox(Eigen::Vector2d(0.0, 1.0)));
  internal::JointPathAt(path, 1.25, &q);
  EXPECT_TRUE(q.isApprox(Eigen::Vector2d(0.25, 1.0)));
  internal::JointPathAt(path, 3.0, &q);
  EXPECT_TRUE(q.isApprox(Eigen::Vector2d(2.0, 0.0)));
  internal::JointPathAt(path, 9.0, &q);
  EXPECT_TRUE(q.isApprox(Eigen::Vector2d(3.0, -1.0)));
}

// What the recordings say about the real arm's posture: every recorded path is reachable within
// the joint limits only on branches with the wrist flipped from the configured start posture
// (BAXTER.md's, w1 = +1.2 rad); continued from that start, the wrist twist w2 or another joint
// runs into its limit on seven of the eight recordings (demonstration 6 starts in a hand
// orientation whose nearest solution is on the flipped branch already).
// The reach checker keeps one IK workspace for all its calls (start_pose.hpp): each answer must
// be the bits of a fresh ReachResidual(), whatever the checker solved before (reachable poses of
// the recordings, one out of reach, repeats).
TEST(ReachChecker, AnswersAsAFreshReachResidualAfterAnyCalls) {
  const TrialOptions o = ReplayConfig();
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(o.compose), "p.xml");
  const sim::Arm remote(model.get(), "remote_", o.remote_site());
  const operators::Recording rec = operators::ReadRecording(Demo(1));
  core::Pose far = rec.pose.front();
  far.p.x() += 2.0;  // 2 m further: out of reach
  const std::vector<core::Pose> poses = {rec.pose.front(), far, rec.pose[rec.pose.size() / 2],
                                         rec.pose.front(), far};
  internal::ReachChecker checker(model, remote);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double fresh = internal::ReachResidual(model, remote, poses[i], o.remote_q0);
    EXPECT_EQ(checker.Distance(poses[i], o.remote_q0), fresh) << "pose " << i;
  }
  EXPECT_LE(checker.Distance(rec.pose.front(), o.remote_q0), 1e-3);
  EXPECT_GT(checker.Distance(far, o.remote_q0), 0.5);
}

TEST(RecordedPosture, TheRecordingsStayWithinTheLimitsOnlyWithTheWristFlipped) {
  const TrialOptions o = ReplayConfig();
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(o.compose), "p.xml");
  const sim::Arm remote(model.get(), "remote_", o.remote_site());
  int at_limit = 0;
  for (int k = 1; k <= 8; ++k) {
    SCOPED_TRACE("demo " + std::to_string(k));
    const operators::Recording rec = operators::ReadRecording(Demo(k));
    const internal::JointPath chosen =
        internal::SolveJointPath(model, remote, rec.t, rec.pose, o.remote_q0);
    const internal::JointPath configured =
        internal::SolveJointPath(model, remote, rec.t, rec.pose, o.remote_q0, false);
    std::printf(
        "demo %d: chosen branch (of %d): w1 %.2f rad at the start, smallest joint-limit margin "
        "%.3f rad (joint %d); from the configured start: margin %.3f rad (joint %d), IK residual "
        "%.2g m\n",
        k, chosen.branches, chosen.q.front()(5), chosen.min_margin_rad, chosen.margin_joint + 1,
        configured.min_margin_rad, configured.margin_joint + 1, configured.worst_position_m);
    EXPECT_LE(chosen.worst_position_m, 1e-3);
    EXPECT_LE(chosen.worst_angle_rad, kDeg);
    EXPECT_GT(chosen.min_margin_rad, 0.1);
    EXPECT_LT(chosen.q.front()(5), 0.0);  // w1: the wrist flipped
    EXPECT_GT(o.remote_q0(5), 0.0);
    if (configured.min_margin_rad < 0.01) {
      ++at_limit;  // at a limit somewhere along the path
    } else {
      EXPECT_LT((configured.q.front() - chosen.q.front()).norm(), 0.3);  // the same branch
    }
  }
  EXPECT_EQ(at_limit, 7);
}

// Each real demonstration, replayed by the recorded operator through the master arm (0.2 s
// delay, jitter, 5 % loss) with the valve at the real placement and at its own initial angle,
// opens the valve in direct control: one grasp, where the hand rests at the handle, one release.
class RealRecordingOpensTheValve : public ::testing::TestWithParam<int> {};

TEST_P(RealRecordingOpensTheValve, InDirectControlAtTheRealPlacement) {
  const int k = GetParam();
  const TrialOptions o = ReplayOf(k);
  const TrialResult r = RunTrial(o, testing::MakeTempDir("real_replay_" + std::to_string(k)));
  std::printf(
      "demo %d at %.1f deg: success %d at %.2f s, final angle %.1f deg, %d grasp(s), "
      "%ld saturated steps, peak torque %.0f %%\n",
      k, o.valve_angle_rad / kDeg, r.success, r.completion_time_s, r.final_valve_angle_rad / kDeg,
      r.grasps, r.saturated_steps, 100 * r.max_torque_fraction);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.grasps, 1);
  EXPECT_LE(r.final_valve_angle_rad, o.success.angle_tolerance_rad);
  EXPECT_EQ(r.saturated_steps, 0);
  EXPECT_EQ(r.mujoco_warnings, 0);
}

INSTANTIATE_TEST_SUITE_P(EightRecordings, RealRecordingOpensTheValve, ::testing::Range(1, 9));

// The same replay with the configured start posture (posture: config) does not open it: the
// test above fails without the posture the path implies.
TEST(RealRecordingOpensTheValve, NotWithTheConfiguredPosture) {
  TrialOptions o = ReplayOf(3);
  o.recorded.posture_from_path = false;
  const TrialResult r = RunTrial(o, testing::MakeTempDir("real_replay_configured"));
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.final_valve_angle_rad, 15 * kDeg);
}

// ---------------------------------------------------------------------------------------------
// The measurements behind docs/ARCHITECTURE.md's "Valve placement" table (run with
// --gtest_also_run_disabled_tests --gtest_filter='*PlacementDiagnostics*'): each recording
// replayed with the configured start posture and with the path's, and what the remote arm had
// while it held the handle.

struct HeldStats {
  double seconds = 0.0, min_margin = 1e9, min_e1 = 1e9, min_sigma = 1e9, damped_s = 0.0;
  double max_error = 0.0, max_hinge = 0.0;
  int margin_joint = -1;
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(7);
};

// from trajectory.csv's rows while grasped: joint-limit margin, elbow e1, the smallest eigenvalue
// of J M⁻¹ Jᵀ (the tracker damps Λ below 0.01), the tracking error of the received command, the
// hinge torque 0.5|ω| + 0.3 (scenes/workcell.xml) and |τ|/τ_max per joint
HeldStats Held(const std::filesystem::path& dir, const TrialOptions& o) {
  const sim::Model model = sim::Model::FromString(core::ReadFile(dir / "scene.xml"), "scene.xml");
  sim::Data data(model);
  const sim::Arm arm(model.get(), "remote_", o.remote_site());
  core::ArmState s;
  s.Resize(7);
  const core::CsvTable t = core::ReadCsv(dir / "trajectory.csv");
  const int ig = t.ColumnIndex("grasped"), iq = t.ColumnIndex("remote_s0_q");
  const int itau = t.ColumnIndex("remote_s0_tau"), ir = t.ColumnIndex("recv_x");
  const int ie = t.ColumnIndex("ee_x"), ia = t.ColumnIndex("valve_angle");
  HeldStats h;
  for (Eigen::Index r = 1; r < t.values.rows(); ++r) {
    if (t.values(r, ig) < 0.5) continue;
    const double dt = t.values(r, 0) - t.values(r - 1, 0);
    h.seconds += dt;
    const Eigen::VectorXd q = t.values.row(r).segment(iq, 7).transpose();
    arm.SetPositions(model.get(), data.get(), q);
    sim::Forward(model.get(), data.get());
    arm.Read(model.get(), data.get(), &s);
    const Eigen::MatrixXd L = s.J * s.M.ldlt().solve(s.J.transpose());
    const double sigma = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L).eigenvalues()(0);
    h.min_sigma = std::min(h.min_sigma, sigma);
    if (sigma < o.remote_tracker.sigma_min) h.damped_s += dt;
    for (int i = 0; i < 7; ++i) {
      const double m = std::min(q(i) - arm.limits().q_min(i), arm.limits().q_max(i) - q(i));
      if (m < h.min_margin) h.margin_joint = i + 1;
      h.min_margin = std::min(h.min_margin, m);
      h.peak(i) = std::max(h.peak(i), std::abs(t.values(r, itau + i)) / arm.limits().tau_max(i));
    }
    h.min_e1 = std::min(h.min_e1, q(3));
    h.max_error = std::max(
        h.max_error, (t.values.row(r).segment(ir, 3) - t.values.row(r).segment(ie, 3)).norm());
    const double w = (t.values(r, ia) - t.values(r - 1, ia)) / dt;
    h.max_hinge = std::max(h.max_hinge, 0.5 * std::abs(w) + 0.3);
  }
  return h;
}

TEST(RealRecordingOpensTheValve, DISABLED_PlacementDiagnostics) {
  std::printf(
      "| demo | posture | opened | final angle | held | smallest joint margin | min e1 | "
      "min σ(JM⁻¹Jᵀ) | σ < 0.01 | saturated steps | peak τ/τ_max (s0 s1 e0 e1 w0 w1 w2) "
      "| max tracking error | max hinge torque |\n");
  for (int k = 1; k <= 8; ++k) {
    for (const bool path : {false, true}) {
      TrialOptions o = ReplayOf(k);
      o.recorded.posture_from_path = path;
      const std::filesystem::path dir = testing::MakeTempDir("placement_diagnostics");
      const TrialResult r = RunTrial(o, dir);
      const HeldStats h = Held(dir, o);
      std::printf(
          "| %d | %s | %s | %.0f° | %.1f s | %.2f rad (joint %d) | %.2f | %.4f | %.1f s | "
          "%ld | %.2f %.2f %.2f %.2f %.2f %.2f %.2f | %.0f mm | %.2f N·m |\n",
          k, path ? "path" : "config", r.success ? "yes" : "no", r.final_valve_angle_rad / kDeg,
          h.seconds, h.min_margin, h.margin_joint, h.min_e1, h.min_sigma, h.damped_s,
          r.saturated_steps, h.peak(0), h.peak(1), h.peak(2), h.peak(3), h.peak(4), h.peak(5),
          h.peak(6), 1000 * h.max_error, h.max_hinge);
    }
  }
}

// The hinge's damping and friction scaled (the stage's 0.5 N·m·s/rad and 0.3 N·m): how much
// valve the arm turns at the real placement with the path's posture; and the scripted operator
// (the trials' operator, configured posture) at the paper's eight angles at both placements.
TEST(RealRecordingOpensTheValve, DISABLED_HingeLoadAndScriptedOperatorDiagnostics) {
  const std::string stage = core::ReadFile(testing::SourceDir() / "scenes/workcell.xml");
  const std::string hinge = "damping=\"0.5\"\n               frictionloss=\"0.3\"";
  ASSERT_NE(stage.find(hinge), std::string::npos);
  for (const double scale : {1.0, 2.0, 4.0, 10.0}) {
    const std::filesystem::path dir = testing::MakeTempDir("hinge_load");
    std::string scaled = stage;
    scaled.replace(scaled.find(hinge), hinge.size(),
                   "damping=\"" + core::FormatNumber(0.5 * scale) + "\" frictionloss=\"" +
                       core::FormatNumber(0.3 * scale) + "\"");
    core::WriteFileAtomically(dir / "stage.xml", scaled);
    int opened = 0;
    for (int k = 1; k <= 8; ++k) {
      TrialOptions o = ReplayOf(k);
      o.compose.stage = dir / "stage.xml";
      opened += RunTrial(o, dir / std::to_string(k)).success ? 1 : 0;
    }
    std::printf("hinge damping and friction x%g: %d of 8 recordings open the valve\n", scale,
                opened);
  }
  for (const double y : {-1.145, -1.085}) {
    int opened = 0;
    for (const double angle : {180.0, 157.5, 135.0, 112.5, 90.0, 67.5, 45.0, 22.5}) {
      TrialOptions o = TrialOptions::Defaults(testing::SourceDir());
      o.quiet = true;
      o.compose.workcell.valve_position = Eigen::Vector3d(0.59, y, 0.26);
      o.valve_angle_rad = angle * kDeg;
      o.compose.workcell.valve_angle = o.valve_angle_rad;
      opened += RunTrial(o, testing::MakeTempDir("scripted_placement")).success ? 1 : 0;
    }
    std::printf("scripted operator, direct control, valve axis at y = %g m: %d of 8 angles open\n",
                y, opened);
  }
}

}  // namespace
}  // namespace teleassist::experiments
