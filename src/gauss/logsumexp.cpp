#include "teleassist/gauss/logsumexp.hpp"

#include <cmath>
#include <limits>

namespace teleassist::gauss {

double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& v) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (v.size() == 0) return -kInf;
  if (v.array().isNaN().any()) return std::numeric_limits<double>::quiet_NaN();
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;  // all −∞, or some +∞
  double s = 0.0;
  for (Eigen::Index k = 0; k < v.size(); ++k) s += std::exp(v(k) - m);
  return m + std::log(s);
}

double LogAddExp(double a, double b) {
  if (a < b) std::swap(a, b);
  if (a == -std::numeric_limits<double>::infinity()) return a;
  if (std::isinf(a)) return a;
  return a + std::log1p(std::exp(b - a));
}

double NormalizeLogWeights(Eigen::Ref<Eigen::VectorXd> v) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (v.size() == 0) return -kInf;
  if (v.array().isNaN().any()) return std::numeric_limits<double>::quiet_NaN();
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) {
    if (m == -kInf) v.setZero();
    return m;
  }
  // shift by the maximum (exact), then divide: no cancellation against a large log-sum
  double s = 0.0;
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    v(k) = std::exp(v(k) - m);
    s += v(k);
  }
  v /= s;
  return m + std::log(s);
}

}  // namespace teleassist::gauss
