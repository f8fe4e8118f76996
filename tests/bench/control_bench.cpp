// Benchmarks of the control module: one LQT solve over 200 steps in the 6-D pose space, one DARE
// solve (12 states, 6 inputs), the closed-form per-tick LQR, and the per-tick cost of the torque
// trackers on a synthetic 7-DoF arm; with the sim module, one physics step of the workcell with
// both arms controlled (as tests/control_sim does it) against a bare mj_step.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "synthetic_arm.hpp"
#include "teleassist/control/dare.hpp"
#include "teleassist/control/double_integrator.hpp"
#include "teleassist/control/double_integrator_lqr.hpp"
#include "teleassist/control/finite_horizon_lqt.hpp"
#include "teleassist/control/impedance_drive.hpp"
#include "teleassist/control/operational_space_tracker.hpp"
#include "teleassist/control/pose_regulator.hpp"
#include "teleassist/control/pose_space.hpp"
#include "teleassist/control/receding_horizon_tracker.hpp"

#if TELEASSIST_CONTROL_BENCH_SIM
#include <memory>

#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#endif

namespace teleassist::control {
namespace {

constexpr int kDim = 6;  // position + rotation vector

void BM_LqtSetReferenceAndSolve200(benchmark::State& state) {
  std::mt19937 rng(1);
  const int T = 200;
  FiniteHorizonLqt lqt(T, kDim, 0.01, 1e-2);
  std::vector<Eigen::VectorXd> mu(T);
  std::vector<Eigen::MatrixXd> Sigma(T);
  for (int t = 0; t < T; ++t) {
    mu[t] = synthetic::RandomMatrix(kDim, 1, rng);
    Sigma[t] = 1e-3 * synthetic::RandomSpd(kDim, rng);
  }
  for (auto _ : state) {
    for (int t = 0; t < T; ++t) lqt.SetReference(t, mu[t], Sigma[t]);
    lqt.Solve();
    benchmark::DoNotOptimize(lqt.gain(0).data());
  }
}
BENCHMARK(BM_LqtSetReferenceAndSolve200)->Unit(benchmark::kMicrosecond);

void BM_LqtSolve200(benchmark::State& state) {
  std::mt19937 rng(2);
  const int T = 200;
  FiniteHorizonLqt lqt(T, kDim, 0.01, 1e-2);
  for (int t = 0; t < T; ++t) {
    lqt.SetReference(t, synthetic::RandomMatrix(kDim, 1, rng),
                     1e-3 * synthetic::RandomSpd(kDim, rng));
  }
  for (auto _ : state) {
    lqt.Solve();
    benchmark::DoNotOptimize(lqt.gain(0).data());
  }
}
BENCHMARK(BM_LqtSolve200)->Unit(benchmark::kMicrosecond);

// The LQT backward pass as it was before the fixed-size kernel (dynamic n×n blocks, a dense
// GᵀK product), kept here as the baseline of the same run: BM_LqtSolve200 / BM_LqtReferenceSolve200
// is the speed-up; the last gain is compared with the production one (counter max_gain_diff).
struct ReferenceLqt {
  explicit ReferenceLqt(const FiniteHorizonLqt& lqt)
      : n(lqt.dim()),
        T(lqt.horizon()),
        K(T, Eigen::MatrixXd::Zero(n, 2 * n)),
        k(T, Eigen::VectorXd::Zero(n)) {
    P.setZero(2 * n, 2 * n);
    P_next.setZero(2 * n, 2 * n);
    PB.setZero(2 * n, n);
    S.setZero(n, n);
    BtPA.setZero(n, 2 * n);
    p.setZero(2 * n);
    p_next.setZero(2 * n);
    k_tmp.setZero(n);
    llt = Eigen::LLT<Eigen::MatrixXd>(n);
  }
  static void Symmetrize(Eigen::MatrixXd& X) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      for (Eigen::Index j = i + 1; j < X.cols(); ++j) {
        const double m = 0.5 * (X(i, j) + X(j, i));
        X(i, j) = m;
        X(j, i) = m;
      }
    }
  }
  void Solve(const FiniteHorizonLqt& lqt) {
    const double h = lqt.dt(), a = 0.5 * h * h, r = lqt.r();
    P.setZero();
    P.topLeftCorner(n, n) = lqt.precision(T - 1);
    p.setZero();
    p.head(n).noalias() = lqt.precision(T - 1) * lqt.mean(T - 1);
    for (int t = T - 2; t >= 0; --t) {
      const Eigen::Ref<const Eigen::MatrixXd> P11 = P.topLeftCorner(n, n);
      const Eigen::Ref<const Eigen::MatrixXd> P12 = P.topRightCorner(n, n);
      const Eigen::Ref<const Eigen::MatrixXd> P21 = P.bottomLeftCorner(n, n);
      const Eigen::Ref<const Eigen::MatrixXd> P22 = P.bottomRightCorner(n, n);
      PB.topRows(n) = a * P11 + h * P12;
      PB.bottomRows(n) = a * P21 + h * P22;
      S = a * PB.topRows(n) + h * PB.bottomRows(n);
      S.diagonal().array() += r;
      Symmetrize(S);
      llt.compute(S);
      BtPA.leftCols(n) = PB.topRows(n).transpose();
      BtPA.rightCols(n) = h * PB.topRows(n).transpose() + PB.bottomRows(n).transpose();
      K[t] = BtPA;
      llt.solveInPlace(K[t]);
      k[t] = a * p.head(n) + h * p.tail(n);
      llt.solveInPlace(k[t]);
      Eigen::Ref<Eigen::MatrixXd> N11 = P_next.topLeftCorner(n, n);
      Eigen::Ref<Eigen::MatrixXd> N12 = P_next.topRightCorner(n, n);
      Eigen::Ref<Eigen::MatrixXd> N21 = P_next.bottomLeftCorner(n, n);
      Eigen::Ref<Eigen::MatrixXd> N22 = P_next.bottomRightCorner(n, n);
      N11 = P11;
      N12 = h * P11 + P12;
      N21 = h * P11 + P21;
      N22 = (h * h) * P11 + h * (P12 + P21) + P22;
      P_next.noalias() -= BtPA.transpose().lazyProduct(K[t]);
      N11 += lqt.precision(t);
      Symmetrize(P_next);
      p_next.head(n) = p.head(n);
      p_next.tail(n) = h * p.head(n) + p.tail(n);
      k_tmp = a * p.head(n) + h * p.tail(n);
      p_next.noalias() -= K[t].transpose() * k_tmp;
      p_next.head(n).noalias() += lqt.precision(t) * lqt.mean(t);
      std::swap(P, P_next);
      std::swap(p, p_next);
    }
  }
  int n, T;
  std::vector<Eigen::MatrixXd> K;
  std::vector<Eigen::VectorXd> k;
  Eigen::MatrixXd P, P_next, PB, S, BtPA;
  Eigen::VectorXd p, p_next, k_tmp;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

void BM_LqtReferenceSolve200(benchmark::State& state) {
  std::mt19937 rng(2);  // the same problem as BM_LqtSolve200
  const int T = 200;
  FiniteHorizonLqt lqt(T, kDim, 0.01, 1e-2);
  for (int t = 0; t < T; ++t) {
    lqt.SetReference(t, synthetic::RandomMatrix(kDim, 1, rng),
                     1e-3 * synthetic::RandomSpd(kDim, rng));
  }
  ReferenceLqt reference(lqt);
  for (auto _ : state) {
    reference.Solve(lqt);
    benchmark::DoNotOptimize(reference.K[0].data());
  }
  lqt.Solve();
  double diff = 0.0;
  for (int t = 0; t < T; ++t) {
    diff = std::max(diff, (lqt.gain(t) - reference.K[t]).norm() / reference.K[t].norm() +
                              (lqt.feedforward(t) - reference.k[t]).norm() /
                                  std::max(1.0, reference.k[t].norm()));
  }
  state.counters["max_rel_diff"] = diff;
}
BENCHMARK(BM_LqtReferenceSolve200)->Unit(benchmark::kMicrosecond);

// The receding-horizon wrapper at 1 kHz (0.3 s window, a 30-step 7-D plan): one tick that only
// applies the stored solution, and one tick that re-centres the chart and re-solves.
void BM_RecedingHorizon(benchmark::State& state) {
  const bool solve = state.range(0) != 0;
  RecedingHorizonOptions options;
  RecedingHorizonTracker tracker(options);
  const int T = 30;
  Eigen::MatrixXd means(T, 7);
  std::vector<Eigen::MatrixXd> covs(T, 1e-6 * Eigen::MatrixXd::Identity(7, 7));
  for (int t = 0; t < T; ++t) means.row(t) << 0.5 + 0.005 * t, 0.1, 0.8, 1.0, 0.0, 0.01 * t, 0.0;
  tracker.SetPlan(0.0, means, covs);
  RecedingHorizonInput in;
  in.X_WE.p = Eigen::Vector3d(0.5, 0.1, 0.8);
  RecedingHorizonOutput out;
  tracker.Step(in, &out);  // the first solve, at tick 0
  long k = 0;
  for (auto _ : state) {
    // without solves: ticks 1..9 after the solve at tick 0; with: a solve on every call
    in.time = 1e-3 * static_cast<double>(solve ? 10 * k : k % 9 + 1);
    ++k;
    benchmark::DoNotOptimize(tracker.Step(in, &out));
    benchmark::DoNotOptimize(out.a_d.data());
  }
  state.counters["solves_per_tick"] =
      benchmark::Counter(static_cast<double>(out.solves) / static_cast<double>(k));
}
BENCHMARK(BM_RecedingHorizon)->Arg(0)->Arg(1);

void BM_DareSolve(benchmark::State& state) {
  std::mt19937 rng(3);
  const double dt = state.range(0) == 0 ? 0.01 : 0.001;
  const DoubleIntegrator sys = MakeDoubleIntegrator(kDim, dt);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * kDim, 2 * kDim);
  Q.topLeftCorner(kDim, kDim) = 1e3 * synthetic::RandomSpd(kDim, rng);
  const Eigen::MatrixXd R = 1e-2 * Eigen::MatrixXd::Identity(kDim, kDim);
  double residual = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    const DareResult result = SolveDare(sys.A, sys.B, Q, R);
    residual = result.residual;
    iterations = result.iterations;
    benchmark::DoNotOptimize(result.K.data());
  }
  state.counters["residual"] = residual;
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_DareSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_DoubleIntegratorLqrUpdate(benchmark::State& state) {
  std::mt19937 rng(4);
  DoubleIntegratorLqr lqr(kDim, 0.001, 1e-2);
  const Eigen::MatrixXd W = 1e3 * synthetic::RandomSpd(kDim, rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(lqr.Update(W));
    benchmark::DoNotOptimize(lqr.gain().data());
  }
}
BENCHMARK(BM_DoubleIntegratorLqrUpdate);

void BM_PoseRegulatorStep(benchmark::State& state) {
  PoseRegulator reg(0.001, 1e-2);
  PoseRegulatorInput in;
  in.Sigma = 1e-3 * Eigen::Matrix<double, 7, 7>::Identity();
  in.X_WE.p = Eigen::Vector3d(0.1, 0.0, 0.0);
  PoseRegulatorOutput out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reg.Step(in, &out));
    benchmark::DoNotOptimize(out.a_d.data());
  }
}
BENCHMARK(BM_PoseRegulatorStep);

void BM_OperationalSpaceTrackerStep(benchmark::State& state) {
  std::mt19937 rng(5);
  const core::ArmState arm = synthetic::RandomArm(rng);
  OperationalSpaceTracker tracker;
  TrackerOutput out;
  tracker.Reset(synthetic::WideLimits(), arm.q, {}, &out);
  TrackerInput in;
  in.arm = &arm;
  in.a_d = synthetic::RandomMatrix(6, 1, rng);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.Step(in, &out));
    benchmark::DoNotOptimize(out.tau.data());
  }
}
BENCHMARK(BM_OperationalSpaceTrackerStep);

void BM_ImpedanceDriveStep(benchmark::State& state) {
  std::mt19937 rng(6);
  const core::ArmState arm = synthetic::RandomArm(rng);
  ImpedanceDrive drive;
  ImpedanceOutput out;
  drive.Reset(synthetic::WideLimits(), {}, &out);
  ImpedanceInput in;
  in.arm = &arm;
  in.X_hand.p = arm.X_WE.p + Eigen::Vector3d(0.05, 0.0, 0.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(drive.Step(in, &out));
    benchmark::DoNotOptimize(out.tau.data());
  }
}
BENCHMARK(BM_ImpedanceDriveStep);

#if TELEASSIST_CONTROL_BENCH_SIM
// The workcell with both arms at their start poses; every benchmark restarts from this state every
// kRestart steps so that the arms stay in the same region of the workspace.
constexpr int kRestart = 2500;

struct Workcell {
  Workcell()
      : model(sim::Model::FromString(
            robot::ComposeWorkcell(robot::ComposeOptions::Defaults(TELEASSIST_SOURCE_DIR)),
            "workcell.xml")),
        data(model),
        start(model),
        remote(model.get(), "remote_", "remote_tool_tip"),
        master(model.get(), "master_", "master_ee") {
    Eigen::VectorXd qr(7), ql(7);
    qr << 0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269;
    ql << -0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269;
    remote.SetPositions(model.get(), start.get(), qr);
    master.SetPositions(model.get(), start.get(), ql);
    sim::Forward(model.get(), start.get());
    // hold the start pose's gravity torques (the bare step's constant control)
    for (int i = 0; i < 7; ++i) {
      start.get()->ctrl[remote.actuator_ids()[i]] = start.get()->qfrc_bias[remote.dof_ids()[i]];
      start.get()->ctrl[master.actuator_ids()[i]] = start.get()->qfrc_bias[master.dof_ids()[i]];
    }
    q_remote0 = qr;
    data.CopyFrom(model, start);
  }
  sim::Model model;
  sim::Data data, start;
  sim::Arm remote, master;
  Eigen::VectorXd q_remote0;
};

void BM_SimBareMjStep(benchmark::State& state) {
  Workcell w;
  const mjModel* m = w.model.get();
  long steps = 0;
  for (auto _ : state) {
    if (++steps % kRestart == 0) w.data.CopyFrom(w.model, w.start);
    mj_step(m, w.data.get());
  }
}
BENCHMARK(BM_SimBareMjStep)->Unit(benchmark::kMicrosecond);

void BM_SimForwardAndStep(benchmark::State& state) {
  // what reading the current state costs: sim::Forward before each guarded sim::Step
  Workcell w;
  const mjModel* m = w.model.get();
  long steps = 0;
  for (auto _ : state) {
    if (++steps % kRestart == 0) w.data.CopyFrom(w.model, w.start);
    sim::Forward(m, w.data.get());
    sim::Step(m, w.data.get(), 1);
  }
}
BENCHMARK(BM_SimForwardAndStep)->Unit(benchmark::kMicrosecond);

void BM_SimSplitStep(benchmark::State& state) {
  // the controllers' pattern: sim::Step1, (read, write torques), sim::Step2 — no extra dynamics
  Workcell w;
  const mjModel* m = w.model.get();
  long steps = 0;
  for (auto _ : state) {
    if (++steps % kRestart == 0) w.data.CopyFrom(w.model, w.start);
    sim::Step1(m, w.data.get());
    sim::Step2(m, w.data.get());
  }
}
BENCHMARK(BM_SimSplitStep)->Unit(benchmark::kMicrosecond);

// Full controlled step as in tests/control_sim: Step1, read both arms, LQT re-plan every 10 steps
// (300 steps at 1 ms), operational-space tracker on the remote arm, impedance drive on the master.
void BM_SimControlledStep(benchmark::State& state) {
  Workcell w;
  const mjModel* m = w.model.get();
  const int horizon = static_cast<int>(state.range(0));
  core::ArmState remote_state, master_state;
  remote_state.Resize(7);
  master_state.Resize(7);
  sim::Forward(m, w.data.get());
  w.remote.Read(m, w.data.get(), &remote_state);
  w.master.Read(m, w.data.get(), &master_state);
  const core::Pose X0 = remote_state.X_WE, H0 = master_state.X_WE;
  const PoseChart chart(X0.q);
  FiniteHorizonLqt lqt(horizon, 6, 1e-3, 1.0);
  const Matrix6d Sigma = 1e-6 * Matrix6d::Identity();
  OperationalSpaceTracker tracker;
  TrackerOutput tracker_out;
  tracker.Reset(w.remote.limits(), w.q_remote0, {}, &tracker_out);
  ImpedanceDrive drive;
  ImpedanceOutput drive_out;
  drive.Reset(w.master.limits(), {}, &drive_out);
  Vector6d mu = Vector6d::Zero();
  Eigen::VectorXd x(12), u(6);
  long steps = 0;
  int plan_tick = 0;
  for (auto _ : state) {
    if (++steps % kRestart == 0) w.data.CopyFrom(w.model, w.start);
    mjData* d = w.data.get();
    sim::Step1(m, d);
    w.remote.Read(m, d, &remote_state);
    w.master.Read(m, d, &master_state);
    const double s = std::min(d->time / 1.5, 1.0);
    const double blend = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    if (steps % 10 == 1) {
      for (int t = 0; t < horizon; ++t) {
        const double st = std::min((d->time + t * 1e-3) / 1.5, 1.0);
        mu.head<3>() =
            X0.p + Eigen::Vector3d(0.12, 0.0, 0.16) * (st * st * st * (10 - 15 * st + 6 * st * st));
        lqt.SetReference(t, mu, Sigma);
      }
      lqt.Solve();
      plan_tick = 0;
    }
    x << chart.ToTangent(remote_state.X_WE),
        chart.TwistToTangent(remote_state.X_WE, remote_state.V_WE);
    lqt.Control(std::min(plan_tick++, horizon - 1), x, u);
    TrackerInput in;
    in.arm = &remote_state;
    in.a_d = u;
    tracker.Step(in, &tracker_out);
    w.remote.WriteTorques(d, tracker_out.tau);
    ImpedanceInput hand;
    hand.arm = &master_state;
    hand.X_hand = H0;
    hand.X_hand.p += Eigen::Vector3d(0.1, 0.0, 0.173) * blend;
    drive.Step(hand, &drive_out);
    w.master.WriteTorques(d, drive_out.tau);
    sim::Step2(m, d);
  }
}
BENCHMARK(BM_SimControlledStep)->Arg(300)->Arg(150)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace teleassist::control

BENCHMARK_MAIN();
