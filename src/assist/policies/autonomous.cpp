// Autonomous control (AC, paper Sec. II-D.2): at the switch the state belief comes from the online
// filter (which has run on the operator's stream all along, Eq. 10's initialisation); the state
// sequence is planned over the horizon with durations and transitions only (Eq. 10–11) and its
// stepwise reference is tracked by the finite-horizon LQT. The plan is redone every
// replan_period_s from the filter, which in this mode observes the remote arm: the plan follows
// where the task really is. On the valve the remote side also closes the gripper when the hand
// reaches the handle it senses, and opens it when the valve is open.
//
// Valve, beyond the paper (measured in docs/PERFORMANCE.md): the plan's states after the grasp
// state g (the state whose hand the demonstrations hold nearest the handle, in the initial
// handle's frame) aim the hand at the sensed handle while the hand does not hold it, so that the
// plan cannot pass the grasp at an angle where the frame product puts the turn's states off the
// handle (22.5°, outside the trained angles: the hand went to the open pose without grasping).
// While the hand holds the handle it moves on the valve's arc only: the reference is the held hand
// rotated about the valve axis toward the valve angle the plan previews (never back from open, at
// most turn_lead_deg ahead), tracked with direct control's covariance. Tracking a state's own
// Gaussian there stalled the valve: its spread along the arc (10–100 mm) is where in the turn the
// demonstrations were, not a tolerance of the held hand, and that compliant spring balanced the
// hinge's friction 18° short of the state's angle (60°: stuck at 14.5° with the plan at its last
// state).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>

#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::assist {
namespace {

class AutonomousPolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    int horizon_steps = 150;          ///< plan length T in model steps (15 s at Δt = 0.1 s)
    double replan_period_s = 0.5;     ///< re-plan from the filter this often
    bool gripper = true;              ///< valve: close at the handle, open when open
    double close_distance_m = 0.012;  ///< close when the hand is this near the sensed handle
    /// valve, holding the handle: the reference leads the hand on the arc by at most this; a
    /// chord of 10° leaves sin 5° = 9% of the pull radial, against the grasp
    double turn_lead_deg = 10.0;
    /// valve, holding the handle: the plan's valve angle is previewed this far ahead (the LQT's
    /// default preview), so that a state the valve has already passed does not hold it
    double turn_preview_s = 0.5;
    bool mixture = false;  ///< moment-matched state mixture as the reference, else Eq. 11's argmax

    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"horizon_steps", "replan_period_s", "gripper", "close_distance_m",
                           "reference", "turn_lead_deg", "turn_preview_s"});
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
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Int("horizon_steps", horizon_steps, "plan length in model steps (≤ 512)");
      w.Number("replan_period_s", replan_period_s, "re-plan from the filter this often (s)");
      w.Bool("gripper", gripper, "valve: the remote side closes and opens the gripper itself");
      w.Number("close_distance_m", close_distance_m, "close when the hand is this near the handle");
      w.Number("turn_lead_deg", turn_lead_deg,
               "valve, holding: the reference leads the hand on the arc by at most this (deg)");
      w.Number("turn_preview_s", turn_preview_s,
               "valve, holding: the plan's valve angle is previewed this far ahead (s)");
      w.String("reference", mixture ? "mixture" : "argmax",
               "plan reference: moment-matched state mixture, or the most likely state (Eq. 11)");
    }
  };

  AutonomousPolicy(const PolicyContext& context, const Options& options)
      : options_(options), hold_covariance_(context.direct_covariance) {
    bool any = false;
    for (TaskModel* task : context.tasks) {
      grasp_state_.push_back(task->model && task->kind == teleop::TaskKind::kValve
                                 ? StateNearestFrameOrigin(*task->model, 0)
                                 : -1);
      if (task->model) {
        planner_.push_back(std::make_unique<hsmm::Planner>(*task->adapted, options.horizon_steps));
        plan_.push_back(planner_.back()->MakeResult());
        any = true;
      } else {
        planner_.push_back(nullptr);
        plan_.emplace_back();
      }
    }
    marginal_mean_.resize(planner_.size());
    marginal_cov_.resize(planner_.size());
    marginal_generation_.assign(planner_.size(), 0);
    for (std::size_t k = 0; k < planner_.size(); ++k) {
      if (planner_[k]) OutputMarginals(*context.tasks[k], k);
    }
    if (!any) {
      throw std::invalid_argument(
          "autonomous control needs a pose-input model (assistance.models)");
    }
  }

  bool observes_arm() const override { return true; }

  core::Status Activate(const PolicyInput& in) override {
    plan_due_ = true;
    closed_ = in.command.gripper_closed;  // take over the gripper as it is
    held_ = false;
    return core::Status::kOk;
  }

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    const std::size_t k = static_cast<std::size_t>(in.task_index);
    hsmm::Planner* planner = planner_[k].get();
    if (planner == nullptr || !in.task->filter_started) return core::Status::kNoSupport;
    hsmm::PlanResult& plan = plan_[k];
    out->gripper = Gripper(in);
    const bool was_held = held_;
    held_ = Holding(in, k);
    if (!was_held) lead_ = 0.0;
    out->plan_new = false;
    if (plan_due_ || was_held != held_ ||
        in.time - last_plan_s_ >= options_.replan_period_s - 0.5 * in.dt || k != planned_task_) {
      const core::Status status = planner->Step(*in.task->filter, &plan);
      if (!core::IsUsable(status)) return status;
      OutputMarginals(*in.task, k);
      Reference(k, &plan);
      ToTrackedSite(in.task->site_offset, &plan);
      if (!held_) AimAtHandle(in, k, &plan);
      last_plan_s_ = in.time;
      plan_start_s_ = in.time - plan.start_offset_s;
      planned_task_ = k;
      plan_due_ = false;
      out->plan_new = !held_;  // the LQT takes the plan again when the hand lets go
    }
    const int row = std::clamp(static_cast<int>((in.time - plan_start_s_) / plan.dt_s), 0,
                               static_cast<int>(plan.means.rows()) - 1);
    out->V_ff.setZero();
    if (held_) {
      Turn(in, plan, row, out);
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
  // N(Ã_j μ_i^{O(j)} + b̃_j, Ã_j Σ_i^{OO(j)} Ã_jᵀ), not the output part of the product of the joint
  // images (AdaptedModel::mean). The input part of ξ is the global pose in every frame (A_j = I on
  // it), so in the joint product the same input enters P times as if independent, and its strong
  // coupling to the output (input and output are one pose in the demonstrations) pulls the output
  // toward the input's mean over the demonstrations, i.e. toward where the handle was on average
  // (3.6 cm off the sensed handle for the 90° valve). Planning uses the output alone (Eq. 11), so
  // the input is marginalised in each frame before the product. Recomputed when the adaptation
  // changes; fixed-size factorisations, no allocation.
  void OutputMarginals(const TaskModel& task, std::size_t k) {
    const hsmm::AdaptedModel& a = *task.adapted;
    if (marginal_generation_[k] == a.generation() && !marginal_mean_[k].empty()) return;
    const int din = a.model().input_dim;
    marginal_mean_[k].resize(static_cast<std::size_t>(a.num_states()));
    marginal_cov_[k].resize(static_cast<std::size_t>(a.num_states()));
    for (int i = 0; i < a.num_states(); ++i) {
      Matrix7d precision = Matrix7d::Zero();
      Vector7d eta = Vector7d::Zero();
      const Eigen::Vector4d q_ref = a.mean(i).segment<4>(din + 3);
      for (int j = 0; j < a.num_frames(); ++j) {
        Vector7d mu = a.frame_mean(j, i).segment<7>(din);
        const Matrix7d sigma = a.frame_covariance(j, i).block<7, 7>(din, din);
        Matrix7d flip = Matrix7d::Identity();
        if (mu.tail<4>().dot(q_ref) < 0.0) flip.bottomRightCorner<4, 4>() *= -1.0;
        mu = flip * mu;
        const Eigen::LLT<Matrix7d> llt(flip * sigma * flip);
        const Matrix7d lambda = llt.solve(Matrix7d::Identity());
        precision += lambda;
        eta += lambda * mu;
      }
      const Eigen::LLT<Matrix7d> llt(precision);
      Matrix7d& cov = marginal_cov_[k][static_cast<std::size_t>(i)];
      cov = llt.solve(Matrix7d::Identity());
      Vector7d& mean = marginal_mean_[k][static_cast<std::size_t>(i)];
      mean = cov * eta;
      mean.tail<4>().normalize();
    }
    marginal_generation_[k] = a.generation();
  }

  // Row t of the reference: the state z_t's output marginal (Eq. 11, `argmax`), or the Gaussian
  // closest to the mixture Σ_i P(i at t) N(μ_i, Σ_i) (`mixture`, moment matching): μ̂ = Σ_i P_i μ_i,
  // Σ̂ = Σ_i P_i (Σ_i + (μ_i − μ̂)(μ_i − μ̂)ᵀ). Between two states the mixture's spread is the
  // distance between their means, so the tracker's precision Σ̂⁻¹ drops while the plan is
  // uncertain which state it is in and the reference moves over the duration uncertainty instead
  // of jumping; in a state it is the state's own Gaussian, as Eq. 11.
  void Reference(std::size_t k, hsmm::PlanResult* plan) const {
    const auto& means = marginal_mean_[k];
    const auto& covs = marginal_cov_[k];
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
  static void ToTrackedSite(const core::Pose& offset, hsmm::PlanResult* plan) {
    if (IsIdentity(offset)) return;
    const core::Pose inverse = PoseInverse(offset);
    for (Eigen::Index t = 0; t < plan->means.rows(); ++t) {
      const Vector7d row = plan->means.row(t).transpose();
      plan->means.row(t) = PoseTimes(core::Pose::FromVector(row), inverse).transpose();
    }
  }

  // valve: the hand holds the handle (the gripper closed by this policy, the hand still at the
  // handle: a grasp that missed lets go so that the reach starts again)
  bool Holding(const PolicyInput& in, std::size_t k) {
    if (grasp_state_[k] < 0 || !options_.gripper || !closed_) return false;
    const double distance = (in.arm->X_WE.p - in.objects->X_handle.p).norm();
    if (distance > kHoldRadius * options_.close_distance_m) {
      closed_ = false;
      return false;
    }
    return true;
  }

  bool ValveOpen(const PolicyInput& in, double tolerance_factor) const {
    return std::abs(in.objects->valve_angle - in.open_angle_rad) <=
           tolerance_factor * in.angle_tolerance_rad;
  }

  // not holding, valve not open: the plan's rows from the grasp state on aim at the sensed handle
  // (the tracked site; the orientation stays the plan's)
  void AimAtHandle(const PolicyInput& in, std::size_t k, hsmm::PlanResult* plan) const {
    const int g = grasp_state_[k];
    if (g < 0 || !options_.gripper || ValveOpen(in, kRegraspFactor)) return;
    for (Eigen::Index t = 0; t < plan->means.rows(); ++t) {
      if (plan->states(t) < g) continue;
      plan->means.row(t).head<3>() = in.objects->X_handle.p.transpose();
    }
  }

  // Holding: the reference is the hand rotated about the valve axis by δ, the signed angle from
  // the hand to the plan's reference about the axis, taken over the rows now .. now +
  // turn_preview_s as the one farthest toward open, clamped to [0, turn_lead_deg] toward open.
  void Turn(const PolicyInput& in, const hsmm::PlanResult& plan, int row, PolicyOutput* out) {
    const core::Pose& X_valve = in.objects->X_valve;
    const double toward = in.open_angle_rad >= in.objects->valve_angle ? 1.0 : -1.0;
    const int last =
        std::min(static_cast<int>(plan.means.rows()) - 1,
                 row + static_cast<int>(std::ceil(options_.turn_preview_s / plan.dt_s)));
    double lead = 0.0;
    for (int t = row; t <= last; ++t) {
      const double delta = teleop::AngleAboutValveAxis(X_valve, in.arm->X_WE.p,
                                                       plan.means.row(t).head<3>().transpose());
      lead = std::max(lead, toward * delta);
    }
    // The plan has reached its final state (no successor: the demonstrations end at the open
    // valve) but the valve is not open: the task's end is the open valve the remote side senses,
    // not the pose of the demonstrations' hand, so the reference keeps leading until the gripper
    // lets go at open. Without this the held hand, short of the final state's pose by what the
    // hinge's friction and the handle's weight hold against the tracker, stopped 5–8° from open.
    const int z = plan.states(last);
    if (in.task->model->transition.row(z).sum() <= 0.0) lead = options_.turn_lead_deg * kDegree;
    // the lead grows at most at kTurnRate (a jump of the lead is a jump of the reference and of
    // the torque: 8% of the limit in a tick when the preview reached the next state)
    lead = std::min({lead, options_.turn_lead_deg * kDegree, lead_ + kTurnRate * in.dt});
    lead_ = lead;
    const core::Pose X = teleop::RotateAboutValveAxis(X_valve, in.arm->X_WE, toward * lead);
    out->kind = ReferenceKind::kPose;
    out->plan = nullptr;
    out->mu << X.p, X.q;
    out->Sigma = hold_covariance_;
  }

  // closes at the handle unless the valve is (nearly) open, opens when it is open; the band
  // between the tolerance and kRegraspFactor times it keeps a hand released at the edge of the
  // tolerance from grasping again (67.5°: six grasps and releases in 0.5 s after success)
  int Gripper(const PolicyInput& in) {
    if (!options_.gripper || in.task->kind != teleop::TaskKind::kValve) return -1;
    const double distance = (in.arm->X_WE.p - in.objects->X_handle.p).norm();
    if (!closed_ && !ValveOpen(in, kRegraspFactor) && distance <= options_.close_distance_m) {
      closed_ = true;
    }
    if (closed_ && ValveOpen(in, 1.0)) closed_ = false;
    return closed_ ? 1 : 0;
  }

  static constexpr double kDegree = 3.14159265358979323846 / 180.0;
  // a held hand stays within the grasp distance of the handle; beyond this many times it the
  // grasp missed
  static constexpr double kHoldRadius = 3.0;
  // no new grasp while the valve is within this many times the success tolerance of open
  static constexpr double kRegraspFactor = 2.0;
  // the held reference's lead grows at most this fast (rad/s): the demonstrations turn the
  // valve about 45°/s
  static constexpr double kTurnRate = 45.0 * kDegree;

  Options options_;
  Matrix7d hold_covariance_;      // direct control's: the held hand's reference on the arc
  std::vector<int> grasp_state_;  // per task; −1: not the valve
  std::vector<std::unique_ptr<hsmm::Planner>> planner_;  // per task
  std::vector<hsmm::PlanResult> plan_;
  std::vector<std::vector<Vector7d>> marginal_mean_;  // per task, per state
  std::vector<std::vector<Matrix7d>> marginal_cov_;
  std::vector<std::uint64_t> marginal_generation_;
  bool plan_due_ = true, closed_ = false, held_ = false;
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
