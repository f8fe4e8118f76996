#pragma once
/// @file
/// Planning for autonomous control (paper Sec. II-D.2, Eq. 10–11): the belief over the state at the
/// switching time t_o is propagated with the transitions and durations only (emission = 1), the
/// most likely state z_t = argmax_i P(i at t) is taken at every step, and the stepwise reference is
/// the output part of that state's adapted Gaussian: μ̂_t = μ̃^O_{z_t}, Σ̂_t = Σ̃^O_{z_t} (Eq. 11).
///
/// Propagation starts from the remaining-duration lattice of OccupancyFilter, so z_t is the most
/// likely state at t (not the most likely state to end a segment at t). The duration-only forward
/// has structure the planner uses: mass is conserved (no renormalisation), and the occupancy
/// changes only by the mass that ends a segment and the mass that enters one,
/// P(i at t) = P(i at t−1) − e_t(i) + u_t(i), u_t = aᵀ e_t, where the mass ending at t is the
/// starting lattice's plus what entered d steps before with duration d:
/// e_t(i) = F_0(i, t) + Σ_{τ<t} u_τ(i) p_i(t − τ), one dot product per state over the steps
/// its entries span (not a K × s_max lattice update per step).
///
/// Time base: row k of a plan is time t_o + k·Δt on the model grid (Δt = TpHsmm::dt); the control
/// side resamples it onto its own grid.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "teleassist/core/status.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

class AdaptedModel;

/// A stepwise reference of T steps; row k is time t_o + k·dt_s (row 0 the recognised state).
struct PlanResult {
  Eigen::VectorXi states;                    ///< z_t (T)
  Eigen::MatrixXd occupancy;                 ///< P(i at t) (K × T)
  Eigen::MatrixXd means;                     ///< μ̂_t (T × D_out), quaternion renormalised
  std::vector<Eigen::MatrixXd> covariances;  ///< Σ̂_t (T of D_out × D_out)
  double dt_s = 0.0;                         ///< grid step of the rows (the model's Δt)
  /// How long before the call row 0 lies: the filter's time since its last grid point (0 when
  /// planned from an observation).
  double start_offset_s = 0.0;
};

/// Preallocated planner for a fixed horizon, a workspace of one adaptation (it reads the adapted
/// means and covariances at every Step, so a re-adaptation is picked up). Holds a pointer to
/// `adapted`: @pre it outlives the planner (cannot bind a temporary).
class Planner {
 public:
  /// @param horizon T ≥ 1. @throws std::invalid_argument on a bad horizon.
  Planner(const AdaptedModel& adapted, int horizon);
  Planner(const AdaptedModel&& adapted, int horizon) = delete;

  /// A result of the right sizes.
  PlanResult MakeResult() const;
  /// Plans from one observation ξ_{t_o} (D, see AugmentedObservation): the belief is
  /// π_i N(ξ_{t_o} | μ̃_i, Σ̃_i) normalised (π the mixing weights, as in the paper), and each state
  /// is taken as just entered (its whole duration ahead). No allocation, no throw.
  /// @return kOk; kSizeMismatch; kNotReset (the adapted model is invalid); kNoSupport (no state
  ///         explains ξ: the plan starts from π alone, a fallback).
  core::Status Step(const Eigen::Ref<const Eigen::VectorXd>& xi, PlanResult* result);
  /// Plans from the current lattice of an online filter, which knows how long the current state
  /// has lasted. @return kOk; kSizeMismatch; kNotReset (filter not reset or adaptation invalid).
  core::Status Step(const OccupancyFilter& belief, PlanResult* result);

  int horizon() const { return horizon_; }

 private:
  bool SizesMatch(const PlanResult& r) const;
  void Propagate(PlanResult* result);

  const AdaptedModel* adapted_;
  const TpHsmm* model_;
  int horizon_;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor reversed_pmf_;       // K × s_max: p_i(s_max − k) at column k, for the dot products
  Eigen::MatrixXd transition_;  // effective a_ij
  struct Transition {
    int from, to;
    double probability;
  };
  std::vector<Transition> transitions_;  // the non-zero a_ij, row by row
  RowMajor start_;                // F_0: K × s_max, mass in i ending d = k + 1 steps after t_o
  RowMajor entries_;              // u_τ(i): K × T (0 where negligible)
  Eigen::VectorXi first_, last_;  // per state, the first and last step with a stored entry
  Eigen::VectorXd occupancy_, ended_, entry_, log_b_;
};

}  // namespace teleassist::hsmm
