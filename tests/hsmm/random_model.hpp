#pragma once
/// @file
/// Small random TP-HSMMs for the hsmm tests (seeded, so every run sees the same model).

#include <Eigen/Core>
#include <random>
#include <string>

#include "../gauss/random_spd.hpp"
#include "teleassist/core/quaternion.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm::test {

using gauss::test::RandomSpd;

inline core::Pose RandomPose(std::mt19937& rng, double spread = 1.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  core::Pose X;
  X.p = spread * Eigen::Vector3d(n(rng), n(rng), n(rng));
  X.q = core::Quat4(n(rng), n(rng), n(rng), n(rng)).normalized();
  if (X.q(0) < 0) X.q = -X.q;
  return X;
}

/// A model with K states, P frames, input_dim D_in (7 or 1) and output pose; means of the input
/// part spread by `input_spread` (relative to covariances of scale `cov_scale`), quaternion parts
/// unit with w > 0, a left-right chain with an all-zero final row.
inline TpHsmm RandomModel(int K, int P, int din, std::mt19937& rng, double input_spread = 0.3,
                          double cov_scale = 0.05) {
  std::normal_distribution<double> n(0.0, 1.0);
  TpHsmm m;
  m.num_states = K;
  m.num_frames = P;
  m.input_dim = din;
  m.dim = din + 7;
  const int D = m.dim;
  const char* pose_names[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  if (din == 7) {
    for (const char* name : pose_names) m.variable_names.emplace_back(name);
  } else {
    for (int k = 0; k < din; ++k) m.variable_names.push_back("in" + std::to_string(k));
  }
  for (const char* name : pose_names) m.variable_names.push_back(std::string("o") + name);
  m.mu.assign(P, std::vector<Eigen::VectorXd>(K));
  m.sigma.assign(P, std::vector<Eigen::MatrixXd>(K));
  const core::Quat4 q0 = core::Quat4(0.9, 0.2, -0.3, 0.2).normalized();
  for (int i = 0; i < K; ++i) {
    Eigen::VectorXd input(din);
    for (int k = 0; k < din; ++k) input(k) = input_spread * n(rng);
    if (din == 7) {
      input.tail<4>() =
          (q0 + 0.2 * input_spread * Eigen::Vector4d(n(rng), n(rng), n(rng), n(rng))).normalized();
    }
    for (int j = 0; j < P; ++j) {
      Eigen::VectorXd mu(D);
      mu.head(din) = input;
      const core::Pose out = RandomPose(rng, 0.5);
      mu.tail<7>() = out.AsVector();
      m.mu[j][i] = mu;
      m.sigma[j][i] = RandomSpd(D, cov_scale, rng);
    }
  }
  m.initial = Eigen::VectorXd::Zero(K);
  m.initial(0) = 1.0;
  m.mixing = Eigen::VectorXd::Constant(K, 1.0 / K);
  m.transition = Eigen::MatrixXd::Zero(K, K);
  for (int i = 0; i + 1 < K; ++i) m.transition(i, i + 1) = 1.0;
  m.duration_mean = Eigen::VectorXd::LinSpaced(K, 3.0, 5.0);
  m.duration_std = Eigen::VectorXd::Constant(K, 1.0);
  m.s_max = 10;
  return m;
}

}  // namespace teleassist::hsmm::test
