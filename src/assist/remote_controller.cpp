// Reference → desired acceleration: pose LQR or plan LQT, blended across a mode switch
// (remote_controller.hpp).
#include "teleassist/assist/remote_controller.hpp"

#include <algorithm>
#include <cmath>

#include "teleassist/assist/engine.hpp"

namespace teleassist::assist {
namespace {

// C¹ blend weight: 0 at the switch, 1 at its end, zero slope at both
double Smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

}  // namespace

void RemoteController::Reset(const RemoteControllerOptions& options) {
  options_ = options;
  regulator_.Reset(options.control_dt, options.lqr_r);
  control::RecedingHorizonOptions plan = options.plan;
  plan.control_dt = options.control_dt;
  planner_.Reset(plan);
}

RemoteControllerOptions ControllerOptionsFor(const AssistOptions& assistance, const Engine& engine,
                                             double control_dt, double lqr_r) {
  RemoteControllerOptions o;
  o.control_dt = control_dt;
  o.lqr_r = lqr_r;
  o.plan.r = assistance.lqt_r;
  o.plan.horizon =
      std::max(2, static_cast<int>(std::lround(assistance.lqt_horizon_s / control_dt)));
  o.plan.replan_ticks = std::min(assistance.lqt_resolve_ticks, o.plan.horizon - 1);
  if (engine.num_tasks() > 0 && engine.task(0).model) o.plan.model_dt = engine.task(0).model->dt;
  o.max_linear_acceleration = assistance.max_linear_acceleration_m_s2;
  o.max_angular_acceleration = assistance.max_angular_acceleration_rad_s2;
  return o;
}

core::Status RemoteController::Track(const PolicyOutput& ref, double time,
                                     const core::ArmState& arm, Vector6d* a_d,
                                     RemoteControllerOutput* out) {
  if (ref.kind == ReferenceKind::kPlan) {
    if (ref.plan_new && ref.plan != nullptr) {
      if (ref.plan->dt_s != planner_.options().model_dt) return core::Status::kSizeMismatch;
      const core::Status status =
          planner_.SetPlan(ref.plan_start_s, ref.plan->means, ref.plan->covariances, arm.X_WE.q);
      if (status != core::Status::kOk) return status;
    }
    control::RecedingHorizonInput in;
    in.time = time;
    in.X_WE = arm.X_WE;
    in.V_WE = arm.V_WE;
    const core::Status status = planner_.Step(in, &plan_out_);
    *a_d = plan_out_.a_d;
    out->plan_step = plan_out_.plan_step;
    return status;
  }
  reg_in_.mu << ref.mu.head<3>(), core::QuatSameHemisphere(ref.mu.tail<4>(), arm.X_WE.q);
  reg_in_.Sigma = ref.Sigma;
  reg_in_.X_WE = arm.X_WE;
  reg_in_.V_WE = arm.V_WE;
  const core::Status status = regulator_.Step(reg_in_, &reg_out_);
  if (status != core::Status::kOk) {
    a_d->setZero();
    return status;
  }
  // the reference twist as feed-forward: a_d = −K_p e − K_v (V − V_ff)
  *a_d = reg_out_.a_d;
  a_d->noalias() += reg_out_.K.rightCols<6>() * ref.V_ff;
  out->precision = reg_out_.W;
  return core::Status::kOk;
}

// scales the linear and angular parts of a_d down to their bounds
bool LimitAcceleration(const RemoteControllerOptions& o, Vector6d* a_d) {
  bool limited = false;
  const double linear = a_d->head<3>().norm(), angular = a_d->tail<3>().norm();
  if (linear > o.max_linear_acceleration) {
    a_d->head<3>() *= o.max_linear_acceleration / linear;
    limited = true;
  }
  if (angular > o.max_angular_acceleration) {
    a_d->tail<3>() *= o.max_angular_acceleration / angular;
    limited = true;
  }
  return limited;
}

core::Status RemoteController::Step(const EngineOutput& engine, const core::ArmState& arm,
                                    RemoteControllerOutput* out) {
  const core::Status status = Mix(engine, arm, out);
  // model references may jump; the operator's own pose does not, and bounding it would slow
  // direct control's tracking of a fast operator
  const bool bounded = engine.reference.bounded || (engine.blend < 1.0 && engine.previous.bounded);
  out->limited = bounded && LimitAcceleration(options_, &out->a_d);
  return status;
}

core::Status RemoteController::Mix(const EngineOutput& engine, const core::ArmState& arm,
                                   RemoteControllerOutput* out) {
  Vector6d a_new, a_old;
  out->plan_step = -1;
  core::Status status = Track(engine.reference, arm.time, arm, &a_new, out);
  out->X_ref = core::Pose::FromVector(engine.reference.mu);
  if (engine.blend >= 1.0) {
    out->a_d = a_new;
    return status;
  }
  const core::Status old_status = Track(engine.previous, arm.time, arm, &a_old, out);
  const double beta = Smoothstep(engine.blend);
  out->a_d = beta * a_new + (1.0 - beta) * a_old;
  return status != core::Status::kOk ? status : old_status;
}

}  // namespace teleassist::assist
