// Shared control (SC, paper Sec. II-D.1): GMR of the remote pose given the operator's, fused over
// the task frames (Eq. 4–9); the tracker's LQR weighs it with Σ̂⁻¹, so low variance corrects
// strongly. The reference twist is the GMR mean's, μ̇ = J ẋ (J the GMR Jacobian). The fusion is the
// paper's product or weighted by frame relevance (assistance.frame_weighting, hsmm/relevance.hpp).
//
// Holding the object of a moving frame (policy.hpp, HeldJoint; the valve model with its `handle`
// frame): the reference is the hand carried along the object's joint by the operator's turn
// (HeldTurn), within ±turn_lead_deg, with direct control's covariance. Nothing here knows the task.
//
// Valve, a comparison rule from before the moving frame (option valve_grasp, off by default and in
// every example config). The valve model gives the
// operator almost no say near the handle: the base frame (the open pose) is a copy frame
// (hsmm::Gmr: its output marginal replaces the regression) and the handle frame, whose input is
// the global pose, learns no input-output coupling there (correlation 0.02–0.07 in states 7–13),
// so μ̂ is the active states' mean; and because GMR's responsibilities (Eq. 7) see the pose only,
// the hand at the handle at 90° also activates the turn states of the demonstrations from 135° and
// 180°, whose arc passes there: μ̂ sat 48 mm off the handle and the operator's corrections did not
// move it (Table II, 1 s delay: 2 of 5 opened, 40 s against direct control's 20 s). The rule, as
// autonomous control's: (1) while the hand does not hold the handle, GMR runs on the reach model,
// the states up to the grasp state g (the state nearest the handle in frame 0): a hand that does
// not hold the handle is not turning it. State g's frame-0 hand is the sensed handle (its learned
// mean sits 16 mm off, spread 11–24 mm, from the turn's first samples; it takes the learner's floor
// λI instead, no input coupling) — the handle where it is now, since the valves sink toward 90°
// under the handle's weight (0.13–0.36°/s) — with the grip: the final state's hand orientation in
// frame 1 (the open pose, where the turned handle and that frame coincide; a held hand keeps its
// grip), as state g's own is rolled 7–11° about the axis toward the turn. In the other frames its
// position is uninformative: its open-pose marginal is the spread of the demonstrations' initial
// angles, which pulled the reference 1 cm toward their average (four ignored corrections a reach).
// (2) While the operator's gripper is closed with the hand at the handle, the
// reference is the hand rotated about the sensed valve axis by the command's turn since the hold
// began (its angle about the axis from the hand, less that angle at the start), within
// ±turn_lead_deg, with direct control's covariance: the operator drives the turn, the valve's hinge
// is the constraint, and a misperceived operator (whose arc is 30° off) turns the valve from where
// it is held.
//
// Operator fusion (option fuse_operator, off by default): the reference is the GMR's Gaussian
// times the operator's own, N(μ̂, Σ̂) · N(ξ^x, Σ_dc) (Σ_dc direct control's covariance):
// Σ = (Σ̂⁻¹ + Σ_dc⁻¹)⁻¹, μ = A μ̂ + (I − A) ξ^x with A = Σ Σ̂⁻¹, Jacobian A J + (I − A). With the
// valve rule it opens all 8 paper angles at 1 s delay (Table II 27.3 s), but the misperceived
// operator's grasp then lands 2–3.5 cm from the handle (the model's pull halved) at 135° and,
// with round-off, at 90°, so it is off in valve_sc.yaml.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/task_frame.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::assist {
namespace {

class SharedPolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    bool feed_forward = true;    ///< track the GMR mean's twist
    bool fuse_operator = false;  ///< reference N(GMR) · N(command, direct control's covariance)
    /// valve: not holding the handle, GMR on the states up to the grasp state (its hand at the
    /// sensed handle); holding it, the command's turn about the sensed valve axis
    bool valve_grasp = false;
    /// holding: the reference leads the hand on the object's joint by at most this (as AC's)
    double turn_lead_deg = 10.0;
    /// Eq. (7)'s responsibilities: the online filter's forward variable (the HSMM's state
    /// sequence and durations), the states' adapted output, or the paper's input marginal
    /// (hsmm::GmrOptions::responsibility)
    enum class Responsibility { kFilter, kAdaptedOutput, kInput };
    Responsibility responsibility = Responsibility::kFilter;
    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys(
          {"feed_forward", "fuse_operator", "valve_grasp", "turn_lead_deg", "responsibility"});
      const std::string r = section->GetString("responsibility", "filter");
      if (r == "filter") {
        o.responsibility = Responsibility::kFilter;
      } else if (r == "adapted_output") {
        o.responsibility = Responsibility::kAdaptedOutput;
      } else if (r == "input") {
        o.responsibility = Responsibility::kInput;
      } else {
        section->Child("responsibility")
            .Fail("expected filter, adapted_output or input, got '" + r + "'");
      }
      o.feed_forward = section->GetBool("feed_forward", o.feed_forward);
      o.fuse_operator = section->GetBool("fuse_operator", o.fuse_operator);
      o.valve_grasp = section->GetBool("valve_grasp", o.valve_grasp);
      o.turn_lead_deg = section->GetDouble("turn_lead_deg", o.turn_lead_deg);
      if (!(o.turn_lead_deg > 0.0 && o.turn_lead_deg <= 90.0)) {
        section->Child("turn_lead_deg").Fail("must be in (0, 90]");
      }
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Bool("feed_forward", feed_forward, "track the GMR mean's twist J·ẋ as well");
      w.Bool("fuse_operator", fuse_operator,
             "reference: the GMR's Gaussian times the operator's (direct control's covariance)");
      w.Bool("valve_grasp", valve_grasp,
             "valve, a comparison rule: reach on the states up to the grasp (at the sensed "
             "handle); held, the command's turn about the sensed axis");
      w.Number("turn_lead_deg", turn_lead_deg,
               "holding: the reference leads the hand on the object's joint by at most this (deg)");
      w.String("responsibility",
               responsibility == Responsibility::kFilter          ? "filter"
               : responsibility == Responsibility::kAdaptedOutput ? "adapted_output"
                                                                  : "input",
               "Eq. 7: the online filter's forward variable, the states' adapted output (this "
               "configuration), or the paper's input marginal");
    }
  };

  SharedPolicy(const PolicyContext& context, const Options& options)
      : options_(options),
        operator_precision_(context.direct_covariance.inverse()),
        hold_covariance_(context.direct_covariance) {
    hsmm::GmrOptions g;
    g.compute_jacobian = options.feed_forward;
    g.weighting = context.frame_weighting;
    g.responsibility = options.responsibility == Options::Responsibility::kAdaptedOutput
                           ? hsmm::GmrOptions::Responsibility::kAdaptedOutput
                           : hsmm::GmrOptions::Responsibility::kInput;
    tasks_ = PerTaskWorkspaces<Workspace>(
        context, ModelNeed::kPose, "shared control needs", [&](const TaskModel& task) {
          Workspace w;
          w.gmr = std::make_unique<hsmm::Gmr>(*task.adapted, g);
          w.result = w.gmr->MakeResult();
          if (task.kind == teleop::TaskKind::kValve && options.valve_grasp) {
            w.reach = MakeReach(*task.model, g);
          }
          return w;
        });
  }

  core::Status Activate(const PolicyInput& in) override {
    held_ = false;
    (void)in;
    return core::Status::kOk;
  }

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    Workspace& w = tasks_[static_cast<std::size_t>(in.task_index)];
    hsmm::Gmr* gmr = w.gmr.get();
    if (gmr == nullptr) return core::Status::kNoSupport;
    if (!CommandFinite(in.command)) return core::Status::kNotFinite;
    Reach* reach = in.objects != nullptr ? w.reach.get() : nullptr;
    const bool was_held = held_;
    HeldJoint joint;
    if (reach != nullptr && Holding(in)) {
      // the comparison rule: the hand at the handle with the gripper closed
      joint.held = true;
      joint.joint = teleop::TaskFrameJoint(teleop::TaskFrameId::kHandle, *in.objects);
    } else if (in.objects != nullptr) {
      joint = FindHeldJoint(in.task->frames, *in.objects);
    }
    held_ = joint.held;
    out->gripper = -1;
    out->V_ff.setZero();
    if (held_) {
      turn_.Step(joint, in.arm->X_WE, in.command.X, !was_held, options_.turn_lead_deg * kDegree,
                 hold_covariance_, out);
      return core::Status::kOk;
    }
    const core::Pose& offset = in.task->site_offset;
    const Vector7d x = ToModelSite(in.command.X, offset);
    const std::uint64_t generation = in.task->adapted->generation();
    if (reach != nullptr) {
      // The reach model has the engine's frames; its grasp state's hand follows the handle where
      // the remote side senses it now. Before the grasp the demonstrations' valve stood still, so
      // the handle at θ0 (frame 0) was where the grasp happened; a valve that turns by itself (at
      // 180° it sinks 0.36°/s under the handle's weight) moves the handle 6 mm off frame 0 by the
      // end of the approach. The approach states stay in frame 0 (the operator planned them there).
      if (!reach->adapted_once || reach->generation != generation ||
          Moved(reach->handle, in.objects->X_handle)) {
        for (int j = 0; j < in.task->adapted->num_frames(); ++j) {
          const hsmm::TaskFrame& f = in.task->adapted->frame(j);
          reach->frames[static_cast<std::size_t>(j)].A = f.A;
          reach->frames[static_cast<std::size_t>(j)].b = f.b;
        }
        GraspAtHandle(in.objects->X_handle, reach);
        const core::Status status = reach->adapted->Adapt(reach->frames);
        if (status != core::Status::kOk) return status;
        reach->adapted_once = true;
        reach->generation = generation;
        reach->handle = in.objects->X_handle;
        reach->cache.valid = false;
      }
      gmr = reach->gmr.get();
    }
    hsmm::GmrResult& r = reach != nullptr ? reach->result : w.result;
    // GMR only when its input or the adapted model changed: commands arrive with the uplink's
    // packets (100 Hz by default) while the engine ticks at the control rate (1 kHz), and the same
    // input gives the same result (the hemisphere rule then keeps the previous one's)
    Cache& cache = reach != nullptr ? reach->cache : w.cache;
    // the filter's belief as Eq. (7)'s responsibilities (the reach rule's model has states of its
    // own, so it keeps Eq. 7)
    const bool filter = options_.responsibility == Options::Responsibility::kFilter &&
                        reach == nullptr && in.task->filter_started &&
                        in.task->belief.occupancy.size() == in.task->model->num_states;
    const int steps = filter ? in.task->filter->steps() : -1;
    if (!cache.valid || cache.generation != generation || cache.x != x || cache.steps != steps) {
      cache.valid = false;
      const core::Status status =
          filter ? gmr->Step(x, in.task->belief.occupancy, &r) : gmr->Step(x, &r);
      if (status != core::Status::kOk) return status;
      cache = {true, generation, x, steps};
    }
    out->kind = ReferenceKind::kPose;
    out->mu = r.mean;
    out->Sigma = r.covariance;
    jacobian_ = r.jacobian;
    if (options_.fuse_operator) {
      // N(μ̂, Σ̂) · N(ξ^x, Σ_dc), the command's quaternion in the hemisphere of μ̂'s
      Vector7d xi = x;
      if (xi.tail<4>().dot(r.mean.tail<4>()) < 0.0) xi.tail<4>() = -xi.tail<4>();
      const Eigen::LLT<Matrix7d> model(r.covariance);
      if (model.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      const Matrix7d model_precision = model.solve(Matrix7d::Identity());
      const Eigen::LLT<Matrix7d> fused(model_precision + operator_precision_);
      if (fused.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      out->Sigma = fused.solve(Matrix7d::Identity());
      const Matrix7d A = out->Sigma * model_precision;
      out->mu = A * r.mean + (Matrix7d::Identity() - A) * xi;
      out->mu.tail<4>().normalize();
      // the fused mean's Jacobian: A J + (I − A) (A taken as constant)
      jacobian_ = A * r.jacobian + (Matrix7d::Identity() - A);
    }
    if (options_.feed_forward) {
      // the command's twist at the model's site, the mean's twist there (μ̇ = J ẋ)
      out->V_ff = MeanTwist(jacobian_, x.tail<4>(),
                            ToModelSiteTwist(in.command.X, in.command.V, offset), out->mu);
    }
    // back to the tracked site, the pose and its twist (X_model ⊗ offset⁻¹)
    ToTrackedSite(offset, &out->mu, &out->V_ff);
    return core::Status::kOk;
  }

 private:
  struct Cache {
    bool valid = false;
    std::uint64_t generation = 0;
    Vector7d x = Vector7d::Zero();
    int steps = -1;  // the filter's grid steps of the belief used (−1: Eq. 7)
  };
  // The valve's reach model: the task model's states 0..g (g the grasp state), the grasp state's
  // hand at the handle of frame 0, with its own adaptation (the engine's frames) and GMR.
  struct Reach {
    std::unique_ptr<hsmm::TpHsmm> model;
    std::unique_ptr<hsmm::AdaptedModel> adapted;
    std::unique_ptr<hsmm::Gmr> gmr;
    hsmm::GmrResult result;
    std::vector<hsmm::TaskFrame> frames;
    bool adapted_once = false;
    std::uint64_t generation = 0;
    core::Pose handle;  // the sensed handle of the adaptation
    int grasp = 0;      // the grasp state
    core::Quat4 grip;   // its learned frame-0 orientation (the grip on the handle)
    Cache cache;
  };

  // The grasp state's frame-0 hand: the sensed handle X_h in frame 0 (the handle at θ0:
  // p = R₀ᵀ(p_h − p₀), q = q₀* ⊗ q_h), the learned grip orientation carried with it (q ⊗ q_grip).
  // The position covariance is isotropic (the floor), so the frame's small turn leaves it.
  static void GraspAtHandle(const core::Pose& X_h, Reach* reach) {
    const int o = reach->model->input_dim;
    const hsmm::TaskFrame& f0 = reach->frames[0];
    const Eigen::Vector3d p0 = f0.b.segment<3>(o);
    const Eigen::Matrix3d R0 = f0.A.block<3, 3>(o, o);
    const core::Quat4 q0 = f0.A.block<4, 1>(o + 3, o + 3);  // E(q₀)'s first column
    Eigen::VectorXd& mu = reach->model->mu[0][static_cast<std::size_t>(reach->grasp)];
    mu.segment<3>(o) = R0.transpose() * (X_h.p - p0);
    const core::Quat4 local = core::QuatMultiply(core::QuatConjugate(q0), X_h.q);
    core::Quat4 q = core::QuatMultiply(local, reach->grip);
    if (q.dot(reach->grip) < 0.0) q = -q;
    mu.segment<4>(o + 3) = q;
  }

  // the handle moved from `a` to `b` by more than the re-adaptation tolerances
  static bool Moved(const core::Pose& a, const core::Pose& b) {
    return (a.p - b.p).norm() > kHandleMove_m ||
           std::abs(std::abs(a.q.dot(b.q)) - 1.0) > kHandleTurn;
  }

  // States 0..g of `model` (left-right: the reach and the grasp, before any turn), the grasp
  // state's frame-0 hand position moved onto the frame's origin (the handle), π and Π renormalised.
  static std::unique_ptr<Reach> MakeReach(const hsmm::TpHsmm& model, const hsmm::GmrOptions& g) {
    auto reach = std::make_unique<Reach>();
    const int n = StateNearestFrameOrigin(model, 0) + 1;  // the grasp state g, plus one
    auto m = std::make_unique<hsmm::TpHsmm>(model);
    m->num_states = n;
    for (int j = 0; j < m->num_frames; ++j) {
      m->mu[static_cast<std::size_t>(j)].resize(static_cast<std::size_t>(n));
      m->sigma[static_cast<std::size_t>(j)].resize(static_cast<std::size_t>(n));
    }
    // the grasp state in frame 0: the hand at the handle, within the learner's floor λ (its learned
    // spread, 11–24 mm, is the turn's first samples, which the reach model leaves out)
    const int o = m->input_dim;
    m->mu[0][static_cast<std::size_t>(n - 1)].segment<3>(o).setZero();
    const double floor = model.training.reg_absolute;
    if (floor > 0.0) {
      Eigen::MatrixXd& sigma = m->sigma[0][static_cast<std::size_t>(n - 1)];
      sigma.middleRows(o, 3).setZero();
      sigma.middleCols(o, 3).setZero();
      sigma.block(o, o, 3, 3) = floor * Eigen::Matrix3d::Identity();
    }
    // the grasp state in the other frames: no evidence of where the hand grasps (their marginal is
    // the spread of the demonstrations' initial angles, which pulled the reference 1 cm toward
    // their average), so their output position is uninformative
    for (int j = 1; j < m->num_frames; ++j) {
      Eigen::MatrixXd& sigma =
          m->sigma[static_cast<std::size_t>(j)][static_cast<std::size_t>(n - 1)];
      sigma.middleRows(o, 3).setZero();
      sigma.middleCols(o, 3).setZero();
      sigma.block(o, o, 3, 3) = kUninformative_m2 * Eigen::Matrix3d::Identity();
    }
    m->initial = model.initial.head(n) / model.initial.head(n).sum();
    m->mixing = model.mixing.head(n) / model.mixing.head(n).sum();
    m->transition = model.transition.topLeftCorner(n, n);
    for (int i = 0; i < n; ++i) {
      const double row = m->transition.row(i).sum();
      if (row > 0.0) m->transition.row(i) /= row;
    }
    m->duration_mean = model.duration_mean.head(n);
    m->duration_std = model.duration_std.head(n);
    reach->grasp = n - 1;
    reach->grip = m->mu[0][static_cast<std::size_t>(n - 1)].segment<4>(o + 3);
    if (m->num_frames >= 2) {
      // the grip: the final state's hand orientation in frame 1, the open pose, where the turned
      // handle and that frame coincide (the hand held the handle the same way since the grasp);
      // the grasp state's own is rolled 7–11° about the valve axis toward the turn
      core::Quat4 grip =
          model.mu[1][static_cast<std::size_t>(StateNearestFrameOrigin(model, 1))].segment<4>(o +
                                                                                              3);
      if (grip.dot(reach->grip) < 0.0) grip = -grip;
      reach->grip = grip.normalized();
    }
    reach->model = std::move(m);
    reach->adapted = std::make_unique<hsmm::AdaptedModel>(*reach->model);
    reach->gmr = std::make_unique<hsmm::Gmr>(*reach->adapted, g);
    reach->result = reach->gmr->MakeResult();
    // one query here, so that the GMR's caches have their sizes before the first tick
    (void)reach->gmr->Step(reach->model->mu[0][0].head(reach->model->input_dim), &reach->result);
    reach->frames.resize(static_cast<std::size_t>(model.num_frames));
    for (auto& f : reach->frames) {
      f.A = Eigen::MatrixXd::Identity(model.dim, model.dim);
      f.b = Eigen::VectorXd::Zero(model.dim);
    }
    return reach;
  }

  // valve: the hand holds the handle (the operator's gripper closed, the hand at the handle)
  static bool Holding(const PolicyInput& in) {
    if (!in.command.gripper_closed || in.objects == nullptr || in.arm == nullptr) return false;
    return (in.arm->X_WE.p - in.objects->X_handle.p).norm() <= kHoldRadius_m;
  }

  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kDegree = kPi / 180.0;
  // a hand holding the handle stays at it (the grasp weld); twice the grasp tolerance (2 cm)
  static constexpr double kHoldRadius_m = 0.04;
  // variance of an uninformative position (m²): (10 m)², 10⁶ times the learner's floor
  static constexpr double kUninformative_m2 = 100.0;
  // re-adapt the reach model when the sensed handle moves by more than 0.1 mm or turns by more
  // than about 0.1° (1 − |q·q'| ≈ θ²/8), far below the grasp tolerance (2 cm)
  static constexpr double kHandleMove_m = 1e-4;
  static constexpr double kHandleTurn = 4e-7;

  Options options_;
  Matrix7d operator_precision_;  // Σ_dc⁻¹
  Matrix7d hold_covariance_;     // Σ_dc: the held hand's reference on the arc
  Matrix7d jacobian_;            // ∂μ/∂x of the reference (the GMR's, or fused)
  // per task: the GMR (null without a pose model), its result and the input it holds, and the
  // valve's reach model (null unless valve_grasp)
  struct Workspace {
    std::unique_ptr<hsmm::Gmr> gmr;
    hsmm::GmrResult result;
    Cache cache;
    std::unique_ptr<Reach> reach;
  };
  std::vector<Workspace> tasks_;
  bool held_ = false;
  HeldTurn turn_;
};

}  // namespace

PolicyRegistration SharedPolicyRegistration() {
  return RegisterPolicy<SharedPolicy>(
      "sc", "shared control: GMR on the operator's pose fused over frames, LQR with Q = Σ̂⁻¹");
}

}  // namespace teleassist::assist
