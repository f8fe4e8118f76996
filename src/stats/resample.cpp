// Seeded uniform indices and bootstrap resample counts (resample.hpp).
#include "teleassist/stats/resample.hpp"

#include <algorithm>

namespace teleassist::stats {
namespace {
__extension__ typedef unsigned __int128 Uint128;  // gcc and clang; -Wpedantic knows it as such
}  // namespace

std::uint64_t SeedFor(std::uint64_t base, std::string_view label) {
  // FNV-1a 64 of the label
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : label) {
    h ^= c;
    h *= 1099511628211ull;
  }
  // splitmix64 finaliser (Steele, Lea & Flood 2014): neighbouring inputs give unrelated seeds
  std::uint64_t z = base ^ h;
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t Rng::Below(std::uint64_t n) {
  // Lemire 2019: the high word of x·n is uniform on [0, n) once the low word's biased band
  // (l < 2^64 mod n) is rejected
  Uint128 m = static_cast<Uint128>(engine_()) * n;
  std::uint64_t l = static_cast<std::uint64_t>(m);
  if (l < n) {
    const std::uint64_t t = (0 - n) % n;
    while (l < t) {
      m = static_cast<Uint128>(engine_()) * n;
      l = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

void DrawCounts(Rng& rng, int n, std::vector<int>* counts) {
  counts->assign(static_cast<std::size_t>(std::max(n, 0)), 0);
  for (int k = 0; k < n; ++k) ++(*counts)[rng.Below(static_cast<std::uint64_t>(n))];
}

}  // namespace teleassist::stats
