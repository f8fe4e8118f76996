// Honest limits of the model-based modes (engine.hpp, LimitOptions): a model whose states the arm
// cannot reach in this configuration, and a reference the arm stalls short of, are said with an
// event and end in direct control instead of an arm held short of the goal until the time limit.
#include <algorithm>
#include <cmath>

#include "teleassist/assist/engine.hpp"
#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"

namespace teleassist::assist {

bool Engine::ModelMode() const {
  static const int kDirect = FindPolicy("dc");
  return mode_ != kDirect;
}

// Every state of the trial's pose model, adapted to the frames sensed at the start, as a pose of
// the tracked site: the farthest the arm stays from one of them (inverse kinematics).
void Engine::CheckReach(EngineOutput* out) {
  reach_checked_ = true;
  if (!options_.limits.enabled || !setup_.reach_residual || tasks_.empty()) return;
  const TaskModel& t = *tasks_[static_cast<std::size_t>(task_)];
  if (!t.model || !t.adapted->valid() || t.model->dim < t.model->input_dim + 7) return;
  double worst = 0.0;
  int state = -1;
  for (int i = 0; i < t.model->num_states; ++i) {
    Vector7d mu = StateOutputPose(*t.adapted, i);
    ToTrackedSite(t.site_offset, &mu);
    const core::Pose X = core::Pose::FromVector(mu);
    const double residual = setup_.reach_residual(X);
    if (residual > worst) {
      worst = residual;
      state = i;
    }
  }
  if (worst <= options_.limits.reach_tolerance_m) return;
  beyond_reach_ = true;
  if (EngineEvent* e = AddEvent(out, EngineEvent::Kind::kBeyondReach, worst)) e->mode = state;
}

// The arm held away from the active mode's reference: the reference position of this tick (a
// plan's row at this time) against the arm, and how far the arm moved since the gap opened.
void Engine::CheckStall(const EngineInput& in, EngineOutput* out) {
  const LimitOptions& l = options_.limits;
  if (!l.enabled) return;
  const PolicyOutput& r = out->reference;
  Eigen::Vector3d ref = r.mu.head<3>();
  if (r.kind == ReferenceKind::kPlan && r.plan != nullptr && r.plan->means.rows() > 0 &&
      r.plan->dt_s > 0.0 && !tasks_.empty()) {
    const Eigen::Index rows = r.plan->means.rows();
    const double steps = (in.time - r.plan_start_s + r.plan->start_offset_s) / r.plan->dt_s;
    const Eigen::Index row =
        std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(steps)), 0, rows - 1);
    Vector7d mu = r.plan->means.row(row).head<7>().transpose();
    mu.tail<4>().normalize();
    ToTrackedSite(tasks_[static_cast<std::size_t>(task_)]->site_offset, &mu);
    ref = mu.head<3>();
  }
  const Eigen::Vector3d& p = in.arm->X_WE.p;
  const double gap = (ref - p).norm();
  if (gap < l.stall_distance_m || (p - stall_anchor_p_).norm() > l.stall_motion_m) {
    stall_anchor_s_ = in.time;
    stall_anchor_p_ = p;
    return;
  }
  if (in.time - stall_anchor_s_ < l.stall_window_s) return;
  stalled_ = true;
  out->fallback = true;
  AddEvent(out, EngineEvent::Kind::kStalled, gap);
}

}  // namespace teleassist::assist
