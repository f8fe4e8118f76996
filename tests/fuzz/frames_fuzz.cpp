// Fuzz target `frames`: the task-frames CSV reader (frames.csv of a demonstration folder,
// `teleassist model condition|plan --frames`).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("frames.csv", data, size);
  fuzz::ExpectReadOrRefuse("frames", [&] { (void)hsmm::ReadFramesCsv(file); });
  return 0;
}
