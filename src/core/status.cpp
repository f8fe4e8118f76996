#include "teleassist/core/status.hpp"

namespace teleassist::core {

std::string_view StatusName(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kSaturated:
      return "saturated";
    case Status::kSizeMismatch:
      return "size mismatch";
    case Status::kNotPositiveDefinite:
      return "not positive definite";
    case Status::kNotFinite:
      return "not finite";
    case Status::kNotReset:
      return "not reset";
    case Status::kNoSupport:
      return "no support";
    case Status::kStale:
      return "stale";
  }
  return "unknown";
}

}  // namespace teleassist::core
