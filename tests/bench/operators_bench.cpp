// Benchmarks of the operators module: the per-tick Step() of the scripted operator (valve task,
// imprecision on, replaying the feedback of a recorded closed-loop trial so every phase is
// exercised) and of the recorded operator (200-sample recording, 1 kHz), against the bare
// minimum-jerk stroke evaluation they are built on.

#include <benchmark/benchmark.h>

#include <vector>

#include "remote_loop.hpp"
#include "teleassist/operators/min_jerk.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::operators {
namespace {

void BM_MinJerkStrokeEvaluate(benchmark::State& state) {
  MinJerkStroke stroke;
  core::Pose to = testloop::StartPose();
  to.p += Eigen::Vector3d(0.1, -0.4, 0.1);
  to.q = core::QuatExp(Eigen::Vector3d(1.2, 0.3, 0.0));
  stroke.Set(testloop::StartPose(), to, 0.0, 5.0);
  core::Pose X;
  teleop::Vector6d V;
  double t = 0.0;
  for (auto _ : state) {
    stroke.Evaluate(t, &X, &V);
    benchmark::DoNotOptimize(X);
    benchmark::DoNotOptimize(V);
    t = t < 5.0 ? t + 1e-3 : 0.0;
  }
}
BENCHMARK(BM_MinJerkStrokeEvaluate);

ScriptedOptions ValveOptions() {
  ScriptedOptions o;
  o.task = teleop::TaskKind::kValve;
  o.perception.valve_angle_rad = 0.5;
  o.imprecision.endpoint_scatter_m = 0.003;
  o.imprecision.tremor_rms_m = 0.001;
  o.imprecision.speed_variation = 0.1;
  return o;
}

// the feedback a whole trial delivers, recorded once (so the benchmark times Step alone)
std::vector<delay::Received<teleop::DownlinkPacket>> RecordFeedback() {
  class Recorder final : public Operator {
   public:
    explicit Recorder(Operator* inner) : inner_(inner) {}
    core::Status Step(const OperatorInput& in, OperatorOutput* out) override {
      feedback.push_back(*in.feedback);
      return inner_->Step(in, out);
    }
    const char* PhaseName(int i) const override { return inner_->PhaseName(i); }
    int NumPhases() const override { return inner_->NumPhases(); }
    std::vector<delay::Received<teleop::DownlinkPacket>> feedback;

   private:
    Operator* inner_;
  };
  ScriptedOperator op;
  op.Reset(ValveOptions(), testloop::StartPose(), 1);
  Recorder recorder(&op);
  testloop::LoopOptions loop;
  loop.delay_s = 0.5;
  testloop::RunLoop(&recorder, loop);
  return recorder.feedback;
}

void BM_ScriptedStepValveTrial(benchmark::State& state) {
  static const std::vector<delay::Received<teleop::DownlinkPacket>> feedback = RecordFeedback();
  ScriptedOperator op;
  op.Reset(ValveOptions(), testloop::StartPose(), 1);
  OperatorOutput out;
  std::size_t k = 0;
  for (auto _ : state) {
    OperatorInput in;
    in.time = 1e-3 * static_cast<double>(k);
    in.feedback = &feedback[k];
    op.Step(in, &out);
    benchmark::DoNotOptimize(out);
    if (++k == feedback.size()) {
      k = 0;
      op.Reset(ValveOptions(), testloop::StartPose(), 1);  // amortised over a whole trial
    }
  }
  state.counters["ticks_per_trial"] = static_cast<double>(feedback.size());
}
BENCHMARK(BM_ScriptedStepValveTrial);

void BM_RecordedStep(benchmark::State& state) {
  Recording rec;
  for (int i = 0; i < 200; ++i) {
    rec.t.push_back(0.1 * (i + 1));
    core::Pose X;
    X.p = Eigen::Vector3d(0.5 + 0.002 * i, -0.7, 0.1);
    X.q = core::QuatExp(Eigen::Vector3d(0.0, 0.005 * i, 0.0));
    rec.pose.push_back(X);
  }
  RecordedOperator op;
  op.Reset(rec, {});
  const delay::Received<teleop::DownlinkPacket> nothing;
  OperatorOutput out;
  double t = 0.0;
  for (auto _ : state) {
    OperatorInput in;
    in.time = t;
    in.feedback = &nothing;
    op.Step(in, &out);
    benchmark::DoNotOptimize(out);
    t = t < 20.0 ? t + 1e-3 : 0.0;
  }
}
BENCHMARK(BM_RecordedStep);

}  // namespace
}  // namespace teleassist::operators

BENCHMARK_MAIN();
