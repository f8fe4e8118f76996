// Pose helpers shared by the engine and the policies (policy.hpp, policy_support.hpp).
#include <cmath>
#include <limits>

#include "teleassist/assist/policy.hpp"
#include "teleassist/assist/policy_support.hpp"

namespace teleassist::assist {

Vector7d PoseTimes(const core::Pose& X, const core::Pose& offset) {
  Vector7d v;
  v.head<3>() = X.p + core::QuatToRotation(X.q) * offset.p;
  v.tail<4>() = core::QuatMultiply(X.q, offset.q);
  return v;
}

core::Pose PoseInverse(const core::Pose& X) {
  core::Pose inverse;
  inverse.q = core::QuatConjugate(X.q);
  inverse.p = -(core::QuatToRotation(inverse.q) * X.p);
  return inverse;
}

int StateNearestFrameOrigin(const hsmm::TpHsmm& model, int frame) {
  int best = -1;
  double nearest = std::numeric_limits<double>::infinity();
  const auto& means = model.mu[static_cast<std::size_t>(frame)];
  for (int i = 0; i < model.num_states; ++i) {
    const double d = means[static_cast<std::size_t>(i)].segment<3>(model.input_dim).norm();
    if (d < nearest) {
      nearest = d;
      best = i;
    }
  }
  return best;
}

bool IsIdentity(const core::Pose& offset) {
  return offset.p.isZero(0.0) && std::abs(std::abs(offset.q(0)) - 1.0) == 0.0;
}

Vector6d MeanTwist(const Eigen::Ref<const Eigen::MatrixXd>& J, const core::Quat4& q_in,
                   const Vector6d& V, const Eigen::Ref<const Vector7d>& mu) {
  Vector7d x_dot;
  x_dot.head<3>() = V.head<3>();
  x_dot.tail<4>() = 0.5 * core::QuatMultiply(core::Quat4(0.0, V(3), V(4), V(5)), q_in);
  const Vector7d mu_dot = J * x_dot;
  Vector6d twist;
  twist.head<3>() = mu_dot.head<3>();
  const core::Quat4 q_dot = mu_dot.tail<4>();
  const core::Quat4 q = mu.tail<4>();
  twist.tail<3>() = 2.0 * core::QuatMultiply(q_dot, core::QuatConjugate(q)).tail<3>();
  return twist;
}

// The helper layer (policy_support.hpp).

bool HasModel(const TaskModel& task, ModelNeed need) {
  return need == ModelNeed::kPose ? task.model != nullptr && task.adapted != nullptr
                                  : task.phase_model != nullptr && task.adapted_phase != nullptr;
}

std::string NoModelMessage(ModelNeed need, std::string_view who_needs) {
  return std::string(who_needs) + (need == ModelNeed::kPose
                                       ? " a pose-input model (assistance.models)"
                                       : " a phase model (assistance.models[].phase_model)");
}

bool CommandFinite(const OperatorCommand& command) {
  return command.X.p.allFinite() && command.X.q.allFinite() && command.V.allFinite();
}

Vector7d ToModelSite(const core::Pose& X, const core::Pose& offset) { return PoseTimes(X, offset); }

Vector6d ToModelSiteTwist(const core::Pose& X, const Vector6d& V, const core::Pose& offset) {
  if (IsIdentity(offset)) return V;
  Vector6d twist = V;
  twist.head<3>() += V.tail<3>().cross(core::QuatToRotation(X.q) * offset.p);
  return twist;
}

void ToTrackedSite(const core::Pose& offset, Vector7d* x, Vector6d* V) {
  if (IsIdentity(offset)) return;
  const core::Pose inverse = PoseInverse(offset);
  const core::Quat4 q = x->tail<4>();
  if (V != nullptr) {
    const Eigen::Vector3d lever = core::QuatToRotation(q) * inverse.p;
    V->head<3>() += V->tail<3>().cross(lever);
  }
  *x = PoseTimes(core::Pose::FromVector(*x), inverse);
}

Vector7d StateOutputPose(const hsmm::AdaptedModel& adapted, int state) {
  Vector7d mu = adapted.mean(state).segment<7>(adapted.model().input_dim);
  mu.tail<4>().normalize();
  return mu;
}

}  // namespace teleassist::assist
