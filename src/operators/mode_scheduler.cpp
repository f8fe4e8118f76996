#include "teleassist/operators/mode_scheduler.hpp"

#include <cstddef>

namespace teleassist::operators {

void ModeScheduler::Reset(const std::vector<ModeSwitch>& schedule,
                          const std::vector<int>& after_index) {
  entries_.assign(schedule.size(), Entry{});
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    entries_[i].time_s = schedule[i].time_s;
    entries_[i].after = i < after_index.size() ? after_index[i] : -1;
    entries_[i].mode = schedule[i].mode;
  }
}

void ModeScheduler::PhaseCompleted(int phase) {
  for (Entry& e : entries_) {
    if (e.after >= 0 && e.after == phase) e.due = true;
  }
}

int ModeScheduler::Poll(double t) {
  for (Entry& e : entries_) {
    if (e.fired) continue;
    const bool due = e.after >= 0 ? e.due : (e.time_s >= 0.0 && t >= e.time_s);
    if (due) {
      e.fired = true;
      return e.mode;
    }
  }
  return -1;
}

}  // namespace teleassist::operators
