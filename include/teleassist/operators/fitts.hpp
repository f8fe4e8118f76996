#pragma once
/// @file
/// Fitts' law in the Shannon form (MacKenzie 1992) and the effective-width relation that ties a
/// movement's end-point scatter to the width it is timed for (docs/OPERATOR.md gives the sources):
///
///   ID = log2(D / W + 1)  (bits),   MT = a + b · ID  (s)                                  (F1)
///   W_e = 4.133 σ                                                                          (F2)
///
/// D is the movement's distance, W the target's width (the extent within which it counts as on
/// target), a and b the intercept (s) and slope (s/bit; 1 / b is the information rate, bits/s).
/// (F2): a normal end-point distribution with standard deviation σ puts 96.1 % of its mass within
/// ± W_e / 2 (z = ±2.066), so a person timed by (F1) for a width W scatters by σ = W / 4.133 along
/// the movement. A target in space (a ball of diameter W, or a cone of rotations of width W) hit
/// with the same probability by an isotropic normal scatter of σ per axis needs
///
///   P(χ²₃ <= (W / 2σ)²) = 0.961   ⇒   W = 5.790 σ                                          (F3)
///
/// (the χ distribution with 3 degrees of freedom), which the scripted operator uses per axis.

#include <algorithm>
#include <cmath>

namespace teleassist::operators {

/// W_e / σ of Eq. (F2).
inline constexpr double kEffectiveWidthPerStd = 4.133;
/// W / σ of Eq. (F3): the same hit rate for a 3-D target and a per-axis σ.
inline constexpr double kEffectiveWidthPerStd3d = 5.790;

/// Eq. (F1)'s index of difficulty (bits) of a move of `distance` to a target of `width` (> 0); a
/// negative distance counts as 0.
inline double FittsIndexOfDifficulty(double distance, double width) {
  return std::log2(std::max(distance, 0.0) / width + 1.0);
}

/// Eq. (F1)'s movement time (s).
inline double FittsMovementTime(double a_s, double b_s_per_bit, double distance, double width) {
  return a_s + b_s_per_bit * FittsIndexOfDifficulty(distance, width);
}

}  // namespace teleassist::operators
