#include "trial_operator.hpp"

#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::experiments::internal {
namespace {

// the scripted operator's own random stream (scatter, tremor phases): the trial's seed, and for a
// population's member also the member
std::uint64_t OperatorSeed(const TrialOptions& o) {
  if (!o.population.enabled) return o.seed;
  return o.seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(o.population.member) + 1);
}

}  // namespace

std::unique_ptr<operators::Operator> MakeOperator(const TrialOptions& o,
                                                  const core::Pose& X_start) {
  if (o.operator_kind == OperatorKind::kRecorded) {
    auto op = std::make_unique<operators::RecordedOperator>();
    op->Reset(operators::ReadRecording(o.recorded.file), o.recorded);
    return op;
  }
  auto op = std::make_unique<operators::ScriptedOperator>();
  op->Reset(o.scripted, X_start, OperatorSeed(o));
  return op;
}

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
