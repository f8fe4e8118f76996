// Frames per second of the offscreen path (mjv_updateScene + mjr_render + mjr_readPixels + row
// flip) of the composed workcell at 640×480, with the fast defaults and with shadows /
// multisampling for comparison.
#include <benchmark/benchmark.h>

#include "teleassist/render/renderer.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::render {
namespace {

// the composed workcell (robot::ComposeWorkcell on the project's files), from the overview camera
sim::Model LoadScene(std::string* label) {
  *label = "composed workcell, camera overview";
  const robot::ComposeOptions options = robot::ComposeOptions::Defaults(TELEASSIST_SOURCE_DIR);
  return sim::Model::FromString(robot::ComposeWorkcell(options), "workcell_composed.xml");
}

// args: shadow size, multisamples
void BM_Render640x480(benchmark::State& state) {
  std::string label;
  const sim::Model model = LoadScene(&label);
  sim::Data data(model);
  sim::Forward(model.get(), data.get());
  RenderOptions options;
  options.camera = "overview";
  options.shadow_size = static_cast<int>(state.range(0));
  options.multisamples = static_cast<int>(state.range(1));
  Renderer renderer(model.get(), options);
  std::vector<std::uint8_t> rgb;
  renderer.Render(data.get(), &rgb);  // warm up: llvmpipe compiles its shaders on first use
  for (auto _ : state) {
    renderer.Render(data.get(), &rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(label + ", " + renderer.gl_renderer());
}

BENCHMARK(BM_Render640x480)
    ->Args({0, 0})
    ->Args({1024, 0})
    ->Args({0, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace teleassist::render

BENCHMARK_MAIN();
