#include "teleassist/operators/operator.hpp"

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"

namespace teleassist::operators {

std::vector<ModeSwitch> ParseModeSchedule(const core::ConfigNode& node,
                                          const std::vector<std::string>& phases,
                                          const teleop::ModeNames& modes) {
  std::vector<ModeSwitch> schedule;
  if (node.IsNull()) return schedule;
  for (const core::ConfigNode& element : node.Elements()) {
    if (phases.empty()) {
      element.ExpectKeys({"time_s", "mode"});
    } else {
      element.ExpectKeys({"time_s", "after", "mode"});
    }
    ModeSwitch s;
    const std::string name = element.GetString("mode");
    s.mode = teleop::FindMode(modes, name);
    if (s.mode < 0) {
      element.Child("mode").Fail("unknown mode '" + name +
                                 "' (expected one of: " + teleop::ModeList(modes) +
                                 "; direct, shared, autonomous, virtual_fixture)");
    }
    const bool has_time = element.Has("time_s"), has_after = element.Has("after");
    if (has_time == has_after) {
      element.Fail("a mode switch needs exactly one of " +
                   std::string(phases.empty() ? "'time_s'" : "'time_s' and 'after'"));
    }
    if (has_time) {
      s.time_s = element.GetDouble("time_s");
      if (!(s.time_s >= 0.0)) {
        element.Child("time_s").Fail("must be a time >= 0 s, got " + core::FormatNumber(s.time_s));
      }
    } else {
      s.after_phase = element.GetString("after");
      bool known = false;
      std::string list;
      for (const std::string& p : phases) {
        known = known || p == s.after_phase;
        list += (list.empty() ? "" : ", ") + p;
      }
      if (!known) {
        element.Child("after").Fail("unknown phase '" + s.after_phase +
                                    "' (expected one of: " + list + ")");
      }
    }
    schedule.push_back(s);
  }
  return schedule;
}

}  // namespace teleassist::operators
