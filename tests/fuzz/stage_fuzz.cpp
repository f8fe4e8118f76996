// Fuzz target `stage`: `teleassist scene check <stage>` on a stage: the composer's stage checks
// and placement (robot::ComposeWorkcell with the project's arm, torso and tool), then MuJoCo's
// compiler on the composed text (sim::Model::FromString), as the command does.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_harness.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("scenes/stage.xml", data, size);
  fuzz::ExpectReadOrRefuse("stage", [&] {
    robot::ComposeOptions options = robot::ComposeOptions::Defaults(fuzz::SourceDir());
    options.stage = file;
    const std::string xml = robot::ComposeWorkcell(options);
    const sim::Model model = sim::Model::FromString(xml, file.string() + " (composed)");
    sim::Data d(model);
    sim::Forward(model.get(), d.get());
  });
  return 0;
}
