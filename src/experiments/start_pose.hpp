#pragma once
// The check of a start pose against an arm's joint limits, shared by the trial runners; each caller
// turns a problem into its own error (a command-line value, a config key).

#include <fmt/format.h>

#include <Eigen/Core>
#include <string>

#include "teleassist/sim/arm.hpp"

namespace teleassist::experiments::internal {

/// Empty when q0 fits the arm, else what is wrong ("joint 2 = 3 rad is outside its limits [..]").
inline std::string StartPoseProblem(const Eigen::VectorXd& q0, const sim::Arm& arm) {
  if (q0.size() != arm.dof()) {
    return fmt::format("{} joint positions given, the arm has {}", q0.size(), arm.dof());
  }
  for (int i = 0; i < arm.dof(); ++i) {
    if (q0(i) < arm.limits().q_min(i) || q0(i) > arm.limits().q_max(i)) {
      return fmt::format("joint {} = {} rad is outside its limits [{}, {}]", i + 1, q0(i),
                         arm.limits().q_min(i), arm.limits().q_max(i));
    }
  }
  return "";
}

}  // namespace teleassist::experiments::internal
