#pragma once
/// @file
/// The phase dynamics of a virtual fixture (paper Sec. III, Eq. 12): the operator's pose ξ^x and
/// velocity ξ̇^x pull a "cart" along the learned path μ̂(s), s ∈ [0, 1], through a spring K_σ and
/// a damper B_σ,
///   ṡ = (J_sᵀ B_σ J_s)⁻¹ J_sᵀ (K_σ (ξ^x − μ̂_s) + B_σ ξ̇^x),   J_s = dμ̂/ds,
/// with |ṡ| ≤ max_rate and s clamped to [0, 1]. The gains here are scalars times one diagonal
/// weight W (K_σ = k W, B_σ = b W; W lets orientation entries count less than positions), so
///   ṡ = ṡ_ff + λ (s_p − s),   ṡ_ff = (JᵀWJ)⁻¹ JᵀW ξ̇^x,   λ = k / b,
///   s_p − s = (JᵀWJ)⁻¹ JᵀW (ξ^x − μ̂_s)   (the W-projection of the error onto the path's tangent):
/// a feed-forward rate (the operator's velocity projected onto the path) plus a relaxation with
/// rate λ towards where the operator's pose projects. Only the ratio k / b matters.
///
/// Discretisation over one tick of length Δt, with J_s, μ̂_s and ξ^x frozen at the tick's start
/// (their first-order expansion in s is exact for a straight path, μ̂(s) = a + b s):
///   Δs = ṡ_ff Δt + (s_p − s) (1 − e^{−λΔt})        (exponential Euler on the spring term),
/// then ṡ = Δs / Δt is limited to ±max_rate and s ← clamp(s + ṡ Δt, 0, 1). For a straight path
/// and an operator at rest, or moving at a constant velocity, this is the exact solution
/// s(t) = s_x(t) + (s(0) − s_x(0)) e^{−λt} (s_x the phase the operator's pose projects to) at every
/// tick, and it is stable for any λΔt (explicit Euler on the same equation diverges for λΔt > 2).
/// When J_sᵀ W J_s ≤ kJacobianFloor the path does not move with s here and s is held.
///
/// The spring's projection on the path. s_p above is the first-order (one Gauss–Newton step)
/// estimate of the phase whose path point is nearest the operator, exact for a straight path and
/// wrong where the path is not: on a dwell (the demonstrations pause, e.g. above the target before
/// the insertion, so the time-based phase spends 0.25 of its range at one pose) J_s is ~0 and of
/// arbitrary direction, and the operator's pull along the next stretch projects to nothing: the
/// cart stops at the dwell for good. Step(s_target, ...) takes the projection from the caller,
/// who finds the nearest point on the whole path (SampledPath::Nearest), and the feed-forward
/// with the path's tangent there; on a straight path both are the ones above.
#include <Eigen/Core>

#include "teleassist/core/status.hpp"

namespace teleassist::assist {

struct PhaseDynamicsOptions {
  double K_sigma = 10.0;  ///< stiffness k of K_σ = k W (1/s² per unit of ξ, relative to b)
  double B_sigma = 1.0;   ///< damping b of B_σ = b W; the fixture's time constant is b / k (s)
  double max_rate = 0.5;  ///< |ṡ| ≤ this (1/s)
};

/// The phase state of one virtual fixture. Sizes are the path's dimension (7 for a pose);
/// Step() takes caller-owned vectors and does not allocate.
class PhaseDynamics {
 public:
  /// J_sᵀ W J_s at or below this holds s: the path moves less than 1 µm over the whole phase
  /// (positions in m), so the error's projection on it is meaningless.
  static constexpr double kJacobianFloor = 1e-12;

  /// @throws std::invalid_argument when K_sigma or max_rate is negative, B_sigma is not > 0, or
  ///         one is not finite.
  explicit PhaseDynamics(const PhaseDynamicsOptions& options = {});

  /// Sets the phase (clamped to [0, 1]) and a zero rate.
  void Reset(double s);

  /// One tick of Eq. (12) (file comment). All vectors have the path's dimension n.
  /// @param mu μ̂_s, the path at the current phase
  /// @param J  dμ̂/ds at the current phase
  /// @param x  ξ^x, the operator's pose (quaternion already in μ̂_s's hemisphere)
  /// @param x_dot ξ̇^x
  /// @param weight W's diagonal (entries ≥ 0)
  /// @return kOk; kSizeMismatch (sizes differ); kNotFinite (an input or dt not finite, dt ≤ 0).
  ///         On an error s is unchanged and the rate is zero. No allocation, no throw.
  core::Status Step(const Eigen::Ref<const Eigen::VectorXd>& mu,
                    const Eigen::Ref<const Eigen::VectorXd>& J,
                    const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& x_dot,
                    const Eigen::Ref<const Eigen::VectorXd>& weight, double dt);

  /// One tick with the spring's projection given: ṡ = ṡ_ff + λ (s_target − s), ṡ_ff =
  /// (JᵀWJ)⁻¹ JᵀW ξ̇^x with J the path's tangent where the operator projects (0 when JᵀWJ ≤
  /// kJacobianFloor: the spring alone moves s), discretised, limited and clamped as above.
  /// @return kOk; kSizeMismatch; kNotFinite (s_target, an input or dt not finite, dt ≤ 0).
  core::Status Step(double s_target, const Eigen::Ref<const Eigen::VectorXd>& J,
                    const Eigen::Ref<const Eigen::VectorXd>& x_dot,
                    const Eigen::Ref<const Eigen::VectorXd>& weight, double dt);

  double s() const { return s_; }
  /// ṡ of the last Step (after the rate limit and the clamp: (s_new − s_old) / Δt).
  double rate() const { return rate_; }
  /// The last Step's rate before the limit and the clamp (Δs / Δt of the file comment).
  double unlimited_rate() const { return unlimited_rate_; }
  /// The last Step held s because J_sᵀ W J_s ≤ kJacobianFloor.
  bool held() const { return held_; }
  /// λ = K_σ / B_σ (1/s).
  double lambda() const { return lambda_; }
  const PhaseDynamicsOptions& options() const { return options_; }

 private:
  void Advance(double rate_ff, double s_target, double dt);

  PhaseDynamicsOptions options_;
  double lambda_ = 0.0;
  double s_ = 0.0, rate_ = 0.0, unlimited_rate_ = 0.0;
  bool held_ = false;
};

/// A path μ̂(s) sampled at N equally spaced phases s_i = i / (N − 1) (set by the caller, e.g.
/// from GMR when the task frames move), and the nearest point of its polyline to a pose: the
/// phase the operator's pose projects to, over the whole path rather than on the tangent at the
/// cart (file comment). Sizes are fixed at construction; Nearest() does not allocate.
class SampledPath {
 public:
  /// Local minima of the distance along the path (its branches near the pose) within this
  /// distance (W's metric, m) of the nearest count as equally near, and the one whose phase is
  /// nearest the hint wins: twice the operator's tremor (0.5 mm rms), so that on a dwell (many
  /// phases at one pose) or where the path passes a pose twice the cart stays on its branch
  /// instead of the tremor picking one. Along one branch the projection is exact.
  static constexpr double kTieDistance = 1e-3;

  /// @param dim the path's dimension (7 for a pose)
  /// @param samples N ≥ 2
  /// @param quaternion_offset entries [offset, offset + 4) are a quaternion (−1: none), compared
  ///        with the pose's in the same hemisphere
  /// @throws std::invalid_argument on dim < 1 or samples < 2
  SampledPath(int dim, int samples, int quaternion_offset = -1);

  int samples() const { return static_cast<int>(points_.cols()); }
  double spacing() const { return 1.0 / (samples() - 1); }
  /// Column i is μ̂(s_i); write all of them before Nearest(). Taking the points to write forgets
  /// the segments Nearest() remembered.
  Eigen::MatrixXd& points() {
    remembered_ = false;
    return points_;
  }
  const Eigen::MatrixXd& points() const { return points_; }

  struct Projection {
    double s = 0.0;           ///< phase of the nearest point
    double distance = 0.0;    ///< its W-distance to the pose
    Eigen::VectorXd tangent;  ///< dμ̂/ds there (the segment's chord)
  };
  /// A Projection with its tangent sized to the path (allocates; call once).
  Projection MakeProjection() const;

  /// The nearest point of the polyline to x (W-weighted distance, each segment projected
  /// exactly), with the tie rule of kTieDistance. The segments' projections depend on x, the
  /// weight and the points only: a call with x and the weight equal bit for bit to the previous
  /// successful call's, the points untouched since, reuses them (the command is new with every
  /// uplink packet, not every tick) and applies only the tie rule for the new hint.
  /// @return kOk; kSizeMismatch; kNotFinite (x, weight or the points not finite).
  core::Status Nearest(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& weight, double hint,
                       Projection* out);

 private:
  bool Remembers(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& weight) const;
  double Project(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& weight);
  core::Status Choose(double best, double hint, Projection* out) const;

  Eigen::MatrixXd points_;
  int quaternion_offset_ = -1;
  Eigen::VectorXd segment_s_, segment_distance_;  // per segment: its projection (scratch)
  Eigen::VectorXd x_flipped_;                     // scratch
  Eigen::VectorXi active_;                        // the entries with W > 0 (scratch)
  // the previous successful call's x and weight, the nearest squared distance, and whether the
  // segments above are still theirs
  Eigen::VectorXd remembered_x_, remembered_weight_;
  double remembered_best_ = 0.0;
  bool remembered_ = false;
};

}  // namespace teleassist::assist
