// Autonomous control (AC, paper Sec. II-D.2): at the switch the state belief comes from the online
// filter (which has run on the operator's stream all along, Eq. 10's initialisation); the state
// sequence is planned over the horizon with durations and transitions only (Eq. 10–11) and its
// stepwise reference is tracked by the finite-horizon LQT. The plan is redone every
// replan_period_s from the filter.
//
// While AC acts, the filter predicts on the durations alone (Observation::kPrediction): the arm
// tracks the plan, so observing it only echoes the plan back, and where a state's spread holds the
// arm (the target's approach pose, 30.5 ± 23.4 steps in the demonstrations) every re-plan found
// the arm still in that state and stretched its duration to the longest the model allows (the
// target: 9.5 s above the target against the demonstrations' 3 s; option observe: arm keeps the
// old behaviour for comparison).
//
// Nothing here knows the task. The gripper follows the model: the learner's P(closed | state)
// (TpHsmm::gripper, from the demonstrations' gripper column) of the plan's current state, closed
// once the hand is within close_distance_m of that state's reference (where the demonstrations
// closed it), opened when the plan's state is an open one or when a closed grasp did not take
// hold. While the hand holds the object of a moving frame (policy.hpp, HeldJoint), the plan's
// rows are the product over the other frames (the held one moves with the hand and would pin the
// reference to it), and the reference is the held hand carried along the object's joint toward
// the angle the plan previews (never back, at most turn_lead_deg ahead, the lead rate-limited),
// with direct control's covariance: tracking a state's own Gaussian there stalled the valve (its
// spread along the arc, 10–100 mm, is where in the turn the demonstrations were, and that
// compliant spring balanced the hinge's friction 18° short of the state's angle). At the plan's
// final state the lead stays full until the hand reaches that state's angle (the hinge's friction
// otherwise holds the hand 5–8° short of it).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>

#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/relevance.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::assist {
namespace {

class AutonomousPolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    int horizon_steps = 150;          ///< plan length T in model steps (15 s at Δt = 0.1 s)
    double replan_period_s = 0.5;     ///< re-plan from the filter this often
    bool gripper = true;              ///< operate the gripper as the model's states say
    double close_distance_m = 0.012;  ///< close when the hand is this near a closed state's pose
    /// holding: the reference leads the hand on the joint by at most this; a chord of 10° leaves
    /// sin 5° = 9% of the pull radial, against the grasp
    double turn_lead_deg = 10.0;
    /// holding: the plan's angle is previewed this far ahead (the LQT's default preview), so that
    /// a state the hand has already passed does not hold it
    double turn_preview_s = 0.5;
    bool mixture = false;  ///< moment-matched state mixture as the reference, else Eq. 11's argmax
    bool observe_arm = false;  ///< the filter observes the arm while AC acts (comparison)

    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"horizon_steps", "replan_period_s", "gripper", "close_distance_m",
                           "reference", "turn_lead_deg", "turn_preview_s", "observe"});
      const std::string reference = section->GetString("reference", "argmax");
      if (reference != "mixture" && reference != "argmax") {
        section->Child("reference").Fail("expected mixture or argmax, got '" + reference + "'");
      }
      o.mixture = reference == "mixture";
      o.horizon_steps = section->GetInt("horizon_steps", o.horizon_steps);
      if (o.horizon_steps < 1 || o.horizon_steps > 512) {
        section->Child("horizon_steps").Fail("must be in [1, 512]");
      }
      o.replan_period_s = section->GetDouble("replan_period_s", o.replan_period_s);
      if (!(o.replan_period_s > 0.0)) section->Child("replan_period_s").Fail("must be > 0");
      o.gripper = section->GetBool("gripper", o.gripper);
      o.close_distance_m = section->GetDouble("close_distance_m", o.close_distance_m);
      if (!(o.close_distance_m > 0.0)) section->Child("close_distance_m").Fail("must be > 0");
      o.turn_lead_deg = section->GetDouble("turn_lead_deg", o.turn_lead_deg);
      if (!(o.turn_lead_deg > 0.0 && o.turn_lead_deg <= 90.0)) {
        section->Child("turn_lead_deg").Fail("must be in (0, 90]");
      }
      o.turn_preview_s = section->GetDouble("turn_preview_s", o.turn_preview_s);
      if (!(o.turn_preview_s >= 0.0)) section->Child("turn_preview_s").Fail("must be >= 0");
      const std::string observe = section->GetString("observe", "prediction");
      if (observe != "prediction" && observe != "arm") {
        section->Child("observe").Fail("expected prediction or arm, got '" + observe + "'");
      }
      o.observe_arm = observe == "arm";
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Int("horizon_steps", horizon_steps, "plan length in model steps (≤ 512)");
      w.Number("replan_period_s", replan_period_s, "re-plan from the filter this often (s)");
      w.Bool("gripper", gripper, "operate the gripper as the model's states say");
      w.Number("close_distance_m", close_distance_m,
               "close when the hand is this near the pose of a closed state");
      w.Number("turn_lead_deg", turn_lead_deg,
               "holding: the reference leads the hand on the object's joint by at most this (deg)");
      w.Number("turn_preview_s", turn_preview_s,
               "holding: the plan's angle is previewed this far ahead (s)");
      w.String("reference", mixture ? "mixture" : "argmax",
               "plan reference: moment-matched state mixture, or the most likely state (Eq. 11)");
      w.String("observe", observe_arm ? "arm" : "prediction",
               "while AC acts the filter predicts on the durations, or observes the arm");
    }
  };

  AutonomousPolicy(const PolicyContext& context, const Options& options)
      : options_(options),
        weighting_(context.frame_weighting),
        hold_covariance_(context.direct_covariance) {
    tasks_ = PerTaskWorkspaces<Workspace>(
        context, ModelNeed::kPose, "autonomous control needs", [&](const TaskModel& task) {
          Workspace w;
          w.planner = std::make_unique<hsmm::Planner>(*task.adapted, options.horizon_steps);
          w.plan = w.planner->MakeResult();
          w.relevance =
              weighting_ == hsmm::FrameWeighting::kRelevance
                  ? hsmm::FrameRelevance(*task.model)
                  : Eigen::MatrixXd::Constant(task.model->num_states, task.model->num_frames, 1.0);
          return w;
        });
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      if (!tasks_[k].planner) continue;
      OutputMarginals(*context.tasks[k], k, false);
      OutputMarginals(*context.tasks[k], k, true);
    }
  }

  Observation observation() const override {
    return options_.observe_arm ? Observation::kArm : Observation::kPrediction;
  }

  core::Status Activate(const PolicyInput& in) override {
    plan_due_ = true;
    closed_ = in.command.gripper_closed;  // take over the gripper as it is
    closed_since_s_ = in.time;
    held_ = false;
    return core::Status::kOk;
  }

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    const std::size_t k = static_cast<std::size_t>(in.task_index);
    hsmm::Planner* planner = tasks_[k].planner.get();
    if (planner == nullptr || !in.task->filter_started) return core::Status::kNoSupport;
    hsmm::PlanResult& plan = tasks_[k].plan;
    const HeldJoint held =
        in.objects != nullptr ? FindHeldJoint(in.task->frames, *in.objects) : HeldJoint{};
    const bool was_held = held_;
    held_ = held.held;
    if (!was_held) lead_ = 0.0;
    out->plan_new = false;
    if (plan_due_ || was_held != held_ ||
        in.time - last_plan_s_ >= options_.replan_period_s - 0.5 * in.dt || k != planned_task_) {
      const core::Status status = planner->Step(*in.task->filter, &plan);
      if (!core::IsUsable(status)) return status;
      OutputMarginals(*in.task, k, held_);
      Reference(k, held_, &plan);
      PlanToTrackedSite(in.task->site_offset, &plan);
      last_plan_s_ = in.time;
      plan_start_s_ = in.time - plan.start_offset_s;
      planned_task_ = k;
      plan_due_ = false;
      out->plan_new = !held_;  // the LQT takes the plan again when the hand lets go
    }
    const int row = std::clamp(static_cast<int>((in.time - plan_start_s_) / plan.dt_s), 0,
                               static_cast<int>(plan.means.rows()) - 1);
    out->gripper = Gripper(in, plan, row);
    out->V_ff.setZero();
    if (held_) {
      Turn(in, held, plan, row, out);
      return core::Status::kOk;
    }
    out->kind = ReferenceKind::kPlan;
    out->plan = &plan;
    out->plan_start_s = plan_start_s_;
    out->mu = plan.means.row(row).transpose();
    out->Sigma = plan.covariances[static_cast<std::size_t>(row)];
    return core::Status::kOk;
  }

 private:
  // The reference of state i is the product over frames of the frames' OUTPUT marginals,
  // N(Ã_j μ_i^{O(j)} + b̃_j, Ã_j Σ_i^{OO(j)} Ã_jᵀ), each precision weighted by the frame's
  // relevance w_ij (hsmm/relevance.hpp; 1 for the plain product), not the output part of the
  // product of the joint images (AdaptedModel::mean). The input part of ξ is the global pose in
  // every frame (A_j = I on it), so in the joint product the same input enters P times as if
  // independent, and its strong coupling to the output (input and output are one pose in the
  // demonstrations) pulls the output toward the input's mean over the demonstrations, i.e. toward
  // where the handle was on average (3.6 cm off the sensed handle for the 90° valve). Planning uses
  // the output alone (Eq. 11), so the input is marginalised in each frame before the product.
  // `held`: without the moving frames (they move with the held hand). Recomputed when the
  // adaptation changes; fixed-size factorisations, no allocation.
  void OutputMarginals(const TaskModel& task, std::size_t k, bool held) {
    const hsmm::AdaptedModel& a = *task.adapted;
    const int h = held ? 1 : 0;
    Workspace& ws = tasks_[k];
    if (ws.marginal_generation[h] == a.generation() && !ws.marginal_mean[h].empty()) return;
    const int din = a.model().input_dim;
    ws.marginal_mean[h].resize(static_cast<std::size_t>(a.num_states()));
    ws.marginal_cov[h].resize(static_cast<std::size_t>(a.num_states()));
    for (int i = 0; i < a.num_states(); ++i) {
      Matrix7d precision = Matrix7d::Zero();
      Vector7d eta = Vector7d::Zero();
      const Eigen::Vector4d q_ref = a.mean(i).segment<4>(din + 3);
      double total = 0.0;
      for (int j = 0; j < a.num_frames(); ++j) {
        if (held && teleop::TaskFrameMoves(task.frames[static_cast<std::size_t>(j)])) continue;
        total += ws.relevance(i, j);
      }
      for (int j = 0; j < a.num_frames(); ++j) {
        if (held && teleop::TaskFrameMoves(task.frames[static_cast<std::size_t>(j)])) continue;
        Vector7d mu = a.frame_mean(j, i).segment<7>(din);
        const Matrix7d sigma = a.frame_covariance(j, i).block<7, 7>(din, din);
        Matrix7d flip = Matrix7d::Identity();
        if (mu.tail<4>().dot(q_ref) < 0.0) flip.bottomRightCorner<4, 4>() *= -1.0;
        mu = flip * mu;
        const Eigen::LLT<Matrix7d> llt(flip * sigma * flip);
        // the relevance renormalised over the frames that take part; 1 for the plain product
        const double w = weighting_ == hsmm::FrameWeighting::kProduct ? 1.0
                         : total > 0.0                                ? ws.relevance(i, j) / total
                                                                      : 1.0;
        const Matrix7d lambda = w * llt.solve(Matrix7d::Identity());
        precision += lambda;
        eta += lambda * mu;
      }
      const Eigen::LLT<Matrix7d> llt(precision);
      Matrix7d& cov = ws.marginal_cov[h][static_cast<std::size_t>(i)];
      cov = llt.solve(Matrix7d::Identity());
      Vector7d& mean = ws.marginal_mean[h][static_cast<std::size_t>(i)];
      mean = cov * eta;
      mean.tail<4>().normalize();
    }
    ws.marginal_generation[h] = a.generation();
  }

  // Row t of the reference: the state z_t's output marginal (Eq. 11, `argmax`), or the Gaussian
  // closest to the mixture Σ_i P(i at t) N(μ_i, Σ_i) (`mixture`, moment matching): μ̂ = Σ_i P_i μ_i,
  // Σ̂ = Σ_i P_i (Σ_i + (μ_i − μ̂)(μ_i − μ̂)ᵀ). Between two states the mixture's spread is the
  // distance between their means, so the tracker's precision Σ̂⁻¹ drops while the plan is
  // uncertain which state it is in and the reference moves over the duration uncertainty instead
  // of jumping; in a state it is the state's own Gaussian, as Eq. 11.
  void Reference(std::size_t k, bool held, hsmm::PlanResult* plan) const {
    const auto& means = tasks_[k].marginal_mean[held ? 1 : 0];
    const auto& covs = tasks_[k].marginal_cov[held ? 1 : 0];
    for (Eigen::Index t = 0; t < plan->means.rows(); ++t) {
      const std::size_t z = static_cast<std::size_t>(plan->states(t));
      Eigen::MatrixXd& cov = plan->covariances[static_cast<std::size_t>(t)];
      if (!options_.mixture) {
        plan->means.row(t) = means[z].transpose();
        cov = covs[z];
        continue;
      }
      const Eigen::Vector4d q_ref = means[z].tail<4>();
      Vector7d mean = Vector7d::Zero();
      for (std::size_t i = 0; i < means.size(); ++i) {
        Vector7d m = means[i];
        if (m.tail<4>().dot(q_ref) < 0.0) m.tail<4>() *= -1.0;
        mean += plan->occupancy(static_cast<Eigen::Index>(i), t) * m;
      }
      cov.setZero();
      for (std::size_t i = 0; i < means.size(); ++i) {
        Vector7d d = means[i];
        if (d.tail<4>().dot(q_ref) < 0.0) d.tail<4>() *= -1.0;
        d -= mean;
        cov += plan->occupancy(static_cast<Eigen::Index>(i), t) * (covs[i] + d * d.transpose());
      }
      mean.tail<4>().normalize();
      plan->means.row(t) = mean.transpose();
    }
  }

  // the plan's poses are the model's site; the tracker follows the tracked site
  static void PlanToTrackedSite(const core::Pose& offset, hsmm::PlanResult* plan) {
    if (IsIdentity(offset)) return;
    for (Eigen::Index t = 0; t < plan->means.rows(); ++t) {
      Vector7d row = plan->means.row(t).transpose();
      ToTrackedSite(offset, &row);
      plan->means.row(t) = row.transpose();
    }
  }

  // The model's gripper: P(closed | z) of the plan's current state z. Closes once the hand is
  // within close_distance_m of the state's reference (the demonstrations closed it there), opens
  // when the state is an open one, or when a closed grasp has not taken hold after kGraspWait_s
  // (a missed grasp: the reach starts again). −1 (the operator's command) for a model without
  // gripper probabilities or with the option off.
  int Gripper(const PolicyInput& in, const hsmm::PlanResult& plan, int row) {
    const hsmm::TpHsmm& model = *in.task->model;
    if (!options_.gripper || model.gripper.size() == 0) return -1;
    const int z = plan.states(row);
    const bool want_closed = model.gripper(z) >= 0.5;
    const double distance = (in.arm->X_WE.p - plan.means.row(row).head<3>().transpose()).norm();
    if (!closed_ && want_closed && !held_ && distance <= options_.close_distance_m) {
      closed_ = true;
      closed_since_s_ = in.time;
    } else if (closed_ && !want_closed) {
      closed_ = false;
    } else if (closed_ && !in.objects->held && in.time - closed_since_s_ > kGraspWait_s) {
      closed_ = false;
    }
    return closed_ ? 1 : 0;
  }

  // Holding: the reference is the hand carried about the held object's joint by δ, the signed
  // angle from the hand to the plan's reference about the joint, taken over the rows now .. now +
  // turn_preview_s as the one farthest toward the plan's last row, clamped to [0, turn_lead_deg]
  // that way; full lead while the preview reaches the final state and the hand is short of its
  // angle.
  void Turn(const PolicyInput& in, const HeldJoint& held, const hsmm::PlanResult& plan, int row,
            PolicyOutput* out) {
    const Eigen::Vector3d& p = in.arm->X_WE.p;
    const int rows = static_cast<int>(plan.means.rows());
    const double to_goal =
        teleop::AngleAbout(held.joint, p, plan.means.row(rows - 1).head<3>().transpose());
    const double toward = to_goal >= 0.0 ? 1.0 : -1.0;
    const int last =
        std::min(rows - 1, row + static_cast<int>(std::ceil(options_.turn_preview_s / plan.dt_s)));
    double lead = 0.0;
    for (int t = row; t <= last; ++t) {
      const double delta =
          teleop::AngleAbout(held.joint, p, plan.means.row(t).head<3>().transpose());
      lead = std::max(lead, toward * delta);
    }
    const int z = plan.states(last);
    const double max_lead = options_.turn_lead_deg * kDegree;
    if (in.task->model->transition.row(z).sum() <= 0.0 && toward * to_goal > 0.0) lead = max_lead;
    // the lead grows at most at kTurnRate (a jump of the lead is a jump of the reference and of
    // the torque: 8% of the limit in a tick when the preview reached the next state)
    lead = std::min({lead, max_lead, lead_ + kTurnRate * in.dt});
    lead_ = lead;
    const core::Pose X = teleop::RotateAbout(held.joint, in.arm->X_WE, toward * lead);
    out->kind = ReferenceKind::kPose;
    out->plan = nullptr;
    out->mu << X.p, X.q;
    out->Sigma = hold_covariance_;
  }

  static constexpr double kDegree = 3.14159265358979323846 / 180.0;
  // the held reference's lead grows at most this fast (rad/s): the demonstrations turn the
  // valve about 45°/s
  static constexpr double kTurnRate = 45.0 * kDegree;
  // a closed gripper that holds nothing after this long missed (the fingers close in 0.3 s)
  static constexpr double kGraspWait_s = 0.5;

  Options options_;
  hsmm::FrameWeighting weighting_;
  Matrix7d hold_covariance_;  // direct control's: the held hand's reference on the joint
  // per task: the planner (null without a pose model) and its plan, the relevance w_ij (K × P, or
  // ones for the plain product), and per [held] per state the output marginals
  struct Workspace {
    std::unique_ptr<hsmm::Planner> planner;
    hsmm::PlanResult plan;
    Eigen::MatrixXd relevance;
    std::vector<Vector7d> marginal_mean[2];
    std::vector<Matrix7d> marginal_cov[2];
    std::uint64_t marginal_generation[2] = {0, 0};
  };
  std::vector<Workspace> tasks_;
  bool plan_due_ = true, closed_ = false, held_ = false;
  double closed_since_s_ = 0.0;
  double lead_ = 0.0;  // the held reference's lead of the last tick (rad)
  double last_plan_s_ = 0.0, plan_start_s_ = 0.0;
  std::size_t planned_task_ = 0;
};

}  // namespace

PolicyRegistration AutonomousPolicyRegistration() {
  return RegisterPolicy<AutonomousPolicy>(
      "ac", "autonomous control: HSMM plan from the filter's belief, tracked by the LQT");
}

}  // namespace teleassist::assist
