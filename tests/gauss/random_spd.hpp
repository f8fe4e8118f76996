#pragma once
/// @file
/// The one random SPD matrix of the gauss and hsmm tests and benchmarks (seeded by the caller).

#include <Eigen/Core>
#include <random>

namespace teleassist::gauss::test {

/// scale · (M Mᵀ / d + floor · I) with M a d×d matrix of standard normal draws (row by row from
/// `rng`): symmetric, eigenvalues ≥ scale · floor.
inline Eigen::MatrixXd RandomSpd(int d, double scale, std::mt19937& rng, double floor = 0.5) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd M(d, d);
  for (int r = 0; r < d; ++r)
    for (int c = 0; c < d; ++c) M(r, c) = n(rng);
  Eigen::MatrixXd S = scale * (M * M.transpose() / d + floor * Eigen::MatrixXd::Identity(d, d));
  return S;
}

}  // namespace teleassist::gauss::test
