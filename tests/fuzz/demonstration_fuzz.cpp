// Fuzz target `demonstration`: a demonstration CSV as `teleassist learn --demos <folder>` reads
// it (LoadDemonstrationFolder: the input is the folder's demo_1.csv, beside a fixed frames.csv).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"

namespace {
constexpr char kFrames[] =
    "demo,frame,x,y,z,qw,qx,qy,qz\n"
    "1,1,0.41352245,-1.087803,0.256521686,-0.0495868498,-0.0126189142,0.710452043,-0.701883041\n"
    "1,2,0.7676361,-1.08927304,0.264515368,0.725914741,0.684480123,0.0333105904,0.0585248217\n";
}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  teleassist::fuzz::WriteInput("demos/frames.csv", reinterpret_cast<const std::uint8_t*>(kFrames),
                               sizeof(kFrames) - 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("demos/demo_1.csv", data, size);
  fuzz::ExpectReadOrRefuse("demonstration",
                           [&] { (void)hsmm::LoadDemonstrationFolder(file.parent_path()); });
  return 0;
}
