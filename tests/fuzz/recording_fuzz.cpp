// Fuzz target `recording`: the recorded operator's CSV reader (`operator.kind: recorded`, a
// trial's `reference`).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/operators/recorded_operator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("recording.csv", data, size);
  fuzz::ExpectReadOrRefuse("recording", [&] { (void)operators::ReadRecording(file); });
  return 0;
}
