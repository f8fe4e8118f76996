#pragma once
/// @file
/// Shared-control regulator (paper Eq. 4–9 and Sec. II-E): drives the remote end effector toward a
/// target pose N(μ̂_t, Σ̂_t) whose mean and covariance change every tick, with the infinite-horizon
/// LQR of the 6-D double integrator (position + world-frame rotation vector, pose_space.hpp) whose
/// position weight is the tangent-space precision W = Σ̂_6⁻¹: low variance, strong correction.
///
/// Per tick: Σ̂_6 = G Σ̂_7 Gᵀ in the chart at the target orientation (G from PoseChart), W = Σ̂_6⁻¹
/// by Cholesky, gains by DoubleIntegratorLqr (closed form), error e = [p − p̂; Log(q ⊗ q̂*)],
/// a_d = −K_p e − K_v V (desired end-effector acceleration, 6, world frame).
///
/// W and K depend on (μ̂, Σ̂) only, which change with a new command (every uplink packet, or a new
/// GMR query) rather than every tick: a step whose μ̂ and Σ̂ equal the previous successful step's
/// bit for bit reuses that step's W and K (the same bits the computation would give), and only
/// the error and a_d are computed.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "teleassist/control/double_integrator_lqr.hpp"
#include "teleassist/control/pose_space.hpp"
#include "teleassist/core/status.hpp"

namespace teleassist::control {

struct PoseRegulatorInput {
  Eigen::Matrix<double, 7, 1> mu =
      (Eigen::Matrix<double, 7, 1>() << 0, 0, 0, 1, 0, 0, 0).finished();
  ///< target pose mean [p; q] (quaternion w x y z)
  Eigen::Matrix<double, 7, 7> Sigma = Eigen::Matrix<double, 7, 7>::Identity();  ///< its covariance
  core::Pose X_WE;                   ///< measured end-effector pose
  Vector6d V_WE = Vector6d::Zero();  ///< measured twist [v; ω] (world frame)
};

struct PoseRegulatorOutput {
  Vector6d a_d = Vector6d::Zero();    ///< desired end-effector acceleration [a; α]
  Vector6d error = Vector6d::Zero();  ///< e = [p − p̂; Log(q ⊗ q̂*)]
  Matrix6d W = Matrix6d::Zero();      ///< tangent-space precision used as Q's block
  Eigen::Matrix<double, 6, 12> K = Eigen::Matrix<double, 6, 12>::Zero();  ///< [K_p, K_v]
};

class PoseRegulator {
 public:
  PoseRegulator() = default;
  /// Same as Reset().
  PoseRegulator(double dt, double r);
  /// Period dt (s) at which Step() runs (the gains are for this sample time) and R = r·I.
  /// @throws std::invalid_argument on dt or r not positive and finite.
  void Reset(double dt, double r);
  /// One tick. No allocation, no throw. On a status other than kOk the output a_d is zero.
  core::Status Step(const PoseRegulatorInput& input, PoseRegulatorOutput* output);

 private:
  // the gains for (μ̂, Σ̂) of the previous successful step
  bool Cached(const PoseRegulatorInput& input) const;
  core::Status Gains(const PoseRegulatorInput& input, const core::Quat4& q, double norm,
                     PoseRegulatorOutput* output);
  bool reset_ = false;
  DoubleIntegratorLqr lqr_;
  Eigen::LLT<Matrix6d> llt_;
  bool cache_valid_ = false;
  Eigen::Matrix<double, 7, 1> cached_mu_;
  Eigen::Matrix<double, 7, 7> cached_Sigma_;
  Matrix6d cached_W_;
  Eigen::Matrix<double, 6, 12> cached_K_;
};

}  // namespace teleassist::control
