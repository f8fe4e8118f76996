// Fuzz target `sweep`: the sweep file reader and expander (`teleassist sweep <sweep.yaml>`). The
// input is written as sweeps/sweep.yaml in a scratch folder that also holds the base configs the
// seeds name (../valve_ac.yaml and the other configs/, base_target.yaml, base.yaml).
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "fuzz_harness.hpp"
#include "teleassist/sweep/sweep.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  using namespace teleassist;
  const std::filesystem::path source = fuzz::SourceDir();
  for (const auto& entry : std::filesystem::directory_iterator(source / "configs")) {
    if (entry.path().extension() == ".yaml") fuzz::Stage(entry.path(), entry.path().filename());
  }
  fuzz::Stage(source / "tests/sweep/data/base_target.yaml", "sweeps/base_target.yaml");
  fuzz::Stage(source / "tests/baselines/regress/base.yaml", "sweeps/base.yaml");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("sweeps/sweep.yaml", data, size);
  fuzz::ExpectReadOrRefuse("sweep", [&] { (void)sweep::LoadSweep(file, fuzz::SourceDir()); });
  return 0;
}
