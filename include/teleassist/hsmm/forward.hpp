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

#include "teleassist/core/status.hpp"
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

/// One control tick of the online filter: the log-emissions of the current observation and the
/// time since the previous tick (see OccupancyFilter, "time base").
struct FilterInput {
  Eigen::VectorXd log_emission;  ///< log b_i(ξ_t) (K), e.g. from AdaptedModel::LogEmission
  double elapsed_s = 0.0;        ///< time since the previous Step() or Reset() (s, >= 0)
};

/// What a tick did: the belief after it and how far the model grid advanced.
struct FilterOutput {
  Eigen::VectorXd occupancy;    ///< P(state i | ξ on the grid so far) (K, sums to 1)
  int state = 0;                ///< argmax_i occupancy
  int grid_steps = 0;           ///< model steps (Δt) taken by this tick (0 between grid points)
  double since_grid_s = 0.0;    ///< time since the last grid point, in [0, Δt)
  double log_likelihood = 0.0;  ///< log P(ξ at the grid points so far)
};

/// Online recognition: P(state i at t | ξ_1..t) on the remaining-duration lattice
/// F_t(i, d) = P(state i at t with d steps left including t | ξ_1..t), d = 1..s_max.
///
/// Prediction: F(i, d) ← F(i, d+1) + p_i(d) Σ_j F(j, 1) a_ji; update: F(i, d) ∝ F(i, d) b_i(ξ_t).
///
/// Time base: durations count steps of the model's Δt (TpHsmm::dt, 0.1 s for the valve data). The
/// tick interface Step(FilterInput, FilterOutput*) accumulates elapsed time and decimates onto that
/// grid: a tick that crosses n ≥ 1 grid points predicts n − 1 steps without an observation and one
/// step with the tick's observation; a tick between grid points only holds the belief. So a
/// stream sampled at 1 kHz and the same stream at 10 Hz give the same belief (the observation used
/// at a grid point is the one of the tick that reaches it). GridStep() advances exactly one model
/// step, for callers that already run on the grid (learning, tests, the planner).
///
/// All methods after construction are no-throw and allocation-free; statuses: kOk; kSizeMismatch
/// (an input of the wrong size: nothing changed); kNotFinite (a NaN or +∞ log-emission, a negative
/// or non-finite prior, lattice or elapsed time: a step only predicts, a Reset or SetLattice
/// changes nothing); kNoSupport (no state could have produced the observation: the step only
/// predicted; for a prior or lattice: it sums to zero); kNotReset (Step before Reset).
class OccupancyFilter {
 public:
  /// Allocates the lattice and precomputes p_i(s). @pre the model outlives the filter (it cannot
  /// bind to a temporary). @throws std::invalid_argument from ValidateModel().
  explicit OccupancyFilter(const TpHsmm& model);
  explicit OccupancyFilter(const TpHsmm&& model) = delete;

  /// A FilterInput / FilterOutput of the right sizes.
  FilterInput MakeInput() const;
  FilterOutput MakeOutput() const;

  /// First observation, with the model's initial distribution Π: F(i, d) ∝ Π_i p_i(d) b_i(ξ_1).
  /// The grid starts here (time 0). @param log_emission log b_i(ξ_1) (K).
  core::Status Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  /// Same with another prior over the state (K, non-negative, finite, not all zero; normalised
  /// here), e.g. the mixing weights when the task is joined midway.
  core::Status Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission,
                     const Eigen::Ref<const Eigen::VectorXd>& prior);
  /// One control tick on the time base (class comment); fills `out` (from MakeOutput()).
  core::Status Step(const FilterInput& in, FilterOutput* out);
  /// Exactly one model step with an observation.
  core::Status GridStep(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  /// A model step without an observation (emission = 1), as used for planning.
  void Predict();

  /// Conveniences that evaluate the emissions of `adapted` at ξ (D) first (one grid step).
  core::Status Reset(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi);
  core::Status GridStep(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi);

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
  /// Grid steps since Reset (Reset counts as 1).
  int steps() const { return steps_; }
  /// Time since the last grid point (s), in [0, Δt).
  double since_grid_s() const { return since_grid_s_; }
  bool is_reset() const { return steps_ > 0; }

  /// Overwrites the lattice (K × s_max, non-negative, finite, not all zero; normalised here).
  core::Status SetLattice(const Eigen::Ref<const Eigen::MatrixXd>& lattice);

 private:
  void PredictLattice();
  core::Status Update(const Eigen::Ref<const Eigen::VectorXd>& log_emission);
  void Normalize();

  const TpHsmm* model_;
  Eigen::MatrixXd pmf_;         // K × s_max
  Eigen::MatrixXd transition_;  // effective a_ij
  Eigen::MatrixXd lattice_, next_;
  Eigen::VectorXd occupancy_, entry_, weight_, emission_;
  double log_likelihood_ = 0.0;
  double since_grid_s_ = 0.0;
  int steps_ = 0;
};

}  // namespace teleassist::hsmm
