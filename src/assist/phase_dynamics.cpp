// The phase dynamics of a virtual fixture, Eq. (12) (phase_dynamics.hpp).
#include "teleassist/assist/phase_dynamics.hpp"

#include <algorithm>
#include <cmath>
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
  // Eq. (12) split: feed-forward rate and the spring's relaxation towards the projection s_p,
  // the latter integrated exactly over the tick (exponential Euler)
  const double rate_ff = jw_velocity / jwj;
  const double to_projection = jw_error / jwj;  // s_p − s
  const double ds = rate_ff * dt + to_projection * -std::expm1(-lambda_ * dt);
  unlimited_rate_ = ds / dt;
  const double limited = std::clamp(unlimited_rate_, -options_.max_rate, options_.max_rate);
  const double s_new = std::clamp(s_ + limited * dt, 0.0, 1.0);
  rate_ = (s_new - s_) / dt;
  s_ = s_new;
  return core::Status::kOk;
}

}  // namespace teleassist::assist
