#pragma once
/// @file
/// Planning for autonomous control (paper Sec. II-D.2, Eq. 10–11): the belief over the state at the
/// switching time t_o is propagated with the transitions and durations only (emission = 1), the
/// most likely state z_t = argmax_i P(i at t) is taken at every step, and the stepwise reference is
/// the output part of that state's adapted Gaussian: μ̂_t = μ̃^O_{z_t}, Σ̂_t = Σ̃^O_{z_t} (Eq. 11).
///
/// Propagation runs on the remaining-duration lattice of OccupancyFilter, so z_t is the most likely
/// state at t (not the most likely state to end a segment at t).

#include <Eigen/Core>
#include <vector>

#include "teleassist/hsmm/forward.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

class AdaptedModel;

/// A stepwise reference of T steps; row k is time t_o + k (row 0 the recognised current state).
struct PlanResult {
  Eigen::VectorXi states;                    ///< z_t (T)
  Eigen::MatrixXd occupancy;                 ///< P(i at t) (K × T)
  Eigen::MatrixXd means;                     ///< μ̂_t (T × D_out), quaternion renormalised
  std::vector<Eigen::MatrixXd> covariances;  ///< Σ̂_t (T of D_out × D_out)
};

/// Preallocated planner for a fixed horizon.
class Planner {
 public:
  /// @param horizon T ≥ 1. @pre the model outlives the planner.
  /// @throws std::invalid_argument on a bad horizon or model.
  Planner(const TpHsmm& model, int horizon);

  /// A result of the right sizes.
  PlanResult MakeResult() const;
  /// Plans from one observation ξ_{t_o} (D, see AugmentedObservation): the belief is
  /// π_i N(ξ_{t_o} | μ̃_i, Σ̃_i) normalised (π the mixing weights, as in the paper), and each state
  /// is taken as just entered (its whole duration ahead). No allocation after MakeResult().
  void Plan(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi,
            PlanResult* result);
  /// Plans from the current lattice of an online filter, which knows how long the current state
  /// has lasted.
  void Plan(const AdaptedModel& adapted, const OccupancyFilter& filter, PlanResult* result);

  int horizon() const { return horizon_; }

 private:
  void Propagate(const AdaptedModel& adapted, PlanResult* result);

  const TpHsmm& model_;
  int horizon_;
  OccupancyFilter filter_;
  Eigen::VectorXd log_b_, prior_;
};

}  // namespace teleassist::hsmm
