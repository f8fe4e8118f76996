#include "teleassist/control/saturation.hpp"

namespace teleassist::control {

int ClampTorques(const Eigen::Ref<const Eigen::VectorXd>& tau_max,
                 Eigen::Ref<Eigen::VectorXd> tau) {
  int saturated = 0;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double limit = tau_max(i);
    if (tau(i) > limit) {
      tau(i) = limit;
      ++saturated;
    } else if (tau(i) < -limit) {
      tau(i) = -limit;
      ++saturated;
    }
  }
  return saturated;
}

}  // namespace teleassist::control
