#include "teleassist/hsmm/plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/task_frame.hpp"

namespace teleassist::hsmm {
namespace {

/// Mass entering a state below this (of a total of 1) is not propagated: it changes no argmax of
/// Eq. (11) and no occupancy by more than 1e-18 per step, below the round-off of the occupancies
/// that matter (ε ≈ 2.2e-16 of values of order one). In a left-right model it keeps the sums to
/// the states the mass is passing through instead of all K.
constexpr double kNegligibleMass = 1e-18;

}  // namespace

Planner::Planner(const AdaptedModel& adapted, int horizon)
    : adapted_(&adapted),
      model_(&adapted.model()),
      horizon_(horizon),
      reversed_pmf_(DurationPmf(*model_).rowwise().reverse()),
      transition_(EffectiveTransition(*model_)),
      start_(model_->num_states, model_->s_max),
      entries_(RowMajor::Zero(model_->num_states, std::max(horizon, 1))),
      first_(model_->num_states),
      last_(model_->num_states),
      occupancy_(model_->num_states),
      ended_(model_->num_states),
      entry_(model_->num_states),
      log_b_(model_->num_states) {
  if (horizon < 1) {
    throw std::invalid_argument("Planner(): horizon is " + std::to_string(horizon) +
                                ", expected >= 1");
  }
  for (int j = 0; j < transition_.rows(); ++j) {
    for (int i = 0; i < transition_.cols(); ++i) {
      if (transition_(j, i) != 0.0) transitions_.push_back({j, i, transition_(j, i)});
    }
  }
}

PlanResult Planner::MakeResult() const {
  const int K = model_->num_states, dout = model_->output_dim();
  PlanResult r;
  r.states = Eigen::VectorXi::Zero(horizon_);
  r.occupancy = Eigen::MatrixXd::Zero(K, horizon_);
  r.means = Eigen::MatrixXd::Zero(horizon_, dout);
  r.covariances.assign(horizon_, Eigen::MatrixXd::Zero(dout, dout));
  r.dt_s = model_->dt;
  return r;
}

bool Planner::SizesMatch(const PlanResult& r) const {
  const int K = model_->num_states, dout = model_->output_dim();
  return r.states.size() == horizon_ && r.occupancy.rows() == K && r.occupancy.cols() == horizon_ &&
         r.means.rows() == horizon_ && r.means.cols() == dout &&
         static_cast<int>(r.covariances.size()) == horizon_;
}

core::Status Planner::Step(const Eigen::Ref<const Eigen::VectorXd>& xi, PlanResult* result) {
  if (xi.size() != model_->dim || !SizesMatch(*result)) return core::Status::kSizeMismatch;
  if (!adapted_->valid()) return core::Status::kNotReset;
  const int K = model_->num_states;
  // the paper's initialisation: α_{t_o, i} ∝ π_i N(ξ_{t_o} | μ̃_i, Σ̃_i), each state just entered
  adapted_->LogEmission(xi, log_b_);
  core::Status status = core::Status::kOk;
  double m = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < K; ++i) {
    if (model_->mixing(i) > 0.0 && log_b_(i) > m) m = log_b_(i);
  }
  if (std::isnan(m) || !std::isfinite(m)) {
    status = core::Status::kNoSupport;
    occupancy_ = model_->mixing;
  } else {
    for (int i = 0; i < K; ++i) occupancy_(i) = model_->mixing(i) * std::exp(log_b_(i) - m);
  }
  occupancy_ /= occupancy_.sum();
  for (int i = 0; i < K; ++i) start_.row(i) = occupancy_(i) * reversed_pmf_.row(i).reverse();
  result->start_offset_s = 0.0;
  Propagate(result);
  return status;
}

core::Status Planner::Step(const OccupancyFilter& belief, PlanResult* result) {
  if (!SizesMatch(*result) || belief.lattice().rows() != start_.rows() ||
      belief.lattice().cols() != start_.cols()) {
    return core::Status::kSizeMismatch;
  }
  if (!belief.is_reset() || !adapted_->valid()) return core::Status::kNotReset;
  start_ = belief.lattice();
  occupancy_ = belief.occupancy();
  result->start_offset_s = belief.since_grid_s();
  Propagate(result);
  return core::Status::kOk;
}

void Planner::Propagate(PlanResult* result) {
  const int K = model_->num_states, smax = model_->s_max;
  const int dout = model_->output_dim();
  const bool pose_out = dout == kPoseDim;
  result->dt_s = model_->dt;
  first_.setConstant(-1);
  last_.setConstant(-1);
  Eigen::Vector4d previous = Eigen::Vector4d::Zero();
  for (int t = 0; t < horizon_; ++t) {
    if (t > 0) {
      // Eq. (10) with emission 1 after t_o: e_t(i) = F_0(i, t) + Σ_τ u_τ(i) p_i(t − τ), over the
      // entries with 1 ≤ t − τ ≤ s_max (p_i(t − τ) is reversed_pmf_(i, s_max − t + τ))
      for (int i = 0; i < K; ++i) {
        double e = t <= smax ? start_(i, t - 1) : 0.0;
        const int lo = std::max(first_(i), t - smax), hi = std::min(last_(i), t - 1);
        if (first_(i) >= 0 && lo <= hi) {
          const int n = hi - lo + 1;
          e += entries_.row(i).segment(lo, n).dot(reversed_pmf_.row(i).segment(smax - t + lo, n));
        }
        ended_(i) = e;
      }
      // the mass ending a segment enters the successors: u_t(i) = Σ_j a_ji e_t(j), over the
      // transitions that exist (one or two per state in a left-right model)
      entry_.setZero();
      for (const Transition& a : transitions_) entry_(a.to) += a.probability * ended_(a.from);
      for (int i = 0; i < K; ++i) {
        if (entry_(i) < kNegligibleMass) {
          entries_(i, t) = 0.0;
          occupancy_(i) -= ended_(i);
          continue;
        }
        entries_(i, t) = entry_(i);
        if (first_(i) < 0) first_(i) = t;
        last_(i) = t;
        occupancy_(i) += entry_(i) - ended_(i);
      }
    }
    Eigen::Index z = 0;
    occupancy_.maxCoeff(&z);
    const Eigen::VectorXd& mu = adapted_->mean(static_cast<int>(z));
    // Eq. (11): z_t = argmax, μ̂_t = μ̃^O_{z_t}, Σ̂_t = Σ̃^O_{z_t}
    result->states(t) = static_cast<int>(z);
    result->occupancy.col(t) = occupancy_;
    result->means.row(t) = mu.tail(dout).transpose();
    if (pose_out) {
      Eigen::Map<Eigen::Matrix<double, kPoseDim, kPoseDim>>(result->covariances[t].data()) =
          adapted_->covariance(static_cast<int>(z)).bottomRightCorner<kPoseDim, kPoseDim>();
    } else {
      result->covariances[t] =
          adapted_->covariance(static_cast<int>(z)).bottomRightCorner(dout, dout);
    }
    if (pose_out) {
      Eigen::Vector4d q = mu.tail<4>();
      const double n = q.norm();
      if (n > 0.0) {
        q /= n;
        q = previous.squaredNorm() > 0.0 ? core::QuatSameHemisphere(q, previous)
                                         : core::QuatCanonical(q);
        result->means.block<1, 4>(t, 3) = q.transpose();
        previous = q;
      }
    }
  }
}

}  // namespace teleassist::hsmm
