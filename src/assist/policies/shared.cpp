// Shared control (SC, paper Sec. II-D.1): GMR of the remote pose given the operator's, fused over
// the task frames (Eq. 4–9); the tracker's LQR weighs it with Σ̂⁻¹, so low variance corrects
// strongly. The reference twist is the GMR mean's, μ̇ = J ẋ (J the GMR Jacobian).
//
// Operator fusion (option fuse_operator, off by default): the reference is the GMR's Gaussian
// times the operator's own, N(μ̂, Σ̂) · N(ξ^x, Σ_dc) (Σ_dc direct control's covariance):
// Σ = (Σ̂⁻¹ + Σ_dc⁻¹)⁻¹, μ = A μ̂ + (I − A) ξ^x with A = Σ Σ̂⁻¹, Jacobian A J + (I − A). Why it
// exists: the valve model gives the operator almost no say near the handle. Its demonstrations
// have the remote where the command was, so the base frame is a copy frame (hsmm::Gmr: its output
// marginal replaces the regression) and the handle frame, whose input is the global pose, learns
// no input-output coupling (correlation 0.02–0.07 in states 7–13): μ̂ is the active states'
// mean, 2–5 cm from the handle at 90° with the command on it, and the operator's corrections move
// the command up to 16 cm without moving the reference (SC 47.6 s against DC 14.7 s at 90°, 0.5 s
// delay). Fused, 90° takes 23.6 s, but a test angle (67.5°) and the misperceived operator miss
// the handle by 2–3 cm (the model's pull halved, its bias kept), so it is not the default.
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
    bool feed_forward = true;    ///< track the GMR mean's twist
    bool fuse_operator = false;  ///< reference N(GMR) · N(command, direct control's covariance)
    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"feed_forward", "fuse_operator"});
      o.feed_forward = section->GetBool("feed_forward", o.feed_forward);
      o.fuse_operator = section->GetBool("fuse_operator", o.fuse_operator);
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Bool("feed_forward", feed_forward, "track the GMR mean's twist J·ẋ as well");
      w.Bool("fuse_operator", fuse_operator,
             "reference: the GMR's Gaussian times the operator's (direct control's covariance)");
    }
  };

  SharedPolicy(const PolicyContext& context, const Options& options)
      : options_(options), operator_precision_(context.direct_covariance.inverse()) {
    bool any = false;
    for (TaskModel* task : context.tasks) {
      if (task->model) {
        hsmm::GmrOptions g;
        g.compute_jacobian = options.feed_forward;
        gmr_.push_back(std::make_unique<hsmm::Gmr>(*task->adapted, g));
        result_.push_back(gmr_.back()->MakeResult());
        cache_.emplace_back();
        any = true;
      } else {
        gmr_.push_back(nullptr);
        cache_.emplace_back();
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
    // GMR only when its input or the adapted model changed: commands arrive with the uplink's
    // packets (100 Hz by default) while the engine ticks at the control rate (1 kHz), and the same
    // input gives the same result (the hemisphere rule then keeps the previous one's)
    Cache& cache = cache_[static_cast<std::size_t>(in.task_index)];
    const std::uint64_t generation = in.task->adapted->generation();
    if (!cache.valid || cache.generation != generation || cache.x != x) {
      cache.valid = false;
      const core::Status status = gmr->Step(x, &r);
      if (status != core::Status::kOk) return status;
      cache = {true, generation, x};
    }
    out->kind = ReferenceKind::kPose;
    out->mu = r.mean;
    out->Sigma = r.covariance;
    out->V_ff.setZero();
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
      out->V_ff = MeanTwist(jacobian_, x.tail<4>(), in.command.V, out->mu);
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
  Matrix7d operator_precision_;  // Σ_dc⁻¹
  Matrix7d jacobian_;            // ∂μ/∂x of the reference (the GMR's, or fused)
  std::vector<std::unique_ptr<hsmm::Gmr>> gmr_;  // per task (null without a pose model)
  std::vector<hsmm::GmrResult> result_;
  struct Cache {
    bool valid = false;
    std::uint64_t generation = 0;
    Vector7d x = Vector7d::Zero();
  };
  std::vector<Cache> cache_;  // per task: the input of the result in result_
};

}  // namespace

PolicyRegistration SharedPolicyRegistration() {
  return RegisterPolicy<SharedPolicy>(
      "sc", "shared control: GMR on the operator's pose fused over frames, LQR with Q = Σ̂⁻¹");
}

}  // namespace teleassist::assist
