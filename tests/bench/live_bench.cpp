// The live window (teleassist-live) at 640×480 against a bare render loop of the same scene in the
// same window and run, and the live loop's per-tick work (the trial's control tick plus the
// session's: the qpos history and, with --ghost, the predictor's engine copy) against the batch
// trial's tick and bare mj_step of the same model. Counters: fps, us_per_tick. Compare figures of
// one run only. The window benchmarks skip without DISPLAY (run under xvfb-run).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>

#include "teleassist/experiments/trial.hpp"
#include "teleassist/live/predictor.hpp"
#include "teleassist/live/window.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::live {
namespace {

constexpr double kTrialSeconds = 3.0;

experiments::TrialOptions Options(const char* mode) {
  experiments::TrialOptions o = experiments::LoadTrialConfig(
      std::filesystem::path(TELEASSIST_SOURCE_DIR) / "configs" / "target_sc.yaml",
      TELEASSIST_SOURCE_DIR);
  o.assistance.mode = mode;
  o.time_limit_s = kTrialSeconds;
  o.linger_s = kTrialSeconds;
  o.quiet = true;
  return o;
}

std::filesystem::path OutDir(const char* name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "teleassist_bench" / name;
  std::filesystem::create_directories(dir);
  return dir;
}

// this thread's CPU time (s): the machine is shared, wall time per tick varies with its load
double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool HaveDisplay(benchmark::State& state) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    state.SkipWithError("no DISPLAY: run under xvfb-run");
    return false;
  }
  return true;
}

// one window for the process (GLFW: one per process in teleassist-live too)
struct Scene {
  sim::Model model;
  sim::Data data;
  std::unique_ptr<Window> window;
  Scene()
      : model(sim::Model::FromString(robot::ComposeWorkcell(Options("dc").compose), "bench.xml")),
        data(model) {
    sim::Forward(model.get(), data.get());
    WindowOptions wo;
    wo.title = "live_bench";
    window = std::make_unique<Window>(model.get(), wo);
    window->Draw(data.get(), nullptr, "", "");  // llvmpipe compiles its shaders on the first
    window->Swap();
  }
};
Scene& TheScene() {
  static Scene scene;
  return scene;
}

// bare: mjv_updateScene + mjr_render into the window + swap
void BM_BareWindowRender(benchmark::State& state) {
  if (!HaveDisplay(state)) return;
  Scene& s = TheScene();
  for (auto _ : state) {
    s.window->Draw(s.data.get(), nullptr, "", "");
    s.window->Swap();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(s.window->gl_renderer());
}
BENCHMARK(BM_BareWindowRender)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// the live frame: events, the perceived scene's kinematics, the scene with the markers (hand
// target, command; arg 1: the ghost's box and sphere too) and the status overlay, swap
void BM_LiveFrame(benchmark::State& state) {
  if (!HaveDisplay(state)) return;
  Scene& s = TheScene();
  std::vector<Marker> markers(state.range(0) ? 4 : 2);
  markers[2].type = mjGEOM_BOX;
  const std::string labels = "mode\ndelay\npacket age\nengine\ntime\nsuccess\ngripper\nghost";
  const std::string values =
      "sc (requested sc)\n0.500 s up + 0.500 s down\n0.500 s\ntask 0 state 2\n1.23 s\nno\nopen\n"
      "0.500 s ahead, sc";
  for (auto _ : state) {
    s.window->Poll();
    benchmark::DoNotOptimize(s.window->TakeInput());
    mj_kinematics(s.model.get(), s.data.get());
    mj_camlight(s.model.get(), s.data.get());
    s.window->Draw(s.data.get(), nullptr, labels, values, markers);
    s.window->Swap();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LiveFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// bare mj_step of the composed model for the trial's steps
void BM_BareStep(benchmark::State& state) {
  const experiments::TrialOptions o = Options("sc");
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(o.compose), "bench.xml");
  sim::Data data(model);
  const long steps = static_cast<long>(kTrialSeconds / model.get()->opt.timestep) + 1;
  double seconds = 0, cpu = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadSeconds();
    mj_resetData(model.get(), data.get());
    for (long k = 0; k < steps; ++k) mj_step(model.get(), data.get());
    benchmark::DoNotOptimize(data.get()->qpos[0]);
    cpu += ThreadSeconds() - c0;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double n = static_cast<double>(steps) * static_cast<double>(state.iterations());
  state.counters["us_per_tick"] = 1e6 * seconds / n;
  state.counters["cpu_us_per_tick"] = 1e6 * cpu / n;
}
BENCHMARK(BM_BareStep)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// the trial's loop in mode dc/sc/ac (arg 0..2) with the live session's per-tick observer work
// (arg 1: 0 none, the batch trial; 1: the qpos history; 2: history + the predictor). us_per_tick:
// the loop's wall time per control tick (1 kHz, one physics step each), from the first tick's
// observer call to the last (composition, loading and the output files excluded)
void BM_LoopTick(benchmark::State& state) {
  static const char* kModes[] = {"dc", "sc", "ac"};
  const experiments::TrialOptions o = Options(kModes[state.range(0)]);
  const int observer = static_cast<int>(state.range(1));
  const std::filesystem::path dir = OutDir("live_loop");
  long ticks = 0;
  double seconds = 0, cpu = 0, predictor_cpu = 0;
  long counted = 0;
  std::vector<double> history;
  for (auto _ : state) {
    std::unique_ptr<Predictor> predictor;
    PredictorOutput ghost;
    std::size_t head = 0;
    ticks = 0;
    std::chrono::steady_clock::time_point first, last;
    double cpu_first = 0, cpu_last = 0;
    experiments::TrialHooks hooks;
    hooks.on_tick = [&](const experiments::TrialTick& tick) {
      last = std::chrono::steady_clock::now();
      cpu_last = ThreadSeconds();
      if (ticks++ == 0) {
        first = last;
        cpu_first = cpu_last;
      }
      if (observer > 0) {
        const int nq = tick.m->nq;
        if (history.empty()) history.resize(static_cast<std::size_t>(nq) * 1200);
        std::copy(tick.d->qpos, tick.d->qpos + nq, history.begin() + head);
        head = (head + nq) % history.size();
        if (observer > 1) {
          if (!predictor) {
            PredictorOptions po;
            po.uplink_delay_s = o.uplink.delay_s;
            predictor =
                std::make_unique<Predictor>(o.assistance, *tick.engine_setup, o.config_file, po);
          }
          PredictorInput in{tick.t, tick.sent, tick.downlink};
          const double p0 = ThreadSeconds();
          predictor->Step(in, &ghost);
          predictor_cpu += ThreadSeconds() - p0;
        }
      }
      return true;
    };
    experiments::RunTrial(o, dir, hooks);
    seconds += std::chrono::duration<double>(last - first).count();
    cpu += cpu_last - cpu_first;
    counted += ticks - 1;
  }
  state.counters["us_per_tick"] = 1e6 * seconds / static_cast<double>(counted);
  state.counters["cpu_us_per_tick"] = 1e6 * cpu / static_cast<double>(counted);
  if (observer > 1) {
    state.counters["predictor_cpu_us"] = 1e6 * predictor_cpu / static_cast<double>(counted);
  }
}
BENCHMARK(BM_LoopTick)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace
}  // namespace teleassist::live

BENCHMARK_MAIN();
