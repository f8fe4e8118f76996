#pragma once
/// @file
/// Fires an operator's scheduled mode switches (ModeSwitch), each once, at most one per tick, in
/// schedule order; a switch that is due while another fires waits for the next tick. Used by every
/// Operator. Reset() allocates; Poll() and PhaseCompleted() do not.

#include <vector>

#include "teleassist/operators/operator.hpp"

namespace teleassist::operators {

class ModeScheduler {
 public:
  /// `after_index[i]` is the phase index of schedule[i].after_phase (-1 for a time-based switch).
  void Reset(const std::vector<ModeSwitch>& schedule, const std::vector<int>& after_index);
  /// Phase `phase` has been completed (the operator moved on from it): its switches become due.
  void PhaseCompleted(int phase);
  /// The mode (ModeSwitch::mode, an uplink index) to request at time t, or -1.
  int Poll(double t);

 private:
  struct Entry {
    double time_s = -1.0;
    int after = -1;
    int mode = 0;
    bool due = false;
    bool fired = false;
  };
  std::vector<Entry> entries_;
};

}  // namespace teleassist::operators
