// Shared control (SC, paper Sec. II-D.1): GMR of the remote pose given the operator's, fused over
// the task frames (Eq. 4–9); the tracker's LQR weighs it with Σ̂⁻¹, so low variance corrects
// strongly. The reference twist is the GMR mean's, μ̇ = J ẋ (J the GMR Jacobian).
#include <memory>
#include <stdexcept>

#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/gmr.hpp"

namespace teleassist::assist {
namespace {

class SharedPolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    bool feed_forward = true;  ///< track the GMR mean's twist
    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"feed_forward"});
      o.feed_forward = section->GetBool("feed_forward", o.feed_forward);
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Bool("feed_forward", feed_forward, "track the GMR mean's twist J·ẋ as well");
    }
  };

  SharedPolicy(const PolicyContext& context, const Options& options) : options_(options) {
    bool any = false;
    for (TaskModel* task : context.tasks) {
      if (task->model) {
        hsmm::GmrOptions g;
        g.compute_jacobian = options.feed_forward;
        gmr_.push_back(std::make_unique<hsmm::Gmr>(*task->adapted, g));
        result_.push_back(gmr_.back()->MakeResult());
        any = true;
      } else {
        gmr_.push_back(nullptr);
        result_.emplace_back();
      }
    }
    if (!any)
      throw std::invalid_argument("shared control needs a pose-input model (assistance.models)");
  }

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    hsmm::Gmr* gmr = gmr_[static_cast<std::size_t>(in.task_index)].get();
    if (gmr == nullptr) return core::Status::kNoSupport;
    hsmm::GmrResult& r = result_[static_cast<std::size_t>(in.task_index)];
    const Vector7d x = PoseTimes(in.command.X, in.task->site_offset);
    const core::Status status = gmr->Step(x, &r);
    if (status != core::Status::kOk) return status;
    out->kind = ReferenceKind::kPose;
    out->mu = r.mean;
    out->Sigma = r.covariance;
    out->V_ff.setZero();
    if (options_.feed_forward) {
      out->V_ff = MeanTwist(r.jacobian, x.tail<4>(), in.command.V, out->mu);
    }
    if (!IsIdentity(in.task->site_offset)) {
      // back to the tracked site: X_tracked = X_model ⊗ offset⁻¹
      const core::Pose inverse = PoseInverse(in.task->site_offset);
      out->mu = PoseTimes(core::Pose::FromVector(out->mu), inverse);
    }
    out->gripper = -1;
    return core::Status::kOk;
  }

 private:
  Options options_;
  std::vector<std::unique_ptr<hsmm::Gmr>> gmr_;  // per task (null without a pose model)
  std::vector<hsmm::GmrResult> result_;
};

}  // namespace

PolicyRegistration SharedPolicyRegistration() {
  return RegisterPolicy<SharedPolicy>(
      "sc", "shared control: GMR on the operator's pose fused over frames, LQR with Q = Σ̂⁻¹");
}

}  // namespace teleassist::assist
