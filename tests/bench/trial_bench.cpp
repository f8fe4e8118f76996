// A teleoperation trial without video against bare mj_step of the same composed model for the same
// number of steps (issue 8: aim >= 0.8x for DC; issue 9: >= 0.8x for SC, >= 0.6x for AC), per
// assistance mode; the trial as a sweep worker runs it (cached scene and models) and the cost of
// its trajectory log (issue 22); and the cost of video per frame
// against a bare render loop of the same scene (aim >= 0.9x). Counters: steps_per_s (or frames).
// Compare the figures of one run only (the machine's speed varies several-fold between days).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "teleassist/experiments/trial.hpp"
#include "teleassist/experiments/trial_cache.hpp"
#include "teleassist/render/renderer.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments {
namespace {

constexpr double kTrialSeconds = 6.0;  // the target task completes at ~5.5 s without delay

TrialOptions Options() {
  TrialOptions o = TrialOptions::Defaults(TELEASSIST_SOURCE_DIR);
  o.task = teleop::TaskKind::kTarget;
  o.scripted.task = o.task;
  o.time_limit_s = kTrialSeconds;
  o.linger_s = kTrialSeconds;  // run the whole time, success or not
  o.uplink.delay_s = o.downlink.delay_s = 0.5;
  o.quiet = true;
  return o;
}

std::filesystem::path OutDir(const char* name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "teleassist_bench" / name;
  std::filesystem::create_directories(dir);
  return dir;
}

// the same composed model, stepped bare from its reference pose (mj_resetData, no torques: the
// arms fall onto the table, 1.9 contacts per step, so a step costs more than in a trial: 167 k
// against 114 k instructions; docs/PERFORMANCE.md, section Sweeps at the physics limit)
void BM_BareStep(benchmark::State& state) {
  const TrialOptions o = Options();
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(o.compose), "bench.xml");
  sim::Data data(model);
  const long steps = static_cast<long>(kTrialSeconds / model.get()->opt.timestep) + 1;
  for (auto _ : state) {
    mj_resetData(model.get(), data.get());
    for (long k = 0; k < steps; ++k) mj_step(model.get(), data.get());
    benchmark::DoNotOptimize(data.get()->qpos[0]);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BareStep)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// the whole trial: composition, operator, delay lines, drive, tracker, logging at 100 Hz, files
void BM_DirectControlTrial(benchmark::State& state) {
  const TrialOptions o = Options();
  const std::filesystem::path dir = OutDir("dc");
  long steps = 0;
  for (auto _ : state) steps = RunTrial(o, dir).steps;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DirectControlTrial)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// the same trial in each assistance mode (the example configs' models and options), re-planning
// and support checks included
void BM_AssistedTrial(benchmark::State& state, const char* mode) {
  TrialOptions o = Options();
  const TrialOptions example =
      LoadTrialConfig(std::filesystem::path(TELEASSIST_SOURCE_DIR) / "configs" /
                          (std::string("target_") + mode + ".yaml"),
                      TELEASSIST_SOURCE_DIR);
  o.assistance = example.assistance;
  const std::filesystem::path dir = OutDir(mode);
  long steps = 0;
  for (auto _ : state) steps = RunTrial(o, dir).steps;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_AssistedTrial, sc, "sc")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_AssistedTrial, ac, "ac")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_AssistedTrial, vfc, "vfc")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_AssistedTrial, blend, "blend")->Unit(benchmark::kMillisecond)->MinTime(2.0);

// the trial as a sweep worker runs it: the scene composed and compiled once, the model files read
// once (experiments::TrialCache); what is left is the trial itself and its files
void BM_DirectControlTrialInWorker(benchmark::State& state) {
  const TrialOptions o = Options();
  const std::filesystem::path dir = OutDir("dc_worker");
  TrialCache cache;
  RunTrial(o, dir, cache);  // the worker's first trial compiles
  long steps = 0;
  for (auto _ : state) steps = RunTrial(o, dir, cache).steps;
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DirectControlTrialInWorker)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// the cost of trajectory.csv: the worker's trial with the default log (every column every 10 ms),
// with a few columns, and with one row in all (log.period_s = the trial's length); the differences
// are the log's cost, per row in the counter `rows`
void BM_TrialLog(benchmark::State& state, double period_s, std::vector<std::string> columns) {
  TrialOptions o = Options();
  o.log_period_s = period_s;
  o.log_columns = std::move(columns);
  const std::filesystem::path dir = OutDir("log");
  TrialCache cache;
  RunTrial(o, dir, cache);
  for (auto _ : state) RunTrial(o, dir, cache);
  state.counters["rows"] = static_cast<double>(std::lround(kTrialSeconds / period_s) + 1);
}
BENCHMARK_CAPTURE(BM_TrialLog, every_column_10ms, 0.01, {"*"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_TrialLog, pose_columns_10ms, 0.01, {"ee_*", "valve_angle"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_TrialLog, one_row, kTrialSeconds, {"*"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// bare render loop of the composed scene at the trial's video settings (640x480, fast defaults)
void BM_BareRender(benchmark::State& state) {
  const TrialOptions o = Options();
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(o.compose), "bench.xml");
  sim::Data data(model);
  sim::Forward(model.get(), data.get());
  render::RenderOptions options;
  options.camera = "overview";
  render::Renderer renderer(model.get(), options);
  std::vector<std::uint8_t> rgb;
  for (auto _ : state) renderer.Render(data.get(), &rgb);
  state.counters["frames_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BareRender)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// a trial with video: its extra time over the trial without video, per frame, is the video cost
void BM_DirectControlTrialWithVideo(benchmark::State& state) {
  TrialOptions o = Options();
  o.video = TrialVideo{};
  o.video->render.camera = "overview";
  const std::filesystem::path dir = OutDir("dc_video");
  int frames = 0;
  for (auto _ : state) frames = RunTrial(o, dir).video_frames;
  state.counters["frames"] = frames;
}
BENCHMARK(BM_DirectControlTrialWithVideo)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace teleassist::experiments

BENCHMARK_MAIN();
