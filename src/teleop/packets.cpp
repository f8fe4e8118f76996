#include "teleassist/teleop/packets.hpp"

namespace teleassist::teleop {

std::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kDirect:
      return "dc";
    case Mode::kShared:
      return "sc";
    case Mode::kAutonomous:
      return "ac";
    case Mode::kVirtualFixture:
      return "vfc";
  }
  return "unknown";
}

std::optional<Mode> ParseMode(std::string_view name) {
  if (name == "dc" || name == "direct") return Mode::kDirect;
  if (name == "sc" || name == "shared") return Mode::kShared;
  if (name == "ac" || name == "autonomous") return Mode::kAutonomous;
  if (name == "vfc" || name == "virtual_fixture") return Mode::kVirtualFixture;
  return std::nullopt;
}

}  // namespace teleassist::teleop
