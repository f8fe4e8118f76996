#include "teleassist/hsmm/plan.hpp"

#include <stdexcept>
#include <string>

#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/task_frame.hpp"

namespace teleassist::hsmm {

Planner::Planner(const TpHsmm& model, int horizon)
    : model_(model),
      horizon_(horizon),
      filter_(model),
      log_b_(model.num_states),
      prior_(model.num_states) {
  if (horizon < 1) {
    throw std::invalid_argument("Planner(): horizon is " + std::to_string(horizon) +
                                ", expected >= 1");
  }
}

PlanResult Planner::MakeResult() const {
  const int K = model_.num_states, dout = model_.output_dim();
  PlanResult r;
  r.states = Eigen::VectorXi::Zero(horizon_);
  r.occupancy = Eigen::MatrixXd::Zero(K, horizon_);
  r.means = Eigen::MatrixXd::Zero(horizon_, dout);
  r.covariances.assign(horizon_, Eigen::MatrixXd::Zero(dout, dout));
  return r;
}

void Planner::Plan(const AdaptedModel& adapted, const Eigen::Ref<const Eigen::VectorXd>& xi,
                   PlanResult* result) {
  // the paper's initialisation: α_{t_o, i} ∝ π_i N(ξ_{t_o} | μ̃_i, Σ̃_i), each state just entered
  adapted.LogEmission(xi, log_b_);
  prior_ = model_.mixing;
  filter_.Reset(log_b_, prior_);
  Propagate(adapted, result);
}

void Planner::Plan(const AdaptedModel& adapted, const OccupancyFilter& filter, PlanResult* result) {
  filter_.SetLattice(filter.lattice());
  Propagate(adapted, result);
}

void Planner::Propagate(const AdaptedModel& adapted, PlanResult* result) {
  const int dout = model_.output_dim();
  const bool pose_out = dout == kPoseDim;
  Eigen::Vector4d previous = Eigen::Vector4d::Zero();
  for (int t = 0; t < horizon_; ++t) {
    // Eq. (10) with emission 1 after t_o
    if (t > 0) filter_.Predict();
    const int z = filter_.MostLikelyState();
    // Eq. (11): z_t = argmax, μ̂_t = μ̃^O_{z_t}, Σ̂_t = Σ̃^O_{z_t}
    result->states(t) = z;
    result->occupancy.col(t) = filter_.occupancy();
    result->means.row(t) = adapted.mean(z).tail(dout).transpose();
    result->covariances[t] = adapted.covariance(z).bottomRightCorner(dout, dout);
    if (pose_out) {
      Eigen::Vector4d q = result->means.block<1, 4>(t, 3).transpose();
      const double n = q.norm();
      if (n > 0.0) {
        q /= n;
        if (previous.squaredNorm() > 0.0 ? q.dot(previous) < 0.0 : q(0) < 0.0) q = -q;
        result->means.block<1, 4>(t, 3) = q.transpose();
        previous = q;
      }
    }
  }
}

}  // namespace teleassist::hsmm
