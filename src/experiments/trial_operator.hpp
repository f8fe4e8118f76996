#pragma once
// The trial's operator (internal to module experiments): the one its options name, and the events
// its output gives the trial (phase, done, adapted, gave up) with the metrics they set.

#include <memory>

#include "teleassist/experiments/trial.hpp"
#include "trial_log.hpp"

namespace teleassist::experiments::internal {

/// The scripted operator of `o.scripted` (a population's member: its seed mixes the trial's seed
/// with the member, so members do not share their draws) or the recorded one, started at
/// `X_start`. @throws the recorded operator's file errors; std::invalid_argument on bad options.
std::unique_ptr<operators::Operator> MakeOperator(const TrialOptions& o, const core::Pose& X_start);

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
