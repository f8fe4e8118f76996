// What the model-based policies do while the remote hand holds the object of a moving frame
// (policy.hpp, HeldJoint): the reference moves on the object's joint.
#include <algorithm>
#include <cmath>

#include "teleassist/assist/policy.hpp"

namespace teleassist::assist {

HeldJoint FindHeldJoint(const std::vector<teleop::TaskFrameId>& frames,
                        const teleop::TaskObjects& objects) {
  HeldJoint out;
  if (!objects.held) return out;
  for (const teleop::TaskFrameId id : frames) {
    if (!teleop::TaskFrameMoves(id)) continue;
    const teleop::FrameJoint joint = teleop::TaskFrameJoint(id, objects);
    if (!joint.revolute) continue;
    out.held = true;
    out.joint = joint;
    return out;
  }
  return out;
}

void HeldTurn::Step(const HeldJoint& held, const core::Pose& X_hand, const core::Pose& X_command,
                    bool start, double max_lead_rad, const Matrix7d& covariance,
                    PolicyOutput* out) {
  const double angle = teleop::AngleAbout(held.joint, X_hand.p, X_command.p);
  if (start) offset_ = angle;
  const double delta = std::clamp(std::remainder(angle - offset_, 2.0 * 3.14159265358979323846),
                                  -max_lead_rad, max_lead_rad);
  const core::Pose X = teleop::RotateAbout(held.joint, X_hand, delta);
  out->kind = ReferenceKind::kPose;
  out->plan = nullptr;
  out->mu << X.p, X.q;
  out->Sigma = covariance;
  out->V_ff.setZero();
}

}  // namespace teleassist::assist
