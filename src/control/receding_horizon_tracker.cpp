#include "teleassist/control/receding_horizon_tracker.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace teleassist::control {
namespace {

constexpr const char* kResetFn = "RecedingHorizonTracker::Reset()";
// Margin (in ticks) of the step lookup floor(k·Δt_control/Δt_model): a tick that lies on a step
// boundary up to round-off of the period ratio lands on the later step.
constexpr double kTickMargin = 1e-6;

// The unit quaternion of q, or false when |q| is zero or not finite.
bool Normalized(const core::Quat4& q, core::Quat4* unit) {
  const double norm = q.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  *unit = q / norm;
  return true;
}

// Σ_6 = G Σ_7 Gᵀ of the 7-D Gaussian (mean, cov) in `chart`, symmetrised; mu6 its mean.
void ToChart(const PoseChart& chart, const Vector7d& mean, const Matrix7d& cov, Vector6d* mu6,
             Matrix6d* Sigma6) {
  const Eigen::Matrix<double, 6, 7> G = chart.Jacobian(mean);
  core::Pose pose;
  pose.p = mean.head<3>();
  pose.q = mean.tail<4>();  // unit: stored normalised
  *mu6 = chart.ToTangent(pose);
  const Eigen::Matrix<double, 6, 7> GS = G * cov;
  Matrix6d S;
  S.noalias() = GS * G.transpose();
  *Sigma6 = 0.5 * (S + S.transpose());
}

}  // namespace

RecedingHorizonTracker::RecedingHorizonTracker(const RecedingHorizonOptions& options) {
  Reset(options);
}

void RecedingHorizonTracker::Reset(const RecedingHorizonOptions& options) {
  detail::RequirePositive(kResetFn, "options.model_dt", options.model_dt);
  detail::RequirePositive(kResetFn, "options.control_dt", options.control_dt);
  detail::RequirePositive(kResetFn, "options.r", options.r);
  if (options.horizon < 2) {
    throw std::invalid_argument(std::string(kResetFn) +
                                ": options.horizon must be >= 2 ticks, got " +
                                std::to_string(options.horizon));
  }
  if (options.replan_ticks < 1 || options.replan_ticks > options.horizon - 1) {
    throw std::invalid_argument(std::string(kResetFn) + ": options.replan_ticks must be in [1, " +
                                std::to_string(options.horizon - 1) + "] (horizon − 1), got " +
                                std::to_string(options.replan_ticks));
  }
  if (options.max_plan_steps < 1) {
    throw std::invalid_argument(std::string(kResetFn) +
                                ": options.max_plan_steps must be >= 1, got " +
                                std::to_string(options.max_plan_steps));
  }
  if (!(options.stale_after >= 0.0)) {
    throw std::invalid_argument(std::string(kResetFn) +
                                ": options.stale_after must be non-negative, got " +
                                std::to_string(options.stale_after));
  }
  options_ = options;
  ticks_per_step_ = options.model_dt / options.control_dt;
  const auto steps = static_cast<std::size_t>(options.max_plan_steps);
  staged_mean_.assign(steps, Vector7d::Zero());
  mean_.assign(steps, Vector7d::Zero());
  staged_cov_.assign(steps, Matrix7d::Identity());
  cov_.assign(steps, Matrix7d::Identity());
  staged_ok_.assign(steps, 0);
  mu6_.assign(steps, Vector6d::Zero());
  Lambda6_.assign(steps, Matrix6d::Identity());
  lqt_.Reset(options.horizon, 6, options.control_dt, options.r);
  chart_ = PoseChart();
  plan_steps_ = 0;
  plan_start_ = 0.0;
  plan_new_ = false;
  solve_tick_ = 0;
  solves_ = 0;
  x_.setZero();
  u_.setZero();
  reset_ = true;
}

int RecedingHorizonTracker::PlanStepOfTick(long k) const {
  if (plan_steps_ <= 0) return -1;
  const double s = std::floor((static_cast<double>(k) + kTickMargin) / ticks_per_step_);
  if (!(s > 0.0)) return 0;  // before the plan (and NaN-safe)
  return s >= plan_steps_ - 1 ? plan_steps_ - 1 : static_cast<int>(s);
}

core::Status RecedingHorizonTracker::SetPlanStep(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& Sigma,
                                                 const core::Quat4& tangent_base) {
  if (!reset_) return core::Status::kNotReset;
  if (t < 0 || t >= options_.max_plan_steps) return core::Status::kSizeMismatch;
  staged_ok_[t] = 0;
  const Eigen::Index D = mu.size();
  if ((D != 7 && D != 6) || Sigma.rows() != D || Sigma.cols() != D) {
    return core::Status::kSizeMismatch;
  }
  if (!mu.allFinite() || !Sigma.allFinite()) return core::Status::kNotFinite;
  Vector7d& mean = staged_mean_[t];
  Matrix7d& cov = staged_cov_[t];
  core::Quat4 q;
  if (D == 7) {
    if (!Normalized(mu.tail<4>(), &q)) return core::Status::kNotFinite;
    // the covariance is of the quaternion as given; G at the normalised mean scales it by 1/|q|
    // (Jacobian() divides by the norm), so rescale it to the unit sphere
    const double scale = 1.0 / mu.tail<4>().norm();
    mean << mu.head<3>(), q;
    cov = 0.5 * (Sigma + Sigma.transpose());
    cov.bottomRows<4>() *= scale;
    cov.rightCols<4>() *= scale;
  } else {
    core::Quat4 base;
    if (!Normalized(tangent_base, &base) || !(mu.tail<3>().norm() < std::numbers::pi)) {
      return core::Status::kNotFinite;
    }
    // q = Exp(r) ⊗ q_b; dq = ¼ Hᵀ(q) δθ with δθ = J_l(r) dr (so that H dq = δθ, H Hᵀ = 4 I)
    const Eigen::Vector3d r = mu.tail<3>();
    q = core::QuatMultiply(core::QuatExp(r), base);
    Eigen::Matrix<double, 7, 6> E = Eigen::Matrix<double, 7, 6>::Zero();
    E.topLeftCorner<3, 3>().setIdentity();
    const Eigen::Matrix3d Jl = So3LeftJacobianInverse(r).inverse();
    E.bottomRightCorner<4, 3>() = 0.25 * QuatTangentProjection(q).transpose() * Jl;
    mean << mu.head<3>(), q;
    const Matrix6d S = 0.5 * (Sigma + Sigma.transpose());
    cov.noalias() = E * S * E.transpose();
  }
  // positive definite in the tangent space at its own orientation (then in any chart where
  // J_l⁻¹ is invertible, i.e. within π)
  const PoseChart own(q);
  Vector6d mu6;
  Matrix6d Sigma6;
  ToChart(own, mean, cov, &mu6, &Sigma6);
  if (!Sigma6.allFinite()) return core::Status::kNotFinite;
  llt_.compute(Sigma6);
  if (llt_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
  staged_ok_[t] = 1;
  return core::Status::kOk;
}

core::Status RecedingHorizonTracker::CommitPlan(double t_start, int steps) {
  if (!reset_) return core::Status::kNotReset;
  if (steps < 1 || steps > options_.max_plan_steps) return core::Status::kSizeMismatch;
  if (!std::isfinite(t_start)) return core::Status::kNotFinite;
  for (int s = 0; s < steps; ++s) {
    if (!staged_ok_[s]) return core::Status::kNotFinite;
  }
  // swap the staged steps in (vector swap: no allocation) and mark them used
  mean_.swap(staged_mean_);
  cov_.swap(staged_cov_);
  std::fill(staged_ok_.begin(), staged_ok_.end(), 0);
  plan_steps_ = steps;
  plan_start_ = t_start;
  plan_new_ = true;
  return core::Status::kOk;
}

core::Status RecedingHorizonTracker::SetPlan(double t_start,
                                             const Eigen::Ref<const Eigen::MatrixXd>& means,
                                             const std::vector<Eigen::MatrixXd>& covariances,
                                             const core::Quat4& tangent_base) {
  if (!reset_) return core::Status::kNotReset;
  const Eigen::Index T = means.rows();
  if (T < 1 || T > options_.max_plan_steps || static_cast<Eigen::Index>(covariances.size()) != T) {
    return core::Status::kSizeMismatch;
  }
  if (means.cols() != 7 && means.cols() != 6) return core::Status::kSizeMismatch;
  // a row of a column-major matrix is strided: copy it into fixed storage (a Ref would allocate)
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1> row(means.cols());
  for (Eigen::Index t = 0; t < T; ++t) {
    row = means.row(t).transpose();
    const core::Status status = SetPlanStep(static_cast<int>(t), row,
                                            covariances[static_cast<std::size_t>(t)], tangent_base);
    if (status != core::Status::kOk) {
      std::fill(staged_ok_.begin(), staged_ok_.end(), 0);
      return status;
    }
  }
  return CommitPlan(t_start, static_cast<int>(T));
}

void RecedingHorizonTracker::ClearPlan() {
  plan_steps_ = 0;
  plan_new_ = false;
}

core::Status RecedingHorizonTracker::Solve(long tick) {
  // 1. chart at the measured orientation (set by Step)
  // 2. the plan steps of the window, once each
  const int H = options_.horizon;
  const int first = PlanStepOfTick(tick), last = PlanStepOfTick(tick + H - 1);
  for (int s = first; s <= last; ++s) {
    Matrix6d Sigma6;
    ToChart(chart_, mean_[s], cov_[s], &mu6_[s], &Sigma6);
    if (!Sigma6.allFinite() || !mu6_[s].allFinite()) return core::Status::kNotFinite;
    llt_.compute(Sigma6);
    if (llt_.info() != Eigen::Success) return core::Status::kNotPositiveDefinite;
    Lambda6_[s].setIdentity();
    llt_.solveInPlace(Lambda6_[s]);
  }
  // 3. the window on the control grid, and the backward pass
  for (int j = 0; j < H; ++j) {
    const int s = PlanStepOfTick(tick + j);
    lqt_.SetReferencePrecision(j, mu6_[s], Lambda6_[s]);
  }
  lqt_.Solve();
  solve_tick_ = tick;
  ++solves_;
  plan_new_ = false;
  return core::Status::kOk;
}

core::Status RecedingHorizonTracker::Step(const RecedingHorizonInput& input,
                                          RecedingHorizonOutput* output) {
  if (!reset_) return core::Status::kNotReset;
  output->solved = false;
  output->solves = solves_;
  core::Quat4 q;
  if (!std::isfinite(input.time) || !input.X_WE.p.allFinite() || !input.V_WE.allFinite() ||
      !Normalized(input.X_WE.q, &q)) {
    output->a_d.setZero();
    return core::Status::kNotFinite;
  }
  if (plan_steps_ == 0) {
    output->a_d.setZero();
    output->plan_step = -1;
    return core::Status::kStale;
  }
  const double ticks = (input.time - plan_start_) / options_.control_dt;
  // clamp before rounding: a time far from the plan must not overflow the tick count
  const double limit = 1e15;
  const long k = std::lround(std::clamp(ticks, -limit, limit));
  const long j = k - solve_tick_;
  if (plan_new_ || j < 0 || j >= options_.replan_ticks) {
    chart_ = PoseChart(q);
    const core::Status status = Solve(k);
    if (status != core::Status::kOk) {
      output->a_d.setZero();
      return status;
    }
    output->solved = true;
    output->solves = solves_;
  }
  const core::Pose X{input.X_WE.p, q};
  const int lqt_step = static_cast<int>(k - solve_tick_);
  x_.head<6>() = chart_.ToTangent(X);
  x_.tail<6>() = chart_.TwistToTangent(X, input.V_WE);
  lqt_.Control(lqt_step, x_, u_);
  if (!u_.allFinite()) {
    output->a_d.setZero();
    return core::Status::kNotFinite;
  }
  output->a_d = u_;
  output->x = x_.head<6>();
  output->lqt_step = lqt_step;
  const int s = PlanStepOfTick(k);
  output->plan_step = s;
  output->X_ref.p = mean_[s].head<3>();
  output->X_ref.q = mean_[s].tail<4>();
  const double plan_end = plan_start_ + plan_steps_ * options_.model_dt;
  if (input.time - plan_end > options_.stale_after) return core::Status::kStale;
  return core::Status::kOk;
}

}  // namespace teleassist::control
