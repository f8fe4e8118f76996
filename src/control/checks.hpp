#pragma once
// Argument checks shared by the control sources (not installed): each throws std::invalid_argument
// with a message naming the function, the argument, what was expected and what was given.

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace teleassist::control::detail {

inline std::string Shape(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

inline void RequirePositive(const char* function, const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(function) + ": " + name +
                                " must be positive and finite, got " + std::to_string(value));
  }
}

inline void RequireNonNegative(const char* function, const char* name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(function) + ": " + name +
                                " must be non-negative and finite, got " + std::to_string(value));
  }
}

inline void RequireShape(const char* function, const char* name, Eigen::Index rows,
                         Eigen::Index cols, Eigen::Index expected_rows,
                         Eigen::Index expected_cols) {
  if (rows != expected_rows || cols != expected_cols) {
    throw std::invalid_argument(std::string(function) + ": " + name + " is " + Shape(rows, cols) +
                                ", expected " + Shape(expected_rows, expected_cols));
  }
}

}  // namespace teleassist::control::detail
