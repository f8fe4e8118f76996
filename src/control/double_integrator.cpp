#include "teleassist/control/double_integrator.hpp"

#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace teleassist::control {

DoubleIntegrator MakeDoubleIntegrator(int dim, double dt) {
  if (dim < 1) {
    throw std::invalid_argument("MakeDoubleIntegrator(): dim must be >= 1, got " +
                                std::to_string(dim));
  }
  detail::RequirePositive("MakeDoubleIntegrator()", "dt", dt);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(dim, dim);
  DoubleIntegrator sys;
  // A_d = [[I, Δt I], [0, I]], B_d = [[Δt²/2 I], [Δt I]] (paper Sec. II-E)
  sys.A = Eigen::MatrixXd::Identity(2 * dim, 2 * dim);
  sys.A.topRightCorner(dim, dim) = dt * I;
  sys.B.resize(2 * dim, dim);
  sys.B.topRows(dim) = 0.5 * dt * dt * I;
  sys.B.bottomRows(dim) = dt * I;
  return sys;
}

}  // namespace teleassist::control
