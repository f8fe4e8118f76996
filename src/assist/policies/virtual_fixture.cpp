// Virtual-fixture control (VFC, paper Sec. III, Eq. 12): the task's phase model (D_in = 1, the
// logistic phase s ∈ [0, 1] of `teleassist learn --phase`) gives the path by GMR on s,
// N(μ̂_s, Σ̂_s), and its tangent J_s = dμ̂/ds (Gmr::StepPhase). The operator's command pose ξ^x and
// its rate ξ̇^x pull the phase along the path like a cart on a rail (PhaseDynamics: spring K_σ,
// damper B_σ, |ṡ| ≤ max_rate, s clamped to [0, 1]); the remote arm tracks the path's pose at the
// phase, with the LQR's Q = Σ̂_s⁻¹ and the path's twist J_s ṡ as feed-forward. An operator moving
// against the path drives the cart backwards, as the paper observed.
//
// Per tick: GMR at the current s (cached from the previous tick's output) → ξ^x = the command in
// the model's site, its quaternion in μ̂_s's hemisphere, ξ̇^x = [v; ½ [0; ω] ⊗ q] → Eq. (12) over
// the tick (phase_dynamics.hpp) → GMR at the new s → the reference. One GMR query per tick in the
// steady state.
//
// Where the phase starts (option `start`): `search` (default) takes, whenever the mode becomes
// active, the s on a grid of kSearchPoints (refined around the best) whose μ̂_s is nearest the
// command in W's metric, so a switch into VFC does not jump; a path that passes the same pose
// twice gives the earlier phase on a tie. `keep` resumes at the last phase (0 at the start).
// Before the first operator packet the command is the arm's own pose; the search is redone once
// the first packet arrives. While the engine falls back to direct control (the command outside
// the pose model's support) the policy is not stepped and the phase waits where it was; searching
// again after such a gap was tried and made the valve trials slower (32.4–32.5 s → 42–55 s over
// seeds 1–3, orientation weight 1, the operator before commit 0128e72): the correcting
// operator's hand then often matches a later part of the path in orientation, and the phase
// jumped ahead.
//
// Orientation weight. The valve's phase model is a product over the two valve frames fused over
// six demonstrations with different grips along the approach; its orientation at a phase is not
// the one the operator uses for this valve angle. With the quaternion entries weighted like the
// positions (w = 1) the spring term balances the operator's position lead against that
// orientation mismatch and the phase stalls (at s = 0.17 of the 90° valve, the hand 30 cm
// ahead): 0 of 6 seeds grasped the handle in 60 s (w = 0.1: 0/6; 0.01: 3/6; 0: 5/6 grasped, 4/6
// turned the valve from 90° to about 20°, where the path ends). Hence the default w = 0.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "teleassist/assist/phase_dynamics.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/gmr.hpp"

namespace teleassist::assist {
namespace {

class VirtualFixturePolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    PhaseDynamicsOptions dynamics;
    /// W = diag(1, 1, 1, w, w, w, w): weight of the quaternion entries against the positions (m²
    /// per unit of quaternion²) in Eq. (12) and in the start search. 1 is Eq. (12) with scalar
    /// gains; the default 0 lets positions alone drive the phase (file comment: on the valve the
    /// fused path's orientation disagrees with the operator's along the approach and holds the
    /// phase back). A path stretch that only rotates then holds s (PhaseDynamics::held): give
    /// such paths a w > 0.
    double orientation_weight = 0.0;
    bool search = true;  ///< start: search the phase that explains the command, else keep the last

    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"K_sigma", "B_sigma", "max_rate", "orientation_weight", "start"});
      const auto non_negative = [&](const char* key, double fallback) {
        const double v = section->GetDouble(key, fallback);
        if (!(v >= 0.0) || !std::isfinite(v)) section->Child(key).Fail("must be >= 0");
        return v;
      };
      o.dynamics.K_sigma = non_negative("K_sigma", o.dynamics.K_sigma);
      o.dynamics.B_sigma = section->GetDouble("B_sigma", o.dynamics.B_sigma);
      if (!(o.dynamics.B_sigma > 0.0) || !std::isfinite(o.dynamics.B_sigma)) {
        section->Child("B_sigma").Fail("must be > 0");
      }
      o.dynamics.max_rate = non_negative("max_rate", o.dynamics.max_rate);
      o.orientation_weight = non_negative("orientation_weight", o.orientation_weight);
      const std::string start = section->GetString("start", "search");
      if (start != "search" && start != "keep") {
        section->Child("start").Fail("expected search or keep, got '" + start + "'");
      }
      o.search = start == "search";
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Number("K_sigma", dynamics.K_sigma,
               "stiffness of the fixture (Eq. 12); with B_sigma its time constant B/K (s)");
      w.Number("B_sigma", dynamics.B_sigma, "damping of the fixture (Eq. 12), > 0");
      w.Number("max_rate", dynamics.max_rate, "|ds/dt| at most this (1/s; s runs 0..1)");
      w.Number("orientation_weight", orientation_weight,
               "weight of the quaternion entries against the positions (m² per unit²; 1: "
               "scalar gains on all 7 entries, 0: positions alone drive the phase)");
      w.String("start", search ? "search" : "keep",
               "phase at a switch into vfc: search (nearest to the command) or keep (the last)");
    }
  };

  VirtualFixturePolicy(const PolicyContext& context, const Options& options) : options_(options) {
    weight_ << 1.0, 1.0, 1.0, Eigen::Vector4d::Constant(options.orientation_weight);
    bool any = false;
    for (TaskModel* task : context.tasks) {
      fixtures_.emplace_back(options.dynamics);
      Fixture& f = fixtures_.back();
      if (!task->phase_model) continue;
      f.gmr = std::make_unique<hsmm::Gmr>(*task->adapted_phase);
      f.result = f.gmr->MakeResult();
      any = true;
    }
    if (!any) {
      throw std::invalid_argument(
          "virtual fixtures need a phase model (assistance.models[].phase_model)");
    }
  }

  core::Status Activate(const PolicyInput& in) override {
    for (Fixture& f : fixtures_) f.start = options_.search ? Start::kSearch : Start::kDone;
    if (in.task == nullptr) return core::Status::kOk;
    Fixture& f = fixtures_[static_cast<std::size_t>(in.task_index)];
    if (!f.gmr) return core::Status::kOk;
    return StartPhase(in, &f);
  }

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    Fixture& f = fixtures_[static_cast<std::size_t>(in.task_index)];
    if (!f.gmr) return core::Status::kNoSupport;
    core::Status status = StartPhase(in, &f);
    if (status != core::Status::kOk) return status;
    status = PathAt(f.dynamics.s(), &f);
    if (status != core::Status::kOk) return status;

    // ξ^x and ξ̇^x: the command at the model's site, quaternion in μ̂_s's hemisphere
    const core::Pose& offset = in.task->site_offset;
    Vector7d x = PoseTimes(in.command.X, offset);
    const Eigen::Vector3d omega = in.command.V.tail<3>();
    Vector7d x_dot;
    x_dot.head<3>() =
        in.command.V.head<3>() + omega.cross(core::QuatToRotation(in.command.X.q) * offset.p);
    if (x.tail<4>().dot(f.result.mean.tail<4>()) < 0.0) x.tail<4>() *= -1.0;
    x_dot.tail<4>() = 0.5 * core::QuatMultiply(core::Quat4(0.0, omega(0), omega(1), omega(2)),
                                               core::Quat4(x.tail<4>()));
    if (in.command.valid) {
      // Eq. (12) over the tick; a command that is not finite holds the phase (rate 0)
      f.dynamics.Step(f.result.mean, f.result.jacobian.col(0), x, x_dot, weight_, in.dt);
      status = PathAt(f.dynamics.s(), &f);
      if (status != core::Status::kOk) return status;
    }
    const double rate = in.command.valid ? f.dynamics.rate() : 0.0;

    // the path's pose at s, its covariance and twist J_s ṡ = [ṗ; 2 vec(q̇ ⊗ q*)]
    out->kind = ReferenceKind::kPose;
    out->mu = f.result.mean;
    out->Sigma = f.result.covariance;
    const Vector7d mu_dot = f.result.jacobian.col(0) * rate;
    const core::Quat4 q = out->mu.tail<4>();
    out->V_ff.head<3>() = mu_dot.head<3>();
    out->V_ff.tail<3>() =
        2.0 * core::QuatMultiply(core::Quat4(mu_dot.tail<4>()), core::QuatConjugate(q)).tail<3>();
    if (!IsIdentity(offset)) {
      // back to the tracked site: X_tracked = X_model ⊗ offset⁻¹, v_tracked = v + ω × (R r)
      core::Pose inverse;
      inverse.q = core::QuatConjugate(offset.q);
      inverse.p = -(core::QuatToRotation(inverse.q) * offset.p);
      const Eigen::Vector3d arm = core::QuatToRotation(q) * inverse.p;
      out->mu = PoseTimes(core::Pose::FromVector(out->mu), inverse);
      out->V_ff.head<3>() += out->V_ff.tail<3>().cross(arm);
    }
    out->gripper = -1;
    out->phase = f.dynamics.s();
    out->alpha = std::numeric_limits<double>::quiet_NaN();
    return core::Status::kOk;
  }

 private:
  /// Grid of the start search over s ∈ [0, 1] (spacing 0.01), then as many points over ± one
  /// spacing around the best (spacing 0.0002): the phase to well below the path's resolution.
  static constexpr int kSearchPoints = 101;

  enum class Start { kSearch, kSearchOnFirstPacket, kDone };

  struct Fixture {
    explicit Fixture(const PhaseDynamicsOptions& o) : dynamics(o) {}
    std::unique_ptr<hsmm::Gmr> gmr;  // null: the task has no phase model
    hsmm::GmrResult result;          // GMR at result_s (valid when cached)
    PhaseDynamics dynamics;
    double result_s = std::numeric_limits<double>::quiet_NaN();
    std::uint64_t result_generation = 0;
    Start start = Start::kSearch;
  };

  // GMR on the phase model at s, unless the cache already holds it
  core::Status PathAt(double s, Fixture* f) const {
    if (f->result.valid && f->result_s == s &&
        f->result_generation == f->gmr->adapted().generation()) {
      return core::Status::kOk;
    }
    f->result_s = std::numeric_limits<double>::quiet_NaN();
    const core::Status status = f->gmr->StepPhase(s, &f->result);
    if (status != core::Status::kOk) return status;
    f->result_s = s;
    f->result_generation = f->gmr->adapted().generation();
    return core::Status::kOk;
  }

  // the search of the file comment, when due
  core::Status StartPhase(const PolicyInput& in, Fixture* f) const {
    const bool due =
        f->start == Start::kSearch || (f->start == Start::kSearchOnFirstPacket && in.command.valid);
    if (!due) return core::Status::kOk;
    const Vector7d x = PoseTimes(in.command.X, in.task->site_offset);
    f->gmr->set_compute_jacobian(false);
    double best_s = 0.0, best = std::numeric_limits<double>::infinity();
    core::Status status = core::Status::kOk;
    const auto try_at = [&](double s) {
      if (status != core::Status::kOk) return;
      status = f->gmr->StepPhase(s, &f->result);
      if (status != core::Status::kOk) return;
      const Vector7d& mu = f->result.mean;
      const double flip = x.tail<4>().dot(mu.tail<4>()) < 0.0 ? -1.0 : 1.0;
      const double d =
          (x.head<3>() - mu.head<3>()).squaredNorm() +
          options_.orientation_weight * (flip * x.tail<4>() - mu.tail<4>()).squaredNorm();
      if (d < best) {
        best = d;
        best_s = s;
      }
    };
    const double h = 1.0 / (kSearchPoints - 1);
    for (int i = 0; i < kSearchPoints; ++i) try_at(i * h);
    const double center = best_s;
    for (int i = 0; i < kSearchPoints; ++i) {
      const double s = center - h + 2.0 * h * i / (kSearchPoints - 1);
      if (s >= 0.0 && s <= 1.0) try_at(s);
    }
    f->gmr->set_compute_jacobian(true);
    f->result.valid = false;  // computed without the Jacobian
    if (status != core::Status::kOk) return status;
    f->dynamics.Reset(best_s);
    f->start = in.command.valid ? Start::kDone : Start::kSearchOnFirstPacket;
    return core::Status::kOk;
  }

  Options options_;
  Vector7d weight_;
  std::vector<Fixture> fixtures_;  // per task
};

}  // namespace

PolicyRegistration VirtualFixturePolicyRegistration() {
  return RegisterPolicy<VirtualFixturePolicy>(
      "vfc", "virtual fixtures: the operator pulls a phase along the learned path (Eq. 12)");
}

}  // namespace teleassist::assist
