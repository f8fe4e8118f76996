// Fuzz target `trial_config`: the trial config reader (`teleassist trial <config>`), and the
// resolved config it writes back (config.yaml of every trial; sweeps hash it into trial IDs).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/experiments/trial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("configs/trial.yaml", data, size);
  fuzz::ExpectReadOrRefuse("trial_config", [&] {
    const experiments::TrialOptions options =
        experiments::LoadTrialConfig(file, fuzz::SourceDir());
    (void)experiments::ResolvedConfigYaml(options);
  });
  return 0;
}
