#pragma once
/// @file
/// Standard Denavit–Hartenberg forward kinematics: an independent check of the URDF chain and of
/// the composed MuJoCo model (BAXTER.md's DH table, checked against the published chain to 1e-15
/// m).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace teleassist::robot {

/// One row of a standard DH table: T_i = Rz(q_i + theta_offset) · Tz(d) · Tx(a) · Rx(alpha).
struct DhRow {
  double theta_offset = 0.0;  ///< rad
  double d = 0.0;             ///< m
  double a = 0.0;             ///< m
  double alpha = 0.0;         ///< rad
};

/// The Baxter arm (either side): base = the upper_shoulder frame at q = 0, tool = the hand origin.
/// Joints s0 s1 e0 e1 w0 w1 w2.
std::vector<DhRow> BaxterDhTable();

/// Pose of the tool frame in the DH base frame, X_BT = T_1(q_1) ··· T_n(q_n).
/// @throws std::invalid_argument when q has not one entry per row.
Eigen::Isometry3d DhForwardKinematics(const std::vector<DhRow>& table,
                                      const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace teleassist::robot
