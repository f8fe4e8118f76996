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

namespace teleassist::teleop {

const ModeNames& PaperModeNames() {
  static const ModeNames names = {"dc", "sc", "ac", "vfc"};
  return names;
}

int FindMode(const ModeNames& modes, std::string_view name) {
  const std::optional<Mode> paper = ParseMode(name);
  const std::string_view wanted = paper ? ModeName(*paper) : name;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (modes[i] == wanted) return static_cast<int>(i);
  }
  return -1;
}

std::string ModeList(const ModeNames& modes) {
  std::string list;
  for (const std::string& m : modes) list += (list.empty() ? "" : ", ") + m;
  return list;
}

}  // namespace teleassist::teleop
