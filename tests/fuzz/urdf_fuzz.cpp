// Fuzz target `urdf`: the arm and the mount (torso) URDF readers (`teleassist scene compose`, a
// trial's `scene.arm` / `scene.torso`). The same input goes to both.
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"
#include "teleassist/robot/arm_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleassist;
  const std::filesystem::path file = fuzz::WriteInput("robot.urdf", data, size);
  fuzz::ExpectReadOrRefuse("urdf", [&] { (void)robot::LoadArmUrdf(file); });
  fuzz::ExpectReadOrRefuse("urdf", [&] { (void)robot::LoadMountUrdf(file); });
  return 0;
}
