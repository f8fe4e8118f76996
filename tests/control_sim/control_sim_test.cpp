// The control module driving the composed Baxter workcell in MuJoCo (module sim):
// - remote arm: receding-horizon LQT on the 6-D pose chart → desired tool-tip acceleration →
//   OperationalSpaceTracker torques; follows a 20 cm minimum-jerk path in 1.5 s, then holds;
// - master arm: ImpedanceDrive pulls its hand toward an operator hand path.
//
// Control timing (documented figures, docs/PERFORMANCE.md and the report):
// - physics 1 kHz (the scene's timestep 1 ms, Euler), both torque controllers every physics step,
//   from the state read after sim::Step1 (the first half of mj_step) (so the Jacobian, M and bias
//   are for the current state);
// - LQT planned at Δt = 1 ms over a 300-step (0.3 s) horizon, re-planned every 10 ms (100 Hz) from
//   the measured state; the i-th tick after a plan applies u = −K_i x + k_i of that plan.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "sim_fixture.hpp"
#include "teleassist/control/finite_horizon_lqt.hpp"
#include "teleassist/control/impedance_drive.hpp"
#include "teleassist/control/operational_space_tracker.hpp"
#include "teleassist/control/pose_space.hpp"
#include "teleassist/control/receding_horizon_tracker.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "testing.hpp"

namespace teleassist::control {
namespace {

constexpr double kPlanDt = 1e-3;         // LQT sample time (s), = physics step
constexpr int kHorizon = 300;            // LQT horizon (steps): 0.3 s preview
constexpr int kReplanTicks = 10;         // re-plan every 10 physics steps (100 Hz)
constexpr double kSigmaPosition = 1e-3;  // reference std (m): W = 1e6 on position
constexpr double kSigmaRotation = 1e-3;  // reference std (rad)
constexpr double kR = 1.0;               // R = r·I: closed-loop bandwidth (W/r)^¼ ≈ 32 rad/s
constexpr double kMoveTime = 1.5;        // s
constexpr double kHoldTime = 1.0;        // s after the move
// Bounds with margin over the figures measured (Release, gcc 12, MuJoCo 2.2.2, this model):
// exact model: RMS 1.7e-5 m (the LQT's own trade-off ≈ (r/W)·|d⁴p/dt⁴| for σ = 1 mm), max 2.9e-5 m,
// rotation 7.7e-5 rad, final 5e-8 m; unmodelled damping: RMS 2.1e-3 m, final 8.1e-5 m;
// master: lag 7.1e-3 / 1.0e-2 m, final 1.9e-4 m; max |τ|/τ_max 0.48, no saturation.
constexpr double kExactRmsBound = 5e-5;       // 3x
constexpr double kExactRotationBound = 3e-4;  // 4x
constexpr double kExactSettleBound = 1e-6;    // 20x of a round-off-sized figure
constexpr double kDampedRmsBound = 6e-3;      // 3x
constexpr double kDampedSettleBound = 3e-4;   // 3.7x
constexpr double kMasterLagBound = 3e-2;      // 3x
constexpr double kMasterSettleBound = 1e-3;   // 5x; the brief's "millimetre"
// receding-horizon tracker on a stepwise 0.1 s plan (each step holds the path's pose at the end
// of its interval, so the plan leads the continuous path by up to 0.1 s): max deviation from the
// continuous path 1.07e-2 m, final 5.5e-8 m and 4.1e-7 rad, max |τ|/τ_max 0.52, 250 solves
constexpr double kStepwiseLagBound = 3e-2;             // 2.8x
constexpr double kStepwiseSettleBound = 1e-6;          // 18x of a round-off-sized figure
constexpr double kStepwiseSettleRotationBound = 1e-5;  // 25x

// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ = t/T clamped to [0, 1].
double MinJerk(double t, double T) {
  const double tau = std::clamp(t / T, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}
double MinJerkRate(double t, double T) {
  const double tau = std::clamp(t / T, 0.0, 1.0);
  return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / T;
}

class ControlSimTest : public teleassist::testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    const robot::ComposeOptions options =
        robot::ComposeOptions::Defaults(teleassist::testing::SourceDir());
    model_ = std::make_unique<sim::Model>(
        sim::Model::FromString(robot::ComposeWorkcell(options), "workcell.xml"));
    data_ = std::make_unique<sim::Data>(*model_);
    m_ = model_->get();
    d_ = data_->get();
    remote_ = std::make_unique<sim::Arm>(m_, "remote_", "remote_tool_tip");
    master_ = std::make_unique<sim::Arm>(m_, "master_", "master_ee");
    // start poses used by other simulators of this arm (docs BAXTER.md), left mirrored
    q_remote0_.resize(7);
    q_master0_.resize(7);
    q_remote0_ << 0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269;
    q_master0_ << -0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269;
    remote_->SetPositions(m_, d_, q_remote0_);
    master_->SetPositions(m_, d_, q_master0_);
    sim::Forward(m_, d_);
    remote_state_.Resize(7);
    master_state_.Resize(7);
    remote_->Read(m_, d_, &remote_state_);
    master_->Read(m_, d_, &master_state_);
  }

  struct TrialResult {
    double rms = 0.0;               // remote tool-tip position error over the move (m)
    double max_error = 0.0;         // its maximum (m)
    double max_rotation = 0.0;      // remote orientation error, maximum over the run (rad)
    double final_error = 0.0;       // remote position error at the end of the hold (m)
    double master_max_lag = 0.0;    // |p_hand − p_master|, maximum over the run (m)
    double master_final = 0.0;      // the same at the end of the hold (m)
    double max_torque_ratio = 0.0;  // max over ticks and joints of |τ_i| / tau_max_i, both arms
    long saturated_ticks = 0;       // ticks with a clamped joint, both arms
  };

  // Runs the move and the hold with both arms controlled. `exact_model`: the controllers see the
  // complete state sim::Arm::Read reports by default (bias = qfrc_bias − qfrc_passive); else they
  // see qfrc_bias alone and the passive joint damping is an unmodelled disturbance.
  TrialResult RunTrial(bool exact_model) {
    // remote: 20 cm forward and up, orientation held
    const core::Pose X0 = remote_state_.X_WE;
    const Eigen::Vector3d move(0.12, 0.0, 0.16);
    const PoseChart chart(X0.q);
    FiniteHorizonLqt lqt(kHorizon, 6, kPlanDt, kR);
    Matrix6d Sigma = Matrix6d::Zero();
    Sigma.diagonal() << Eigen::Vector3d::Constant(kSigmaPosition * kSigmaPosition),
        Eigen::Vector3d::Constant(kSigmaRotation * kSigmaRotation);
    OperationalSpaceTracker tracker;
    TrackerOutput tracker_out;
    tracker.Reset(remote_->limits(), q_remote0_, {}, &tracker_out);
    // master: the operator's hand moves 20 cm forward and up, orientation held
    const core::Pose H0 = master_state_.X_WE;
    const Eigen::Vector3d hand_move(0.1, 0.0, std::sqrt(0.04 - 0.01));
    ImpedanceDrive drive;
    ImpedanceOutput drive_out;
    drive.Reset(master_->limits(), {}, &drive_out);

    TrialResult result;
    Vector6d mu = Vector6d::Zero();
    Eigen::VectorXd x(12), u(6);
    double sq_error = 0.0;
    int samples = 0, plan_tick = 0;
    const double dt = m_->opt.timestep;
    const int move_ticks = static_cast<int>(std::lround(kMoveTime / dt));
    const int total_ticks = static_cast<int>(std::lround((kMoveTime + kHoldTime) / dt));
    for (int tick = 0; tick <= total_ticks; ++tick) {
      // first half of the step: J, M and bias forces of the current state
      sim::Step1(m_, d_);
      const sim::Arm::BiasTerms terms =
          exact_model ? sim::Arm::BiasTerms::kComplete : sim::Arm::BiasTerms::kRneOnly;
      remote_->Read(m_, d_, &remote_state_, terms);
      master_->Read(m_, d_, &master_state_, terms);
      const double t = d_->time;
      // metrics on the state just read
      const Eigen::Vector3d p_ref = X0.p + move * MinJerk(t, kMoveTime);
      const core::Pose hand_ref{H0.p + hand_move * MinJerk(t, kMoveTime), H0.q};
      const double e = (remote_state_.X_WE.p - p_ref).norm();
      if (tick <= move_ticks) {
        sq_error += e * e;
        ++samples;
        result.max_error = std::max(result.max_error, e);
      }
      result.max_rotation =
          std::max(result.max_rotation, RotationError(X0.q, remote_state_.X_WE.q).norm());
      result.master_max_lag =
          std::max(result.master_max_lag, (master_state_.X_WE.p - hand_ref.p).norm());
      if (tick == total_ticks) {
        result.final_error = e;
        result.master_final = (master_state_.X_WE.p - hand_ref.p).norm();
        break;
      }
      // remote: re-plan at 100 Hz over the reference sampled at the LQT's period
      if (tick % kReplanTicks == 0) {
        for (int s = 0; s < kHorizon; ++s) {
          mu.head<3>() = X0.p + move * MinJerk(t + s * kPlanDt, kMoveTime);
          lqt.SetReference(s, mu, Sigma);
        }
        lqt.Solve();
        plan_tick = 0;
      }
      x << chart.ToTangent(remote_state_.X_WE),
          chart.TwistToTangent(remote_state_.X_WE, remote_state_.V_WE);
      lqt.Control(plan_tick++, x, u);
      TrackerInput in;
      in.arm = &remote_state_;
      in.a_d = u;  // rotational part: r̈ ≈ α near the chart's base
      EXPECT_TRUE(IsUsable(tracker.Step(in, &tracker_out))) << "t = " << t;
      remote_->WriteTorques(d_, tracker_out.tau);
      // master: the spring–damper pull toward the hand
      ImpedanceInput hand;
      hand.arm = &master_state_;
      hand.X_hand = hand_ref;
      hand.V_hand.head<3>() = hand_move * MinJerkRate(t, kMoveTime);
      EXPECT_TRUE(IsUsable(drive.Step(hand, &drive_out))) << "t = " << t;
      master_->WriteTorques(d_, drive_out.tau);
      for (int i = 0; i < 7; ++i) {
        result.max_torque_ratio = std::max(
            result.max_torque_ratio, std::abs(tracker_out.tau(i)) / remote_->limits().tau_max(i));
        result.max_torque_ratio = std::max(
            result.max_torque_ratio, std::abs(drive_out.tau(i)) / master_->limits().tau_max(i));
      }
      sim::Step2(m_, d_);
    }
    result.rms = std::sqrt(sq_error / samples);
    result.saturated_ticks = tracker_out.saturated_ticks + drive_out.saturated_ticks;
    std::cout << (exact_model ? "exact model" : "unmodelled joint damping") << ": remote RMS "
              << result.rms << " m, max " << result.max_error << " m, final " << result.final_error
              << " m, max rotation " << result.max_rotation << " rad | master max lag "
              << result.master_max_lag << " m, final " << result.master_final
              << " m | max |tau|/tau_max " << result.max_torque_ratio << ", saturated ticks "
              << result.saturated_ticks << "\n";
    return result;
  }

  std::unique_ptr<sim::Model> model_;
  std::unique_ptr<sim::Data> data_;
  const mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::unique_ptr<sim::Arm> remote_, master_;
  Eigen::VectorXd q_remote0_, q_master0_;
  core::ArmState remote_state_, master_state_;
};

TEST_F(ControlSimTest, RemoteTracksMinimumJerkPathWithTheExactModel) {
  const TrialResult r = RunTrial(/*exact_model=*/true);
  EXPECT_LT(r.rms, kExactRmsBound);
  EXPECT_LT(r.max_error, 2.0 * kExactRmsBound);
  EXPECT_LT(r.max_rotation, kExactRotationBound);
  EXPECT_LT(r.final_error, kExactSettleBound);
  EXPECT_LE(r.max_torque_ratio, 1.0);
  EXPECT_EQ(r.saturated_ticks, 0);
  EXPECT_LT(r.master_max_lag, kMasterLagBound);
  EXPECT_LT(r.master_final, kMasterSettleBound);
}

TEST_F(ControlSimTest, UnmodelledJointDampingCostsMillimetres) {
  // the controllers see qfrc_bias only (BiasTerms::kRneOnly, what Read reported before the passive
  // forces were folded in): the URDF's 0.7 N·m·s/rad joint damping, large against the
  // wrist inertias (0.011..0.037 kg·m²), acts as a disturbance the LQT feedback has to reject
  const TrialResult r = RunTrial(/*exact_model=*/false);
  EXPECT_LT(r.rms, kDampedRmsBound);
  EXPECT_LT(r.final_error, kDampedSettleBound);
  EXPECT_LE(r.max_torque_ratio, 1.0);
  EXPECT_EQ(r.saturated_ticks, 0);
  EXPECT_LT(r.master_max_lag, kMasterLagBound);
  EXPECT_LT(r.master_final, kMasterSettleBound);
}

TEST_F(ControlSimTest, RecedingHorizonTrackerFollowsAStepwisePlanToTheGoal) {
  // autonomous control as the engine runs it: a plan on the model grid (0.1 s steps, sample and
  // hold) re-planned at 10 Hz from the current time, as the TP-HSMM would; the wrapper at 1 kHz
  // gives a_d, the operational-space tracker the torques (complete bias from Read)
  const core::Pose X0 = remote_state_.X_WE;
  const Eigen::Vector3d move(0.1, 0.05, 0.12), axis = Eigen::Vector3d(0.2, 1.0, -0.3).normalized();
  constexpr double kAngle = 0.3;  // rad
  const auto reference = [&](double t) {
    const double b = MinJerk(t, kMoveTime);
    Eigen::Matrix<double, 7, 1> v;
    v << X0.p + b * move,
        core::QuatMultiply(core::FromEigen(Eigen::Quaterniond(Eigen::AngleAxisd(b * kAngle, axis))),
                           X0.q);
    return v;
  };
  const core::Pose goal = core::Pose::FromVector(reference(kMoveTime));
  RecedingHorizonOptions options;  // 0.1 s model grid, 1 kHz, 0.3 s window, solve at 100 Hz
  options.control_dt = m_->opt.timestep;
  options.r = kR;
  RecedingHorizonTracker planner(options);
  constexpr int kPlanSteps = 30;  // 3 s of plan: past the move, the goal held
  Eigen::MatrixXd means(kPlanSteps, 7);
  Eigen::Matrix<double, 7, 7> Sigma = Eigen::Matrix<double, 7, 7>::Zero();
  Sigma.diagonal() << Eigen::Vector3d::Constant(kSigmaPosition * kSigmaPosition),
      Eigen::Vector4d::Constant(kSigmaRotation * kSigmaRotation);
  const std::vector<Eigen::MatrixXd> covs(kPlanSteps, Sigma);
  OperationalSpaceTracker tracker;
  TrackerOutput tracker_out;
  tracker.Reset(remote_->limits(), q_remote0_, {}, &tracker_out);
  RecedingHorizonOutput plan_out;
  const double dt = m_->opt.timestep;
  const int ticks_per_plan = static_cast<int>(std::lround(options.model_dt / dt));
  const int total_ticks = static_cast<int>(std::lround((kMoveTime + kHoldTime) / dt));
  double max_torque_ratio = 0.0, max_error = 0.0;
  for (int tick = 0; tick <= total_ticks; ++tick) {
    sim::Step1(m_, d_);
    remote_->Read(m_, d_, &remote_state_);
    const double t = d_->time;
    max_error = std::max(max_error, (remote_state_.X_WE.p - reference(t).head<3>()).norm());
    if (tick == total_ticks) break;
    if (tick % ticks_per_plan == 0) {
      // step s holds the reference at the end of its interval [t + s Δt, t + (s+1) Δt)
      for (int s = 0; s < kPlanSteps; ++s) {
        means.row(s) = reference(t + (s + 1) * options.model_dt).transpose();
      }
      ASSERT_EQ(planner.SetPlan(t, means, covs), core::Status::kOk) << "t = " << t;
    }
    ASSERT_EQ(planner.Step({t, remote_state_.X_WE, remote_state_.V_WE}, &plan_out),
              core::Status::kOk)
        << "t = " << t;
    TrackerInput in;
    in.arm = &remote_state_;
    in.a_d = plan_out.a_d;
    EXPECT_TRUE(IsUsable(tracker.Step(in, &tracker_out))) << "t = " << t;
    remote_->WriteTorques(d_, tracker_out.tau);
    for (int i = 0; i < 7; ++i) {
      max_torque_ratio =
          std::max(max_torque_ratio, std::abs(tracker_out.tau(i)) / remote_->limits().tau_max(i));
    }
    sim::Step2(m_, d_);
  }
  const double final_error = (remote_state_.X_WE.p - goal.p).norm();
  const double final_rotation = RotationError(goal.q, remote_state_.X_WE.q).norm();
  std::cout << "receding horizon: max deviation from the continuous path " << max_error
            << " m, final " << final_error << " m, " << final_rotation << " rad, max |tau|/tau_max "
            << max_torque_ratio << ", solves " << plan_out.solves << "\n";
  EXPECT_LT(max_error, kStepwiseLagBound);
  EXPECT_LT(final_error, kStepwiseSettleBound);
  EXPECT_LT(final_rotation, kStepwiseSettleRotationBound);
  EXPECT_LE(max_torque_ratio, 1.0);
  EXPECT_EQ(tracker_out.saturated_ticks, 0);
}

}  // namespace
}  // namespace teleassist::control
