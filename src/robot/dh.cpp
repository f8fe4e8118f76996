#include "teleassist/robot/dh.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace teleassist::robot {

std::vector<DhRow> BaxterDhTable() {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  // BAXTER.md, standard DH (d3 = 0.36442, not the often quoted 0.36435)
  return {
      {0.0, 0.27035, 0.069, -kHalfPi},  // s0
      {kHalfPi, 0.0, 0.0, kHalfPi},     // s1
      {0.0, 0.36442, 0.069, -kHalfPi},  // e0
      {0.0, 0.0, 0.0, kHalfPi},         // e1
      {0.0, 0.37429, 0.010, -kHalfPi},  // w0
      {0.0, 0.0, 0.0, kHalfPi},         // w1
      {0.0, 0.229525, 0.0, 0.0},        // w2 (to the hand origin)
  };
}

Eigen::Isometry3d DhForwardKinematics(const std::vector<DhRow>& table,
                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != static_cast<Eigen::Index>(table.size())) {
    throw std::invalid_argument("DhForwardKinematics(): q has " + std::to_string(q.size()) +
                                " entries, expected " + std::to_string(table.size()));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const DhRow& row = table[i];
    const double theta = q(static_cast<Eigen::Index>(i)) + row.theta_offset;
    const double ct = std::cos(theta), st = std::sin(theta);
    const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
    // Rz(θ) Tz(d) Tx(a) Rx(α)
    Eigen::Matrix4d T;
    T << ct, -st * ca, st * sa, row.a * ct,  //
        st, ct * ca, -ct * sa, row.a * st,   //
        0.0, sa, ca, row.d,                  //
        0.0, 0.0, 0.0, 1.0;
    X = X * Eigen::Isometry3d(T);
  }
  return X;
}

}  // namespace teleassist::robot
