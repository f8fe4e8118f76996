#include "teleassist/live/live_operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"

namespace teleassist::live {

core::Quat4 StableNormalized(const core::Quat4& q) {
  core::Quat4 a = q / q.norm();
  // a handful of passes: each either keeps a or changes its last bits; it settles in one or two
  for (int i = 0; i < 8; ++i) {
    const core::Quat4 b = a / a.norm();
    if (b == a) break;
    a = b;
  }
  return a;
}

void LiveOperator::Reset(const LiveOperatorOptions& options, const core::Pose& X_start,
                         int initial_mode) {
  if (!(options.max_speed_m_s > 0 && options.max_angular_speed_rad_s > 0 &&
        options.control_dt > 0 && options.capacity_s > 0)) {
    throw std::invalid_argument("LiveOperator::Reset(): speeds, control_dt, capacity must be > 0");
  }
  options_ = options;
  X_start_ = X_start;
  X_start_.q = StableNormalized(X_start.q);
  X_cmd_ = X_start_;
  command_.X_target = X_start_;
  command_.gripper_closed = false;
  command_.mode = initial_mode;
  last_mode_ = -1;
  samples_.clear();
  samples_.reserve(static_cast<std::size_t>(options.capacity_s / options.control_dt) + 2);
  reset_ = true;
}

core::Status LiveOperator::Step(const operators::OperatorInput& input,
                                operators::OperatorOutput* output) {
  if (!reset_) return core::Status::kNotReset;
  if (!std::isfinite(input.time) || !command_.X_target.p.allFinite() ||
      !command_.X_target.q.allFinite()) {
    return core::Status::kNotFinite;
  }
  // position: a step toward the target of at most max_speed · dt
  const Eigen::Vector3d dp = command_.X_target.p - X_cmd_.p;
  const double max_step = options_.max_speed_m_s * options_.control_dt;
  const double n = dp.norm();
  X_cmd_.p += n > max_step ? (max_step / n) * dp : dp;
  // orientation: along the shorter rotation to the target, at most max_angular_speed · dt
  const core::Quat4 target = core::QuatSameHemisphere(command_.X_target.q, X_cmd_.q);
  Eigen::Vector3d r = core::QuatLog(core::QuatMultiply(target, core::QuatConjugate(X_cmd_.q)));
  const double max_angle = options_.max_angular_speed_rad_s * options_.control_dt;
  const double angle = r.norm();
  if (angle > max_angle) r *= max_angle / angle;
  if (angle > 0) {
    X_cmd_.q = core::QuatSameHemisphere(
        StableNormalized(core::QuatMultiply(core::QuatExp(r), X_cmd_.q)), X_cmd_.q);
  }
  output->X_cmd = X_cmd_;
  output->V_cmd.setZero();  // as the hold replay gives it
  output->gripper_closed = command_.gripper_closed;
  output->mode_request = -1;
  if (command_.mode != last_mode_) {
    last_mode_ = command_.mode;
    output->mode_request = last_mode_;
  }
  output->done = false;
  output->phase = 0;
  if (samples_.size() < samples_.capacity()) {
    samples_.push_back({input.time, X_cmd_, command_.gripper_closed, command_.mode});
  }
  return core::Status::kOk;
}

void LiveOperator::WriteRecording(const std::filesystem::path& file) const {
  core::AtomicFile out(file);
  core::WriteCsvHeader(out.stream(),
                       {"t", "x", "y", "z", "qw", "qx", "qy", "qz", "gripper", "mode"});
  Eigen::VectorXd row(10);
  for (const LiveSample& s : samples_) {
    row << s.t, s.X.p, s.X.q, s.gripper ? 1.0 : 0.0, static_cast<double>(s.mode);
    core::WriteCsvRow(out.stream(), row);
  }
  out.Commit();
}

}  // namespace teleassist::live
