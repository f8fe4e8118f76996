#pragma once
/// @file
/// Explicit-duration HSMM forward variables (paper Sec. II-D, Eq. 10). Two different quantities
/// carry that name in the literature; both are here, named by what they are:
///
/// 1. SegmentEndForward(): α_t(i) = P(ξ_1..t, a segment of state i ends at t), the paper's Eq. (10)
///    (with its initial term written out), in O(T·s_max·K²) with running window products of the
///    emissions, computed in the log domain;
/// 2. OccupancyFilter: P(state i at t | ξ_1..t) by filtering on the remaining-duration lattice
///    (Yu & Kobayashi 2003), O(K·s_max + K²) per step, streaming, no allocation per step, rescaled
///    every step by max_i log b_i so 14-D emissions (log b ≈ −1400) never underflow to a uniform
///    belief; Σ log r_t is kept as the log-likelihood.
///
/// Durations are right-truncated at s_max: p_i(s) = N(s | μ_i^S, σ_i^S²) on s = 1..s_max,
/// normalised. A state with no successor (an all-zero row of a_ij, the end of a left-right model)
/// is treated as absorbing: when its segment ends, a new segment of the same state begins.

#include <Eigen/Core>

#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

class AdaptedModel;

/// p_i(s) for s = 1..s_max: K × s_max, entry (i, s−1); every row sums to 1.
/// @throws std::invalid_argument when s_max < 1 or the duration vectors do not have K entries.
Eigen::MatrixXd DurationPmf(const TpHsmm& model);

/// The transition matrix the forward variables use: a_ij, with every all-zero row (no successor)
/// replaced by a self-transition e_i (see the file comment). K×K, every row sums to 1.
Eigen::MatrixXd EffectiveTransition(const TpHsmm& model);

/// Result of SegmentEndForward for T observations.
struct SegmentEndForwardResult {
  /// log α_t(i) = log P(ξ_1..t, a segment of state i ends at t): K×T, column t−1.
  Eigen::MatrixXd log_alpha;
  /// log P(ξ_1..t): T, from the same recursion with survival instead of duration probabilities.
  Eigen::VectorXd log_likelihood;
};

/// Eq. (10): α_t(i) = Σ_{s=1}^{min(t, s_max)} u_{t−s+1}(i) p_i(s) Π_{c=t−s+1}^{t} b_i(ξ_c), with
/// the segment-entry term u_1(i) = Π_i and u_τ(i) = Σ_j α_{τ−1}(j) a_ji for τ > 1.
/// @param log_emission log b_i(ξ_t): K×T. @param initial Π (K); pass model.initial for the usual
/// one.
/// @throws std::invalid_argument on sizes.
SegmentEndForwardResult SegmentEndForward(const TpHsmm& model,
                                          const Eigen::Ref<const Eigen::MatrixXd>& log_emission,
                                          const Eigen::Ref<const Eigen::VectorXd>& initial);

/// What a filter step did with its observation.
enum class FilterStatus {
  kOk,
  kInvalidObservation,  ///< a log-emission was NaN or +∞: the step only predicted
  kNoSupport,           ///< no state could have produced the observation: the step only predicted
};

/// Online recognition: P(state i at t | ξ_1..t) on the remaining-duration lattice
/// F_t(i, d) = P(state i at t with d steps left including t | ξ_1..t), d = 1..s_max.
///
/// Prediction: F(i, d) ← F(i, d+1) + p_i(d) Σ_j F(j, 1) a_ji; update: F(i, d) ∝ F(i, d) b_i(ξ_t).
class OccupancyFilter {
 public:
  /// Allocates the lattice and precomputes p_i(s). @pre the model outlives the filter.
  /// @throws std::invalid_argument from ValidateModel().
  explicit OccupancyFilter(const TpHsmm& model);

  /// First observation, with the model's initial distribution Π: F(i, d) ∝ Π_i p_i(d) b_i(ξ_1).
  /// @param log_emission log b_i(ξ_1) (K).
  FilterStatus Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  /// Same with another prior over the state (K, non-negative, not all zero), e.g. the mixing
  /// weights when the task is joined midway.
  FilterStatus Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission,
                     const Eigen::Ref<const Eigen::VectorXd>& prior);
  /// Next observation. No allocation.
  FilterStatus Step(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  /// A step without an observation (emission = 1), as used for planning. No allocation.
  void Predict();

  /// Conveniences that evaluate the emissions of `adapted` at ξ (D) first.
  FilterStatus Reset(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi);
  FilterStatus Step(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi);

  /// P(state i at t | ξ_1..t) (K, sums to 1).
  const Eigen::VectorXd& occupancy() const { return occupancy_; }
  /// P(a segment of state i ends at t | ξ_1..t) = α_t(i) / P(ξ_1..t) (K).
  Eigen::MatrixXd::ConstColXpr segment_end() const { return lattice_.col(0); }
  /// F_t (K × s_max), column d−1 = d steps left.
  const Eigen::MatrixXd& lattice() const { return lattice_; }
  /// Σ_t log r_t = log P(ξ_1..t) (observed steps only).
  double log_likelihood() const { return log_likelihood_; }
  /// argmax_i occupancy (the first on ties).
  int MostLikelyState() const;
  /// Observations and predictions since Reset (Reset counts as 1).
  int steps() const { return steps_; }

  /// Overwrites the lattice (K × s_max, non-negative, normalised here); for the planner.
  void SetLattice(const Eigen::Ref<const Eigen::MatrixXd>& lattice);

 private:
  void PredictLattice();
  FilterStatus Update(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  void Normalize();

  const TpHsmm& model_;
  Eigen::MatrixXd pmf_;         // K × s_max
  Eigen::MatrixXd transition_;  // effective a_ij
  Eigen::MatrixXd lattice_, next_;
  Eigen::VectorXd occupancy_, entry_, weight_, emission_;
  double log_likelihood_ = 0.0;
  int steps_ = 0;
};

}  // namespace teleassist::hsmm
