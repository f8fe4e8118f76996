#pragma once
/// @file
/// The status every runtime stage's Step() returns (control, hsmm online pieces, delay line,
/// operators, assistance policies): an expected event during a tick, counted by the runner, never
/// an exception (per-tick contract, docs/ARCHITECTURE.md).

#include <string_view>

namespace teleassist::core {

/// Outcome of one Step() of a runtime stage.
enum class Status {
  kOk = 0,               ///< output valid, no limit reached
  kSaturated,            ///< output valid but at least one joint torque was clamped to its limit
  kSizeMismatch,         ///< the input's sizes differ from those given to Reset(); output zeroed
  kNotPositiveDefinite,  ///< a mass or weight matrix was not positive definite; output zeroed
  kNotFinite,            ///< the input or the result contained NaN/Inf; output zeroed
  kNotReset,             ///< Step() before Reset(); output untouched
  kNoSupport,            ///< the input lies outside what the model explains; output is a fallback
  kStale,                ///< the input is older than the stage accepts; output is a fallback
};

/// Short lowercase name of a status, for logs and metrics ("ok", "saturated", ...).
std::string_view StatusName(Status status);

/// True when the stage's output may be applied (kOk or kSaturated).
inline bool IsUsable(Status status) {
  return status == Status::kOk || status == Status::kSaturated;
}

}  // namespace teleassist::core
