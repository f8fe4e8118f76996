#pragma once
/// @file
/// A stable, fast, non-cryptographic hash for content identifiers (trial IDs, config digests).

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace teleassist::core {

/// FNV-1a, 64 bit, as 16 lowercase hex digits: the same text gives the same digits on every
/// machine and build (not for security).
inline std::string Fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

}  // namespace teleassist::core
