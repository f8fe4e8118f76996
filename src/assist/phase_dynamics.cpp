// The phase dynamics of a virtual fixture, Eq. (12) (phase_dynamics.hpp).
#include "teleassist/assist/phase_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace teleassist::assist {

PhaseDynamics::PhaseDynamics(const PhaseDynamicsOptions& options) : options_(options) {
  const auto check = [](double v, bool strictly, const char* name) {
    if (!std::isfinite(v) || v < 0.0 || (strictly && v == 0.0)) {
      throw std::invalid_argument(std::string("PhaseDynamics(): ") + name + " is " +
                                  std::to_string(v) + ", expected " + (strictly ? "> 0" : ">= 0"));
    }
  };
  check(options.K_sigma, false, "K_sigma");
  check(options.B_sigma, true, "B_sigma");
  check(options.max_rate, false, "max_rate");
  lambda_ = options.K_sigma / options.B_sigma;
}

void PhaseDynamics::Reset(double s) {
  s_ = std::isfinite(s) ? std::clamp(s, 0.0, 1.0) : 0.0;
  rate_ = unlimited_rate_ = 0.0;
  held_ = false;
}

core::Status PhaseDynamics::Step(const Eigen::Ref<const Eigen::VectorXd>& mu,
                                 const Eigen::Ref<const Eigen::VectorXd>& J,
                                 const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& x_dot,
                                 const Eigen::Ref<const Eigen::VectorXd>& weight, double dt) {
  rate_ = unlimited_rate_ = 0.0;
  held_ = false;
  const Eigen::Index n = mu.size();
  if (J.size() != n || x.size() != n || x_dot.size() != n || weight.size() != n) {
    return core::Status::kSizeMismatch;
  }
  if (!std::isfinite(dt) || !(dt > 0.0) || !mu.allFinite() || !J.allFinite() || !x.allFinite() ||
      !x_dot.allFinite() || !weight.allFinite()) {
    return core::Status::kNotFinite;
  }
  // JᵀWJ: the path's speed in phase, in W's metric
  double jwj = 0.0, jw_error = 0.0, jw_velocity = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double wj = weight(i) * J(i);
    jwj += wj * J(i);
    jw_error += wj * (x(i) - mu(i));
    jw_velocity += wj * x_dot(i);
  }
  if (!(jwj > kJacobianFloor)) {
    held_ = true;
    return core::Status::kOk;
  }
  // Eq. (12) split: feed-forward rate and the spring's relaxation towards the projection s_p
  Advance(jw_velocity / jwj, s_ + jw_error / jwj, dt);
  return core::Status::kOk;
}

core::Status PhaseDynamics::Step(double s_target, const Eigen::Ref<const Eigen::VectorXd>& J,
                                 const Eigen::Ref<const Eigen::VectorXd>& x_dot,
                                 const Eigen::Ref<const Eigen::VectorXd>& weight, double dt) {
  rate_ = unlimited_rate_ = 0.0;
  held_ = false;
  const Eigen::Index n = J.size();
  if (x_dot.size() != n || weight.size() != n) return core::Status::kSizeMismatch;
  if (!std::isfinite(dt) || !(dt > 0.0) || !std::isfinite(s_target) || !J.allFinite() ||
      !x_dot.allFinite() || !weight.allFinite()) {
    return core::Status::kNotFinite;
  }
  double jwj = 0.0, jw_velocity = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double wj = weight(i) * J(i);
    jwj += wj * J(i);
    jw_velocity += wj * x_dot(i);
  }
  Advance(jwj > kJacobianFloor ? jw_velocity / jwj : 0.0, s_target, dt);
  return core::Status::kOk;
}

// the relaxation integrated exactly over the tick (exponential Euler), then the limit and clamp
void PhaseDynamics::Advance(double rate_ff, double s_target, double dt) {
  const double ds = rate_ff * dt + (s_target - s_) * -std::expm1(-lambda_ * dt);
  unlimited_rate_ = ds / dt;
  const double limited = std::clamp(unlimited_rate_, -options_.max_rate, options_.max_rate);
  const double s_new = std::clamp(s_ + limited * dt, 0.0, 1.0);
  rate_ = (s_new - s_) / dt;
  s_ = s_new;
}

SampledPath::SampledPath(int dim, int samples, int quaternion_offset)
    : quaternion_offset_(quaternion_offset) {
  if (dim < 1 || samples < 2 || quaternion_offset + 4 > dim) {
    throw std::invalid_argument("SampledPath(): dim " + std::to_string(dim) + ", samples " +
                                std::to_string(samples) + ", quaternion offset " +
                                std::to_string(quaternion_offset) +
                                ": expected dim >= 1, samples >= 2, the quaternion inside");
  }
  points_ = Eigen::MatrixXd::Zero(dim, samples);
  segment_s_ = Eigen::VectorXd::Zero(samples - 1);
  segment_distance_ = Eigen::VectorXd::Zero(samples - 1);
  x_flipped_ = Eigen::VectorXd::Zero(dim);
  active_ = Eigen::VectorXi::Zero(dim);
  remembered_x_ = Eigen::VectorXd::Zero(dim);
  remembered_weight_ = Eigen::VectorXd::Zero(dim);
}

bool SampledPath::Remembers(const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& weight) const {
  const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(x.size());
  return remembered_ && x.size() == remembered_x_.size() && weight.size() == x.size() &&
         std::memcmp(x.data(), remembered_x_.data(), bytes) == 0 &&
         std::memcmp(weight.data(), remembered_weight_.data(), bytes) == 0;
}

SampledPath::Projection SampledPath::MakeProjection() const {
  Projection p;
  p.tangent = Eigen::VectorXd::Zero(points_.rows());
  return p;
}

core::Status SampledPath::Nearest(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& weight, double hint,
                                  Projection* out) {
  const Eigen::Index n = points_.rows();
  if (x.size() != n || weight.size() != n || out->tangent.size() != n) {
    return core::Status::kSizeMismatch;
  }
  if (!std::isfinite(hint)) return core::Status::kNotFinite;
  double best = remembered_best_;
  if (!Remembers(x, weight)) {
    remembered_ = false;
    if (!x.allFinite() || !weight.allFinite() || !points_.allFinite()) {
      return core::Status::kNotFinite;
    }
    best = Project(x, weight);
    remembered_x_ = x;
    remembered_weight_ = weight;
    remembered_best_ = best;
    remembered_ = true;
  }
  return Choose(best, hint, out);
}

// every segment's projection of x (segment_s_, segment_distance_ squared); the smallest distance
double SampledPath::Project(const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& weight) {
  const Eigen::Index n = points_.rows(), segments = points_.cols() - 1;
  const double h = spacing();
  const int qo = quaternion_offset_;
  // x and x with its quaternion negated (the segments pick the one in their hemisphere), and the
  // entries that count (W > 0: the positions alone by default)
  x_flipped_ = x;
  if (qo >= 0) x_flipped_.segment<4>(qo) *= -1.0;
  int active = 0;
  bool rotations = false;  // a quaternion entry counts: the hemisphere matters
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(weight(i) > 0.0)) continue;
    active_(active++) = static_cast<int>(i);
    rotations = rotations || (qo >= 0 && i >= qo && i < qo + 4);
  }
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < segments; ++k) {
    const double* a = points_.col(k).data();
    const double* b = points_.col(k + 1).data();
    const bool flip = rotations && x.segment<4>(qo).dot(points_.col(k).segment<4>(qo)) < 0.0;
    const double* xs = flip ? x_flipped_.data() : x.data();
    // W-projection of x on the segment a + t (b − a), t ∈ [0, 1]
    double dd = 0.0, de = 0.0, ee = 0.0;
    for (int m = 0; m < active; ++m) {
      const int i = active_(m);
      const double d = b[i] - a[i], e = xs[i] - a[i];
      dd += weight(i) * d * d;
      de += weight(i) * d * e;
      ee += weight(i) * e * e;
    }
    const double t = dd > 0.0 ? std::clamp(de / dd, 0.0, 1.0) : 0.0;
    // |e − t d|²_W = eᵀWe − 2t dᵀWe + t² dᵀWd
    const double e2 = std::max(ee - 2.0 * t * de + t * t * dd, 0.0);
    segment_s_(k) = (static_cast<double>(k) + t) * h;
    segment_distance_(k) = e2;  // squared here, the root only for the chosen one
    best = std::min(best, e2);
  }
  return best;
}

// the tie rule among the segments' projections
core::Status SampledPath::Choose(double best, double hint, Projection* out) const {
  const Eigen::Index segments = points_.cols() - 1;
  const double h = spacing();
  const double tie = std::sqrt(best) + kTieDistance;
  const double tie2 = tie * tie;
  // the tie rule among the local minima (one per branch of the path that passes near x): the
  // one whose phase is nearest the hint
  Eigen::Index chosen = -1;
  for (Eigen::Index k = 0; k < segments; ++k) {
    const double d = segment_distance_(k);
    if (d > tie2) continue;
    if ((k > 0 && segment_distance_(k - 1) < d) ||
        (k + 1 < segments && segment_distance_(k + 1) < d)) {
      continue;
    }
    if (chosen < 0 || std::abs(segment_s_(k) - hint) < std::abs(segment_s_(chosen) - hint)) {
      chosen = k;
    }
  }
  out->s = std::clamp(segment_s_(chosen), 0.0, 1.0);
  out->distance = std::sqrt(segment_distance_(chosen));
  out->tangent = (points_.col(chosen + 1) - points_.col(chosen)) / h;
  return core::Status::kOk;
}

}  // namespace teleassist::assist
