#include "teleassist/hsmm/forward.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "teleassist/gauss/logsumexp.hpp"
#include "teleassist/hsmm/adapt.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
/// A tick reaches a grid point when the accumulated time is within this fraction of Δt of it:
/// 1000 ticks of 1 ms sum to 1 s only up to ~1e-13 s of round-off, far below it.
constexpr double kGridTolerance = 1e-6;

using gauss::SafeLog;

}  // namespace

Eigen::MatrixXd DurationPmf(const TpHsmm& model) {
  const int K = model.num_states;
  if (model.s_max < 1) {
    throw std::invalid_argument("DurationPmf(): s_max is " + std::to_string(model.s_max) +
                                ", expected >= 1");
  }
  if (model.duration_mean.size() != K || model.duration_std.size() != K) {
    throw std::invalid_argument("DurationPmf(): duration_mean/duration_std have " +
                                std::to_string(model.duration_mean.size()) + "/" +
                                std::to_string(model.duration_std.size()) +
                                " entries, expected K = " + std::to_string(K));
  }
  Eigen::MatrixXd pmf(K, model.s_max);
  for (int i = 0; i < K; ++i) {
    const double mu = model.duration_mean(i), sd = model.duration_std(i);
    // log N(s | μ, σ²) up to a constant, shifted by its maximum over s before exponentiating
    Eigen::VectorXd logp(model.s_max);
    for (int s = 1; s <= model.s_max; ++s) {
      const double z = (s - mu) / sd;
      logp(s - 1) = -0.5 * z * z;
    }
    gauss::NormalizeLogWeights(logp);
    pmf.row(i) = logp.transpose();
  }
  return pmf;
}

Eigen::MatrixXd EffectiveTransition(const TpHsmm& model) {
  Eigen::MatrixXd a = model.transition;
  for (int i = 0; i < a.rows(); ++i) {
    const double s = a.row(i).sum();
    if (s > 0.0) {
      a.row(i) /= s;
    } else {
      a(i, i) = 1.0;  // no successor: absorbing
    }
  }
  return a;
}

SegmentEndForwardResult SegmentEndForward(const TpHsmm& model,
                                          const Eigen::Ref<const Eigen::MatrixXd>& log_emission,
                                          const Eigen::Ref<const Eigen::VectorXd>& initial) {
  const int K = model.num_states, T = static_cast<int>(log_emission.cols());
  if (log_emission.rows() != K || initial.size() != K) {
    throw std::invalid_argument(
        "SegmentEndForward(): log_emission is " + std::to_string(log_emission.rows()) + "x" +
        std::to_string(T) + " and initial has " + std::to_string(initial.size()) +
        " entries, expected K = " + std::to_string(K) + " rows and entries");
  }
  const int smax = model.s_max;
  const Eigen::MatrixXd pmf = DurationPmf(model);
  const Eigen::MatrixXd a = EffectiveTransition(model);
  // log p_i(s), log survival S_i(s) = log Σ_{s' >= s} p_i(s')
  Eigen::MatrixXd log_pmf(K, smax), log_surv(K, smax);
  for (int i = 0; i < K; ++i) {
    double tail = 0.0;
    for (int s = smax; s >= 1; --s) {
      tail += pmf(i, s - 1);
      log_pmf(i, s - 1) = SafeLog(pmf(i, s - 1));
      log_surv(i, s - 1) = SafeLog(tail);
    }
  }
  const double init_sum = initial.sum();
  Eigen::MatrixXd log_a(K, K);
  for (int r = 0; r < K; ++r)
    for (int c = 0; c < K; ++c) log_a(r, c) = SafeLog(a(r, c));

  SegmentEndForwardResult out;
  out.log_alpha.setConstant(K, T, kNegInf);
  out.log_likelihood.setConstant(T, kNegInf);
  // log u_τ(i): entry into state i at τ (column τ−1)
  Eigen::MatrixXd log_u(K, T);
  Eigen::VectorXd terms_end(smax), terms_surv(smax), tj(K);
  Eigen::VectorXd per_state(K);
  for (int t = 0; t < T; ++t) {
    // u_t: Π at the first step, otherwise Σ_j α_{t−1}(j) a_ji
    for (int i = 0; i < K; ++i) {
      if (t == 0) {
        log_u(i, 0) = SafeLog(initial(i) / init_sum);
      } else {
        for (int j = 0; j < K; ++j) tj(j) = out.log_alpha(j, t - 1) + log_a(j, i);
        log_u(i, t) = gauss::LogSumExp(tj);
      }
    }
    for (int i = 0; i < K; ++i) {
      // Eq. (10): the window Π_{c=t−s+1}^{t} b_i(ξ_c) grows by one factor per duration s
      const int n = std::min(t + 1, smax);
      double window = 0.0;
      for (int s = 1; s <= n; ++s) {
        const int start = t - s + 1;
        window += log_emission(i, start);
        terms_end(s - 1) = log_u(i, start) + log_pmf(i, s - 1) + window;
        terms_surv(s - 1) = log_u(i, start) + log_surv(i, s - 1) + window;
      }
      out.log_alpha(i, t) = gauss::LogSumExp(terms_end.head(n));
      per_state(i) = gauss::LogSumExp(terms_surv.head(n));
    }
    out.log_likelihood(t) = gauss::LogSumExp(per_state);
  }
  return out;
}

OccupancyFilter::OccupancyFilter(const TpHsmm& model)
    : model_(&model),
      pmf_(DurationPmf(model)),
      transition_(EffectiveTransition(model)),
      lattice_(Eigen::MatrixXd::Zero(model.num_states, model.s_max)),
      next_(Eigen::MatrixXd::Zero(model.num_states, model.s_max)),
      occupancy_(Eigen::VectorXd::Zero(model.num_states)),
      entry_(model.num_states),
      weight_(model.num_states),
      emission_(model.num_states) {
  ValidateModel(model);
}

FilterInput OccupancyFilter::MakeInput() const {
  FilterInput in;
  in.log_emission = Eigen::VectorXd::Zero(model_->num_states);
  return in;
}

FilterOutput OccupancyFilter::MakeOutput() const {
  FilterOutput out;
  out.occupancy = Eigen::VectorXd::Zero(model_->num_states);
  return out;
}

void OccupancyFilter::Normalize() {
  const double total = lattice_.sum();
  lattice_ /= total;
  occupancy_.noalias() = lattice_.rowwise().sum();
}

core::Status OccupancyFilter::Update(const Eigen::Ref<const Eigen::VectorXd>& log_emission) {
  // rescale by the largest log-emission among states that carry predicted mass
  double m = kNegInf;
  for (int i = 0; i < model_->num_states; ++i) {
    const double l = log_emission(i);
    if (std::isnan(l) || l == std::numeric_limits<double>::infinity()) {
      Normalize();
      return core::Status::kNotFinite;
    }
    if (occupancy_(i) > 0.0 && l > m) m = l;
  }
  if (m == kNegInf) {
    Normalize();
    return core::Status::kNoSupport;
  }
  for (int i = 0; i < model_->num_states; ++i) weight_(i) = std::exp(log_emission(i) - m);
  next_.noalias() = weight_.asDiagonal() * lattice_;
  const double r = next_.sum();
  if (!(r > 0.0)) {
    Normalize();
    return core::Status::kNoSupport;
  }
  lattice_.swap(next_);
  lattice_ /= r;
  occupancy_.noalias() = lattice_.rowwise().sum();
  log_likelihood_ += m + std::log(r);
  return core::Status::kOk;
}

core::Status OccupancyFilter::Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission) {
  return Reset(log_emission, model_->initial);
}

core::Status OccupancyFilter::Reset(const Eigen::Ref<const Eigen::VectorXd>& log_emission,
                                    const Eigen::Ref<const Eigen::VectorXd>& prior) {
  const int K = model_->num_states;
  if (log_emission.size() != K || prior.size() != K) return core::Status::kSizeMismatch;
  if (!prior.allFinite() || (prior.array() < 0.0).any()) return core::Status::kNotFinite;
  const double total = prior.sum();
  if (!(total > 0.0)) return core::Status::kNoSupport;
  // F(i, d) = Π_i p_i(d) before the first observation
  for (int i = 0; i < K; ++i) lattice_.row(i) = (prior(i) / total) * pmf_.row(i);
  occupancy_.noalias() = lattice_.rowwise().sum();
  log_likelihood_ = 0.0;
  since_grid_s_ = 0.0;
  steps_ = 1;
  return Update(log_emission);
}

void OccupancyFilter::PredictLattice() {
  const int smax = model_->s_max;
  // mass whose segment ends now enters the successors: u(i) = Σ_j F(j, 1) a_ji
  entry_.noalias() = transition_.transpose() * lattice_.col(0);
  // F(i, d) ← F(i, d + 1) + u(i) p_i(d)
  next_.leftCols(smax - 1) = lattice_.rightCols(smax - 1);
  next_.col(smax - 1).setZero();
  next_.noalias() += entry_.asDiagonal() * pmf_;
  lattice_.swap(next_);
  occupancy_.noalias() = lattice_.rowwise().sum();
}

core::Status OccupancyFilter::GridStep(const Eigen::Ref<const Eigen::VectorXd>& log_emission) {
  if (steps_ == 0) return core::Status::kNotReset;
  if (log_emission.size() != model_->num_states) return core::Status::kSizeMismatch;
  PredictLattice();
  ++steps_;
  return Update(log_emission);
}

core::Status OccupancyFilter::Step(const FilterInput& in, FilterOutput* out) {
  if (steps_ == 0) return core::Status::kNotReset;
  if (in.log_emission.size() != model_->num_states || out->occupancy.size() != model_->num_states) {
    return core::Status::kSizeMismatch;
  }
  core::Status status = core::Status::kOk;
  if (!std::isfinite(in.elapsed_s) || in.elapsed_s < 0.0) {
    status = core::Status::kNotFinite;  // the clock is broken: hold the belief
    out->grid_steps = 0;
  } else {
    // decimation onto the model grid: n whole steps of Δt reached by this tick
    const double dt = model_->dt;
    const double reached = std::floor((since_grid_s_ + in.elapsed_s) / dt + kGridTolerance);
    const int n = static_cast<int>(reached);
    since_grid_s_ = std::max(0.0, since_grid_s_ + in.elapsed_s - n * dt);
    for (int k = 0; k + 1 < n; ++k) Predict();
    if (n >= 1) status = GridStep(in.log_emission);
    out->grid_steps = n;
  }
  out->occupancy = occupancy_;
  out->state = MostLikelyState();
  out->since_grid_s = since_grid_s_;
  out->log_likelihood = log_likelihood_;
  return status;
}

void OccupancyFilter::Predict() {
  PredictLattice();
  ++steps_;
  Normalize();
}

core::Status OccupancyFilter::Reset(const AdaptedModel& adapted,
                                    const Eigen::Ref<const Eigen::VectorXd>& xi) {
  if (xi.size() != model_->dim) return core::Status::kSizeMismatch;
  adapted.LogEmission(xi, emission_);
  return Reset(emission_);
}

core::Status OccupancyFilter::GridStep(const AdaptedModel& adapted,
                                       const Eigen::Ref<const Eigen::VectorXd>& xi) {
  if (xi.size() != model_->dim) return core::Status::kSizeMismatch;
  adapted.LogEmission(xi, emission_);
  return GridStep(emission_);
}

int OccupancyFilter::MostLikelyState() const {
  Eigen::Index best = 0;
  occupancy_.maxCoeff(&best);
  return static_cast<int>(best);
}

core::Status OccupancyFilter::SetLattice(const Eigen::Ref<const Eigen::MatrixXd>& lattice) {
  if (lattice.rows() != lattice_.rows() || lattice.cols() != lattice_.cols()) {
    return core::Status::kSizeMismatch;
  }
  if (!lattice.allFinite() || (lattice.array() < 0.0).any()) return core::Status::kNotFinite;
  if (!(lattice.sum() > 0.0)) return core::Status::kNoSupport;
  lattice_ = lattice;
  Normalize();
  if (steps_ == 0) steps_ = 1;
  return core::Status::kOk;
}

}  // namespace teleassist::hsmm
