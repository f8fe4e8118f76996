// Linear blending arbitration (Dragan & Srinivasa 2013, "A policy-blending formalism for shared
// control"): the command is a mix of the operator's and of the model's prediction of where the
// operator is going,
//   X = α ⊙ X_pred + (1 − α) ⊙ X_op,   α = α_max · clamp((c − c_lo) / (c_hi − c_lo), 0, 1),
// positions mixed linearly, orientations by slerp, q = Exp(α Log(q_pred ⊗ q_op*)) ⊗ q_op (the
// shorter way), the twist mixed linearly, V = α V_pred + (1 − α) V_op. The baseline the paper's
// probabilistic arbitration (shared control's Σ̂⁻¹ weighting) is compared with: here the weight is
// one scalar for all six degrees of freedom and the tracker follows the mix with direct control's
// covariance (PolicyContext::direct_covariance), so the model's spread never enters the tracking
// precision.
//
// Choices:
//  - prediction: GMR of the task's pose model on the operator's pose (Eq. 4–9), i.e. shared
//    control's mean; its twist μ̇ = J ẋ (J the GMR Jacobian), as shared control's feed-forward.
//    Of the two predictions the brief allows (this, or autonomous control's next-state mean),
//    this one follows the operator continuously and needs no plan.
//  - confidence c (option `confidence`): `belief` (default), the online filter's belief in its
//    most likely state, c = max_i P(i | stream) ∈ [1/K, 1]: the prediction is trusted when the
//    model is sure which part of the task the operator is in; 0 before the filter has started.
//    `covariance`: how tight the prediction is against the operator's own tracking spread,
//    c = tr Σ_d^pos / (tr Σ_d^pos + tr Σ̂^pos) ∈ (0, 1) (½ when GMR's positional variance equals
//    direct control's), with c_lo, c_hi to be set for that scale.
//  - α_max < 1 keeps the operator in charge of at least 1 − α_max of the motion (Dragan &
//    Srinivasa's "timid" end); defaults α_max = 0.8, c_lo = 0.5, c_hi = 0.9.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/gmr.hpp"

namespace teleassist::assist {
namespace {

class BlendPolicy : public Policy {
 public:
  enum class Confidence { kBelief, kCovariance };

  struct Options : PolicyOptions {
    double alpha_max = 0.8;  ///< α at full confidence
    double c_lo = 0.5;       ///< α = 0 at or below this confidence
    double c_hi = 0.9;       ///< α = α_max at or above this confidence
    Confidence confidence = Confidence::kBelief;

    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"alpha_max", "c_lo", "c_hi", "confidence"});
      o.alpha_max = section->GetDouble("alpha_max", o.alpha_max);
      if (!(o.alpha_max >= 0.0 && o.alpha_max <= 1.0)) {
        section->Child("alpha_max").Fail("must be in [0, 1]");
      }
      o.c_lo = section->GetDouble("c_lo", o.c_lo);
      if (!std::isfinite(o.c_lo)) section->Child("c_lo").Fail("must be finite");
      o.c_hi = section->GetDouble("c_hi", o.c_hi);
      if (!std::isfinite(o.c_hi) || !(o.c_hi > o.c_lo)) {
        section->Child("c_hi").Fail("must be finite and above c_lo");
      }
      const std::string c = section->GetString("confidence", "belief");
      if (c != "belief" && c != "covariance") {
        section->Child("confidence").Fail("expected belief or covariance, got '" + c + "'");
      }
      o.confidence = c == "belief" ? Confidence::kBelief : Confidence::kCovariance;
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Number("alpha_max", alpha_max, "weight of the prediction at full confidence, in [0, 1]");
      w.Number("c_lo", c_lo, "confidence at or below which the operator alone commands");
      w.Number("c_hi", c_hi, "confidence at or above which the weight is alpha_max");
      w.String("confidence", confidence == Confidence::kBelief ? "belief" : "covariance",
               "belief: the filter's max state probability; covariance: trΣd/(trΣd + trΣgmr)");
    }
  };

  BlendPolicy(const PolicyContext& context, const Options& options)
      : options_(options),
        direct_covariance_(context.direct_covariance),
        tasks_(PerTaskWorkspaces<Workspace>(context, ModelNeed::kPose, "blending needs",
                                            [](const TaskModel& task) {
                                              Workspace w;
                                              w.gmr = std::make_unique<hsmm::Gmr>(*task.adapted);
                                              w.result = w.gmr->MakeResult();
                                              return w;
                                            })) {}

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    Workspace& w = tasks_[static_cast<std::size_t>(in.task_index)];
    if (!w.gmr) return core::Status::kNoSupport;
    if (!CommandFinite(in.command)) return core::Status::kNotFinite;
    hsmm::GmrResult& r = w.result;

    // the prediction: GMR at the model's site, its twist, back at the tracked site
    const core::Pose& offset = in.task->site_offset;
    const core::Pose& X_op = in.command.X;
    const Vector7d x = ToModelSite(X_op, offset);
    const Vector6d V_in = ToModelSiteTwist(X_op, in.command.V, offset);
    const core::Status status = w.gmr->Step(x, &r);
    if (status != core::Status::kOk) return status;
    Vector7d predicted = r.mean;
    Vector6d V_pred = MeanTwist(r.jacobian, x.tail<4>(), V_in, predicted);
    ToTrackedSite(offset, &predicted, &V_pred);

    // α from the confidence
    double c = 0.0;
    if (options_.confidence == Confidence::kBelief) {
      if (in.task->filter_started && in.task->belief.occupancy.size() > 0) {
        c = in.task->belief.occupancy.maxCoeff();
      }
    } else {
      const double direct = direct_covariance_.topLeftCorner<3, 3>().trace();
      c = direct / (direct + r.covariance.topLeftCorner<3, 3>().trace());
    }
    const double alpha =
        options_.alpha_max *
        std::clamp((c - options_.c_lo) / (options_.c_hi - options_.c_lo), 0.0, 1.0);

    // the mix: positions and twists linearly, orientations by slerp
    const core::Quat4 q_pred = core::QuatSameHemisphere(predicted.tail<4>(), X_op.q);
    const core::Quat4 q = core::QuatMultiply(
        core::QuatExp(alpha *
                      core::QuatLog(core::QuatMultiply(q_pred, core::QuatConjugate(X_op.q)))),
        X_op.q);
    out->kind = ReferenceKind::kPose;
    out->mu.head<3>() = (1.0 - alpha) * X_op.p + alpha * predicted.head<3>();
    out->mu.tail<4>() = q;
    out->Sigma = direct_covariance_;
    out->V_ff = (1.0 - alpha) * in.command.V + alpha * V_pred;
    out->gripper = -1;
    out->alpha = alpha;
    return core::Status::kOk;
  }

 private:
  struct Workspace {
    std::unique_ptr<hsmm::Gmr> gmr;  // null: the task has no pose model
    hsmm::GmrResult result;
  };
  Options options_;
  Matrix7d direct_covariance_;
  std::vector<Workspace> tasks_;  // per task
};

}  // namespace

PolicyRegistration BlendPolicyRegistration() {
  return RegisterPolicy<BlendPolicy>(
      "blend", "linear blending (Dragan & Srinivasa 2013): α·GMR prediction + (1 − α)·operator");
}

}  // namespace teleassist::assist
