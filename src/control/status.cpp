#include "teleassist/control/status.hpp"

namespace teleassist::control {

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
  }
  return "unknown";
}

}  // namespace teleassist::control
