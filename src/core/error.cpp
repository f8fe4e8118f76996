#include "teleassist/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace teleassist::core {

void FailCheck(const char* file, int line, const char* condition, const std::string& what) {
  std::fprintf(stderr, "%s:%d: internal check failed: %s (%s)\n", file, line, condition,
               what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace teleassist::core
