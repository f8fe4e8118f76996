#pragma once
/// @file
/// Sums of probabilities kept in the log domain: log Σ exp(v_k) without overflow or underflow.

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace teleassist::gauss {

/// log x for a probability: −∞ for x = 0 (and for negative x, which no caller should pass), the
/// one safe log of the code base.
inline double SafeLog(double x) {
  return x > 0.0 ? std::log(x) : -std::numeric_limits<double>::infinity();
}

/// log Σ_k exp(v_k), shifted by max_k v_k. Returns −∞ for an empty vector or when every entry is
/// −∞; +∞ when an entry is +∞; NaN when an entry is NaN.
double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& v);

/// log(exp(a) + exp(b)), exact for −∞ arguments.
double LogAddExp(double a, double b);

/// Turns log-weights into normalised probabilities in place: w_k ← exp(v_k − LogSumExp(v)).
/// Returns LogSumExp(v). When every entry is −∞ the result is left as all zeros and −∞ returned.
double NormalizeLogWeights(Eigen::Ref<Eigen::VectorXd> v);

}  // namespace teleassist::gauss
