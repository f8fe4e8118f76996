#include "trial_operator.hpp"


namespace teleassist::experiments::internal {
void OperatorEvents::Update(double t, const operators::OperatorOutput& out,
                            const operators::Operator& op, TrialLog* log, TrialResult* result) {
  if (out.phase != last_phase_) {
    last_phase_ = out.phase;
    log->Event(t, "phase", out.phase, op.PhaseName(out.phase));
  }
  if (out.done && !done_) {
    done_ = true;
    log->Event(t, "operator_done", 1);
  }
  if (out.adapted && !adapted_) {
    adapted_ = true;
    result->operator_adapted_time_s = t;
    log->Event(t, "operator_adapted", 1,
               "the remote did not follow its strokes: it stopped correcting");
  }
  if (out.gave_up && !gave_up_) {
    gave_up_ = true;
    result->operator_gave_up = true;
    result->operator_gave_up_time_s = t;
    log->Event(t, "operator_gave_up", 1,
               "the feedback shows the task not done and no retries are left: the trial ends");
  }
}

}  // namespace teleassist::experiments::internal
