#pragma once
/// @file
/// The random stream behind every resampling estimate: std::mt19937_64 (whose output sequence the
/// C++ standard fixes, unlike the library's distributions) turned into uniform indices by
/// Lemire's multiply-and-reject method (D. Lemire, "Fast random integer generation in an
/// interval", ACM TOMACS 29(1), 2019: unbiased, one 64×64 → 128-bit product per draw, a
/// rejection with probability < n/2^64). So a seed gives the same resamples on every run, build
/// and standard library.
///
/// Each estimate seeds its own stream from a base seed and a label naming what it estimates
/// (SeedFor): an estimate does not change when other estimates are added, removed or computed in
/// another order.

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace teleassist::stats {

/// The documented default base seed of `teleassist report` and `teleassist reproduce`
/// (`--resampling-seed`): the year of the paper.
inline constexpr std::uint64_t kDefaultSeed = 2017;

/// The seed of one estimate: splitmix64(base ⊕ FNV-1a-64(label)). Labels are the caller's stable
/// names, e.g. "valve/sc/time".
std::uint64_t SeedFor(std::uint64_t base, std::string_view label);

/// A seeded stream of uniform indices.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform on {0, …, n − 1}; n >= 1.
  std::uint64_t Below(std::uint64_t n);
  /// The raw 64-bit output.
  std::uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// One bootstrap resample of n items as counts: (*counts)[i] = how often item i was drawn in n
/// draws with replacement (Σ counts = n). Resized to n.
void DrawCounts(Rng& rng, int n, std::vector<int>* counts);

}  // namespace teleassist::stats
