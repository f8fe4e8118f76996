// Frames per second of the offscreen path (mjv_updateScene + mjr_render + mjr_readPixels + row
// flip) at 640×480, with the fast defaults and with shadows / multisampling for comparison.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "teleassist/render/renderer.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::render {
namespace {

constexpr char kFallbackScene[] = R"(<mujoco model="bench">
  <worldbody>
    <light pos="0 0 3"/>
    <geom type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <body pos="0 0 0.5"><freejoint/><geom type="box" size="0.1 0.2 0.3" rgba="0.8 0.2 0.2 1"/></body>
    <body pos="0.5 0 0.5"><freejoint/><geom type="capsule" size="0.1 0.2" rgba="0.2 0.8 0.2 1"/></body>
  </worldbody>
</mujoco>
)";

sim::Model LoadScene(std::string* label) {
  const std::filesystem::path composed =
      std::filesystem::path(TELEASSIST_SOURCE_DIR) / "scenes" / "workcell_composed.xml";
  if (std::filesystem::exists(composed)) {
    *label = composed.string();
    return sim::Model::FromFile(composed);
  }
  *label = "inline plane + 2 bodies";
  return sim::Model::FromString(kFallbackScene, "bench.xml");
}

// args: shadow size, multisamples
void BM_Render640x480(benchmark::State& state) {
  std::string label;
  const sim::Model model = LoadScene(&label);
  sim::Data data(model);
  sim::Forward(model.get(), data.get());
  RenderOptions options;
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
