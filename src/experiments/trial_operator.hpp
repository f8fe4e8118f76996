#pragma once
// The events the trial's operator gives it (internal to module experiments): phase, done, adapted,
// gave up, with the metrics they set. The operator itself is made in trial_setup.hpp.

#include "teleassist/experiments/trial.hpp"
#include "trial_log.hpp"

namespace teleassist::experiments::internal {

/// Logs each change of the operator's output the trial reports: `phase` (each new phase),
/// `operator_done`, `operator_adapted`, `operator_gave_up` (once each), and sets the result's
/// operator_adapted_time_s, operator_gave_up and operator_gave_up_time_s.
class OperatorEvents {
 public:
  void Update(double t, const operators::OperatorOutput& out, const operators::Operator& op,
              TrialLog* log, TrialResult* result);
  bool gave_up() const { return gave_up_; }

 private:
  int last_phase_ = -1;
  bool done_ = false, adapted_ = false, gave_up_ = false;
};

}  // namespace teleassist::experiments::internal
