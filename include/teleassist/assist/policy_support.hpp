#pragma once
/// @file
/// The small helper layer beside policy.hpp: what every model-based policy repeats.
///
///  - PerTaskWorkspaces: one workspace per task of the engine (PolicyInput::task_index indexes
///    them), built for the tasks that have the model the policy needs, and the one "needs a
///    pose-input model" error when no task has it.
///  - The model's site and the tracked one (TaskModel::site_offset, r = (p_r, q_r): the model's
///    site in the tracked site's frame), for the pose and for the twist: a model conditions on
///    the command at its own site, ToModelSite / ToModelSiteTwist, and its answer goes back to the
///    tracked site, ToTrackedSite. Twists are [v; ω] in W; both sites are on one rigid hand, so ω
///    is the same and v moves with the lever: v_model = v + ω × (R(q) p_r).
///  - StateOutputPose: a state's adapted output mean as a pose [p; q] with a unit quaternion.
///
/// Everything here runs in Step (no allocation) except PerTaskWorkspaces (construction).
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "teleassist/assist/policy.hpp"

namespace teleassist::assist {

/// The model a policy needs of a task.
enum class ModelNeed {
  kPose,   ///< TaskModel::model and adapted (D_in = 7): shared, autonomous, blend, ...
  kPhase,  ///< TaskModel::phase_model and adapted_phase (D_in = 1): virtual fixtures
};

/// True when `task` has the model `need` names.
bool HasModel(const TaskModel& task, ModelNeed need);

/// "<who_needs> a pose-input model (assistance.models)" or "<who_needs> a phase model
/// (assistance.models[].phase_model)": the sentence the engine reports when a config asks for a
/// mode none of its tasks can serve, e.g. who_needs = "shared control needs".
std::string NoModelMessage(ModelNeed need, std::string_view who_needs);

/// One workspace per task of `context`, in its order: `make(task)` for a task that has the model
/// `need` names, `Workspace{}` (the policy's "cannot serve this task": Step then returns
/// core::Status::kNoSupport) for the others.
/// @throws std::invalid_argument(NoModelMessage(need, who_needs)) when no task has the model.
template <class Workspace, class Make>
std::vector<Workspace> PerTaskWorkspaces(const PolicyContext& context, ModelNeed need,
                                         std::string_view who_needs, Make make) {
  std::vector<Workspace> workspaces;
  workspaces.reserve(context.tasks.size());
  bool any = false;
  for (TaskModel* task : context.tasks) {
    if (task != nullptr && HasModel(*task, need)) {
      workspaces.push_back(make(*task));
      any = true;
    } else {
      workspaces.emplace_back();
    }
  }
  if (!any) throw std::invalid_argument(NoModelMessage(need, who_needs));
  return workspaces;
}

/// The command's pose and twist are finite (a policy that follows the operator returns
/// core::Status::kNotFinite otherwise, so the engine falls back: the policy contract).
bool CommandFinite(const OperatorCommand& command);

/// The model's site at the tracked site's pose X: X ⊗ r as [p; q] (PoseTimes).
Vector7d ToModelSite(const core::Pose& X, const core::Pose& offset);
/// Its twist when the tracked site at X moves with twist V = [v; ω] (W): [v + ω × (R(q) p_r); ω].
/// V itself for the identity offset.
Vector6d ToModelSiteTwist(const core::Pose& X, const Vector6d& V, const core::Pose& offset);
/// A model site's pose x = [p; q] (and its twist *V, when not null) back to the tracked site:
/// x ⊗ r⁻¹, v + ω × (R(q) p_{r⁻¹}) with q the model site's orientation. Left as they are for the
/// identity offset.
void ToTrackedSite(const core::Pose& offset, Vector7d* x, Vector6d* V = nullptr);

/// State `state`'s output mean in `adapted` (the entries after the input, 7 = [p; q]) with its
/// quaternion normalised (the product of Gaussians leaves it off the unit sphere).
/// @pre the model's output is a pose (output_dim 7).
Vector7d StateOutputPose(const hsmm::AdaptedModel& adapted, int state);

}  // namespace teleassist::assist
