#include "teleassist/robot/dh.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "teleassist/robot/arm_description.hpp"
#include "testing.hpp"

namespace teleassist::robot {
namespace {

/// Round-off of a product of 7–8 rigid transforms.
constexpr double kChainTolerance = 1e-12;

TEST(Dh, OneRowIsRzTzTxRx) {
  const std::vector<DhRow> table = {{0.2, 0.3, 0.4, 0.5}};
  const Eigen::Isometry3d X = DhForwardKinematics(table, Eigen::VectorXd::Constant(1, 0.1));
  Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
  expected.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  expected.translate(Eigen::Vector3d(0.4, 0.0, 0.3));
  expected.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(testing::CompareMatrices(X.matrix(), expected.matrix(), 1e-15));
  EXPECT_THROW(DhForwardKinematics(table, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

// The DH table and the URDF chain are independent descriptions of the same arm: the hand origin
// in the upper_shoulder-at-q=0 frame must agree, and the frame orientations differ by a constant.
TEST(Dh, BaxterTableMatchesTheUrdfChain) {
  const ArmDescription arm =
      LoadArmUrdf(testing::SourceDir() / "models" / "baxter" / "baxter_arm.urdf");
  const std::vector<DhRow> table = BaxterDhTable();
  const Eigen::Isometry3d X_MB = ForwardKinematics(arm, Eigen::VectorXd::Zero(7), 1);  // DH base
  const auto urdf_hand = [&](const Eigen::VectorXd& q) {
    return Eigen::Isometry3d(X_MB.inverse() * ForwardKinematics(arm, q));
  };
  const Eigen::Matrix3d R_offset =
      DhForwardKinematics(table, Eigen::VectorXd::Zero(7)).linear().transpose() *
      urdf_hand(Eigen::VectorXd::Zero(7)).linear();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q(i) = angle(rng);
    const Eigen::Isometry3d X_dh = DhForwardKinematics(table, q);
    const Eigen::Isometry3d X_urdf = urdf_hand(q);
    worst = std::max(worst, (X_dh.translation() - X_urdf.translation()).norm());
    EXPECT_TRUE(
        testing::CompareMatrices(X_dh.linear() * R_offset, X_urdf.linear(), kChainTolerance));
  }
  EXPECT_LT(worst, kChainTolerance);
  RecordProperty("worst_position_error_m", std::to_string(worst));
}

}  // namespace
}  // namespace teleassist::robot
