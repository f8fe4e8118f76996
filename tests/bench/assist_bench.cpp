// The assistance engine's Step per mode (with the remote controller's Step, as a trial calls them
// every control tick) on the committed valve model, the operator moving along the model's states;
// and the cost of one autonomous re-plan (planner + output-marginal reference). Compare figures
// of one run only; callgrind gives instruction counts that repeat.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "teleassist/assist/engine.hpp"
#include "teleassist/assist/remote_controller.hpp"
#include "teleassist/core/config.hpp"

namespace teleassist::assist {
namespace {

struct Bench {
  teleop::TaskObjects objects;
  core::ArmState arm;
  delay::Received<teleop::UplinkPacket> rx;
  std::unique_ptr<Engine> engine;
  EngineOutput out;
  RemoteController controller;
  RemoteControllerOutput cout;
  std::vector<core::Pose> path;  // the operator's poses: the states' input means, interpolated
  long k = 0;
  core::Status status = core::Status::kOk;

  Bench(const std::string& mode, double replan_period_s) {
    AssistOptions o = AssistOptions::Defaults();
    o.mode = mode;
    const std::filesystem::path models = std::filesystem::path(TELEASSIST_SOURCE_DIR) / "models";
    o.models = {{teleop::TaskKind::kValve, models / "tp_hsmm/valve.json",
                 models / "tp_hsmm/valve_phase.json"}};
    const core::ConfigNode ac = core::ConfigNode::Parse(
        "replan_period_s: " + std::to_string(replan_period_s) + "\n", "bench.yaml");
    o.policies[static_cast<std::size_t>(FindPolicy("ac"))] =
        Policies()[static_cast<std::size_t>(FindPolicy("ac"))].parse(&ac);
    // the valve of the default trial at 90°
    objects.valve_angle = 1.5707963267948966;
    objects.X_valve.p = Eigen::Vector3d(0.59, -1.085, 0.26);
    objects.X_valve.q = core::Quat4(0.7071067811865476, 0.7071067811865476, 0, 0);
    objects.X_handle.p = Eigen::Vector3d(0.59, -1.025, 0.085);
    objects.X_handle.q = core::Quat4(0.5, 0.5, 0.5, -0.5);
    arm.Resize(7);
    EngineSetup setup;
    engine = std::make_unique<Engine>(o, setup, "bench.yaml");
    out = engine->MakeOutput();
    controller.Reset(ControllerOptionsFor(o, *engine, 1e-3, 1.0));
    const hsmm::AdaptedModel& a = *engine->task(0).adapted;
    for (int i = 0; i + 1 < a.num_states(); ++i) {
      const core::Pose A = core::Pose::FromVector(a.mean(i).head<7>());
      const core::Pose B = core::Pose::FromVector(a.mean(i + 1).head<7>());
      for (int s = 0; s < 1000; ++s) {
        core::Pose X = A;
        X.p = A.p + (B.p - A.p) * (s / 1000.0);
        path.push_back(X);
      }
    }
    arm.X_WE = path.front();
  }

  // the valve turning by `rate` (rad/s) about its axis: the moving handle frame re-adapts once per
  // model step
  void Turn(double rate) {
    const double delta = -rate * 1e-3;
    objects.X_handle = teleop::RotateAboutValveAxis(objects.X_valve, objects.X_handle, delta);
    objects.valve_angle += delta;
  }

  void Tick() {
    const double t = static_cast<double>(k) * 1e-3;
    const core::Pose& X = path[static_cast<std::size_t>(k) % path.size()];
    rx.has_packet = rx.fresh = true;
    rx.packet.X_cmd = X;
    rx.age_s = 0.5;
    arm.X_WE = X;
    arm.time = t;
    EngineInput in;
    in.time = t;
    in.uplink = &rx;
    in.arm = &arm;
    in.objects = &objects;
    engine->Step(in, &out);
    status = controller.Step(out, arm, &cout);
    ++k;
  }
};

void BM_EngineStep(benchmark::State& state, const char* mode) {
  Bench b(mode, 0.5);
  for (int i = 0; i < 100; ++i) b.Tick();
  long fallbacks = 0, planned = 0, tracked = 0;
  int last_status = 0;
  for (auto _ : state) {
    b.Tick();
    fallbacks += b.out.fallback ? 1 : 0;
    planned += b.out.reference.kind == ReferenceKind::kPlan ? 1 : 0;
    tracked += b.status == core::Status::kOk ? 1 : 0;
    last_status = static_cast<int>(b.status);
  }
  // what the ticks did (a benchmark of fallback ticks would measure direct control)
  state.counters["fallback"] =
      benchmark::Counter(static_cast<double>(fallbacks), benchmark::Counter::kAvgIterations);
  state.counters["plan"] =
      benchmark::Counter(static_cast<double>(planned), benchmark::Counter::kAvgIterations);
  state.counters["status"] = last_status;
  state.counters["tracked"] =
      benchmark::Counter(static_cast<double>(tracked), benchmark::Counter::kAvgIterations);
}
BENCHMARK_CAPTURE(BM_EngineStep, dc, "dc");
BENCHMARK_CAPTURE(BM_EngineStep, sc, "sc");
BENCHMARK_CAPTURE(BM_EngineStep, ac, "ac");
BENCHMARK_CAPTURE(BM_EngineStep, vfc, "vfc");
BENCHMARK_CAPTURE(BM_EngineStep, blend, "blend");

// the same with the valve turning at 20°/s (the handle frame moves every tick; the engine
// re-adapts it once per model step Δt = 0.1 s): the difference to BM_EngineStep is the per-tick
// cost of a moving frame
void BM_EngineStepValveTurning(benchmark::State& state, const char* mode) {
  Bench b(mode, 0.5);
  for (int i = 0; i < 100; ++i) b.Tick();
  const std::uint64_t before = b.engine->task(0).adapted->generation();
  long ticks = 0;
  for (auto _ : state) {
    b.Turn(20.0 * 3.14159265358979323846 / 180.0);
    b.Tick();
    ++ticks;
  }
  state.counters["adaptations_per_tick"] =
      static_cast<double>(b.engine->task(0).adapted->generation() - before) /
      static_cast<double>(std::max(1L, ticks));
}
BENCHMARK_CAPTURE(BM_EngineStepValveTurning, sc, "sc");
BENCHMARK_CAPTURE(BM_EngineStepValveTurning, ac, "ac");
BENCHMARK_CAPTURE(BM_EngineStepValveTurning, vfc, "vfc");

// autonomous control re-planning at every tick: the difference to BM_EngineStep/ac is the cost of
// one re-plan (horizon 150 model steps, K = 14) plus the LQT re-solve its new plan triggers
void BM_EngineStepReplanEveryTick(benchmark::State& state) {
  Bench b("ac", 1e-6);
  for (int i = 0; i < 100; ++i) b.Tick();
  for (auto _ : state) b.Tick();
}
BENCHMARK(BM_EngineStepReplanEveryTick);

}  // namespace
}  // namespace teleassist::assist

BENCHMARK_MAIN();
