// Virtual-fixture control (VFC, paper Sec. III, Eq. 12): the task's phase model (D_in = 1, the
// logistic phase s ∈ [0, 1] of `teleassist learn --phase`) gives the path by GMR on s,
// N(μ̂_s, Σ̂_s), and its tangent J_s = dμ̂/ds (Gmr::StepPhase). The operator's command pose ξ^x and
// its rate ξ̇^x pull the phase along the path like a cart on a rail (PhaseDynamics: spring K_σ,
// damper B_σ, |ṡ| ≤ max_rate, s clamped to [0, 1]); the remote arm tracks the path's pose at the
// phase, with the LQR's Q = Σ̂_s⁻¹ and the path's twist J_s ṡ as feed-forward. An operator moving
// against the path drives the cart backwards, as the paper observed.
//
// Per tick: GMR at the current s (cached from the previous tick's output) → ξ^x = the command in
// the model's site, its quaternion in μ̂_s's hemisphere, ξ̇^x = [v; ½ [0; ω] ⊗ q] → the nearest
// point of the sampled path to ξ^x (SampledPath, resampled when the task frames move) → Eq. (12)
// over the tick with that projection as the spring's target and the path's tangent there for the
// feed-forward (phase_dynamics.hpp) → GMR at the new s → the reference. One GMR query per tick
// in the steady state. Why the projection on the whole path: Eq. (12)'s first-order projection on
// the tangent at s cannot cross a dwell of the path. The target's demonstrations pause above the
// target before the insertion, so its path stays within 1 mm over s = 0.65..0.85 (and rises
// 5 mm before it descends): the cart stopped at s = 0.75 while the operator inserted, 8 cm and
// then, correcting, up to 39 cm below it, on all of seeds 1–3. On a straight path both are the
// same (the tests' closed forms).
//
// Where the phase starts (option `start`): `search` (default) takes, whenever the mode becomes
// active, the phase of the path's point nearest the command (W's metric), so a switch into VFC
// does not jump; where the path passes the same pose twice, the earlier phase (the tie rule of
// SampledPath). `keep` resumes at the last phase (0 at the start).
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
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "teleassist/assist/phase_dynamics.hpp"
#include "teleassist/assist/policy_support.hpp"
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
    /// Fuse the path with the operator's command (file comment, "Operator"): the reference is the
    /// product N(μ̂_s, Σ̂_s) · N(ξ^x, Σ_dc), Σ_dc direct control's tracking covariance.
    bool fuse_operator = false;
    /// holding the object of a moving frame: the reference leads the hand on the object's joint
    /// by at most this (the operator's turn, as shared control's)
    double turn_lead_deg = 10.0;

    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"K_sigma", "B_sigma", "max_rate", "orientation_weight", "start",
                           "fuse_operator", "turn_lead_deg"});
      o.turn_lead_deg = section->GetDouble("turn_lead_deg", o.turn_lead_deg);
      if (!(o.turn_lead_deg > 0.0 && o.turn_lead_deg <= 90.0)) {
        section->Child("turn_lead_deg").Fail("must be in (0, 90]");
      }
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
      o.fuse_operator = section->GetBool("fuse_operator", o.fuse_operator);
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
      w.Bool("fuse_operator", fuse_operator,
             "reference: the path's Gaussian times the operator's (direct control's covariance)");
      w.Number("turn_lead_deg", turn_lead_deg,
               "holding: the reference leads the hand on the object's joint by at most this (deg)");
    }
  };

  VirtualFixturePolicy(const PolicyContext& context, const Options& options)
      : options_(options),
        operator_precision_(context.direct_covariance.inverse()),
        hold_covariance_(context.direct_covariance) {
    weight_ << 1.0, 1.0, 1.0, Eigen::Vector4d::Constant(options.orientation_weight);
    fixtures_ = PerTaskWorkspaces<Fixture>(
        context, ModelNeed::kPhase, "virtual fixtures need", [&](const TaskModel& task) {
          Fixture f(options.dynamics);
          hsmm::GmrOptions gmr_options;
          gmr_options.weighting = context.frame_weighting;
          f.gmr = std::make_unique<hsmm::Gmr>(*task.adapted_phase, gmr_options);
          f.result = f.gmr->MakeResult();
          hsmm::GmrOptions path_options = gmr_options;
          path_options.compute_jacobian = false;
          f.path_gmr = std::make_unique<hsmm::Gmr>(*task.adapted_phase, path_options);
          f.path_result = f.path_gmr->MakeResult();
          f.path = std::make_unique<SampledPath>(7, kPathSamples, 3);
          f.projection = f.path->MakeProjection();
          return f;
        });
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
    Vector7d x = ToModelSite(in.command.X, offset);
    const Eigen::Vector3d omega = in.command.V.tail<3>();
    Vector7d x_dot;
    x_dot.head<3>() = ToModelSiteTwist(in.command.X, in.command.V, offset).head<3>();
    if (x.tail<4>().dot(f.result.mean.tail<4>()) < 0.0) x.tail<4>() *= -1.0;
    x_dot.tail<4>() = 0.5 * core::QuatMultiply(core::Quat4(0.0, omega(0), omega(1), omega(2)),
                                               core::Quat4(x.tail<4>()));
    if (in.command.valid) {
      // Eq. (12) over the tick with the spring's projection the nearest point on the whole path
      // and the feed-forward with the tangent there (phase_dynamics.hpp); a command that is not
      // finite holds the phase (rate 0)
      status = SamplePath(&f);
      if (status != core::Status::kOk) return status;
      if (f.path->Nearest(x, weight_, f.dynamics.s(), &f.projection) == core::Status::kOk) {
        AlignTangent(f.result.mean, &f);
        f.dynamics.Step(f.projection.s, f.projection.tangent, x_dot, weight_, in.dt);
      }
      status = PathAt(f.dynamics.s(), &f);
      if (status != core::Status::kOk) return status;
    }
    const double rate = in.command.valid ? f.dynamics.rate() : 0.0;
    // holding the object of a moving frame: the operator's turn on its joint (policy.hpp)
    const bool was_held = held_;
    const HeldJoint joint =
        in.objects != nullptr ? FindHeldJoint(in.task->phase_frames, *in.objects) : HeldJoint{};
    held_ = joint.held && in.command.valid;
    if (held_) {
      turn_.Step(joint, in.arm->X_WE, in.command.X, !was_held, options_.turn_lead_deg * kDegree,
                 hold_covariance_, out);
      out->gripper = -1;
      out->phase = f.dynamics.s();
      out->alpha = std::numeric_limits<double>::quiet_NaN();
      return core::Status::kOk;
    }

    // the path's pose at s, its covariance and twist J_s ṡ = [ṗ; 2 vec(q̇ ⊗ q*)]
    out->kind = ReferenceKind::kPose;
    out->mu = f.result.mean;
    out->Sigma = f.result.covariance;
    Vector7d mu_dot = f.result.jacobian.col(0) * rate;
    if (options_.fuse_operator && in.command.valid) {
      // N(μ̂_s, Σ̂_s) · N(ξ^x, Σ_dc): Σ = (Σ̂_s⁻¹ + Σ_dc⁻¹)⁻¹, μ = A μ̂_s + (I − A) ξ^x with
      // A = Σ Σ̂_s⁻¹, and its rate A J_s ṡ + (I − A) ξ̇^x
      const Eigen::LLT<Matrix7d> path(f.result.covariance);
      if (path.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      const Matrix7d path_precision = path.solve(Matrix7d::Identity());
      const Eigen::LLT<Matrix7d> fused(path_precision + operator_precision_);
      if (fused.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
      out->Sigma = fused.solve(Matrix7d::Identity());
      const Matrix7d A = out->Sigma * path_precision;
      out->mu = A * f.result.mean + (Matrix7d::Identity() - A) * x;
      out->mu.tail<4>().normalize();
      mu_dot = A * mu_dot + (Matrix7d::Identity() - A) * x_dot;
    }
    const core::Quat4 q = out->mu.tail<4>();
    out->V_ff.head<3>() = mu_dot.head<3>();
    out->V_ff.tail<3>() =
        2.0 * core::QuatMultiply(core::Quat4(mu_dot.tail<4>()), core::QuatConjugate(q)).tail<3>();
    ToTrackedSite(offset, &out->mu, &out->V_ff);  // X_model ⊗ offset⁻¹, v + ω × (R r⁻¹)
    out->gripper = -1;
    out->phase = f.dynamics.s();
    out->alpha = std::numeric_limits<double>::quiet_NaN();
    return core::Status::kOk;
  }

 private:
  /// Samples of the path for the projection (spacing 0.002 in s; the valve's path moves at most
  /// 1.3 m per unit phase, so a chord is at most 2.6 mm and deviates from the path by well below
  /// that). Resampled when the task frames move (a new adaptation); 501 GMR queries, ~1 ms.
  static constexpr int kPathSamples = 501;

  enum class Start { kSearch, kSearchOnFirstPacket, kDone };

  struct Fixture {
    Fixture() = default;  // a task without a phase model (gmr null)
    explicit Fixture(const PhaseDynamicsOptions& o) : dynamics(o) {}
    std::unique_ptr<hsmm::Gmr> gmr;  // null: the task has no phase model
    hsmm::GmrResult result;          // GMR at result_s (valid when cached)
    PhaseDynamics dynamics;
    // the sampled path (its own GMR workspace, queried in phase order so that its quaternions
    // stay in one hemisphere) and the adaptation it was sampled on
    std::unique_ptr<hsmm::Gmr> path_gmr;
    hsmm::GmrResult path_result;
    std::unique_ptr<SampledPath> path;
    SampledPath::Projection projection;
    std::uint64_t path_generation = 0;
    bool path_valid = false;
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

  // the path sampled on the current adaptation, unless it already is
  core::Status SamplePath(Fixture* f) const {
    const std::uint64_t generation = f->path_gmr->adapted().generation();
    if (f->path_valid && f->path_generation == generation) return core::Status::kOk;
    f->path_valid = false;
    Eigen::MatrixXd& points = f->path->points();
    for (int i = 0; i < kPathSamples; ++i) {
      const core::Status status =
          f->path_gmr->StepPhase(static_cast<double>(i) / (kPathSamples - 1), &f->path_result);
      if (status != core::Status::kOk) return status;
      points.col(i) = f->path_result.mean;
    }
    f->path_generation = generation;
    f->path_valid = true;
    return core::Status::kOk;
  }

  // the projection's tangent with its quaternion entries in the hemisphere of `mu` (the
  // reference's, in which ξ̇^x is expressed)
  static void AlignTangent(const Vector7d& mu, Fixture* f) {
    const int i = static_cast<int>(std::lround(f->projection.s * (kPathSamples - 1)));
    const SampledPath& path = *f->path;  // read only: Nearest() keeps what it remembered
    if (path.points().col(i).tail<4>().dot(mu.tail<4>()) < 0.0) {
      f->projection.tangent.tail<4>() *= -1.0;
    }
  }

  // the search of the file comment, when due: the nearest point on the path, the earlier phase
  // on a tie
  core::Status StartPhase(const PolicyInput& in, Fixture* f) const {
    const bool due =
        f->start == Start::kSearch || (f->start == Start::kSearchOnFirstPacket && in.command.valid);
    if (!due) return core::Status::kOk;
    const Vector7d x = ToModelSite(in.command.X, in.task->site_offset);
    core::Status status = SamplePath(f);
    if (status != core::Status::kOk) return status;
    status = f->path->Nearest(x, weight_, 0.0, &f->projection);
    if (status != core::Status::kOk) return status;
    f->dynamics.Reset(f->projection.s);
    f->start = in.command.valid ? Start::kDone : Start::kSearchOnFirstPacket;
    return core::Status::kOk;
  }

  Options options_;
  Matrix7d operator_precision_;  // Σ_dc⁻¹
  Matrix7d hold_covariance_;     // Σ_dc: the held hand's reference on the joint
  HeldTurn turn_;
  bool held_ = false;
  static constexpr double kDegree = 3.14159265358979323846 / 180.0;
  Vector7d weight_;
  std::vector<Fixture> fixtures_;  // per task
};

}  // namespace

PolicyRegistration VirtualFixturePolicyRegistration() {
  return RegisterPolicy<VirtualFixturePolicy>(
      "vfc", "virtual fixtures: the operator pulls a phase along the learned path (Eq. 12)");
}

}  // namespace teleassist::assist
