// Fuzz target `model`: the TP-HSMM model file reader (`teleassist model ...`, a trial's
// `assistance.models`).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/hsmm/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("model.json", data, size);
  fuzz::ExpectReadOrRefuse("model", [&] { (void)hsmm::LoadModel(file); });
  return 0;
}
