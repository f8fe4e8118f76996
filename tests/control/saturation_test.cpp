#include "teleassist/control/saturation.hpp"

#include <gtest/gtest.h>

#include "testing.hpp"

namespace teleassist::control {
namespace {

TEST(SaturationTest, ClampsEachJointToItsOwnLimitAndCounts) {
  const Eigen::Vector3d tau_max(50.0, 100.0, 15.0);
  Eigen::VectorXd tau(3);
  tau << 60.0, -99.0, -15.5;
  EXPECT_EQ(ClampTorques(tau_max, tau), 2);
  EXPECT_TRUE(testing::CompareMatrices(tau, Eigen::Vector3d(50.0, -99.0, -15.0), 0.0));
  // a torque exactly at its limit is not saturated
  tau << 50.0, -100.0, 15.0;
  EXPECT_EQ(ClampTorques(tau_max, tau), 0);
}

}  // namespace
}  // namespace teleassist::control
