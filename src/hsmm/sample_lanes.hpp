#pragma once
/// @file
/// Samples across SIMD lanes, for EM's kernels (whitened_norm.hpp, weighted_moments.hpp). Internal
/// to hsmm.
///
/// The data is stored one coordinate per column (SampleColumns), so four consecutive samples of a
/// coordinate are one vector load. Every lane does the same operations in the same order whatever
/// the vector width, sums across lanes are taken in one fixed order, and nothing is fused (no FMA:
/// the project builds in ISO mode, where GCC does not contract), so the baseline SSE2 code and its
/// AVX clone (TELEASSIST_AVX_CLONE, picked once at load time where the CPU has AVX) give the same
/// bits.

#include <Eigen/Core>
#include <cstring>
#include <vector>

namespace teleassist::hsmm::detail {

/// Four samples, one per lane (GCC/Clang vector extension: two SSE2 registers or one AVX register).
typedef double Lanes __attribute__((vector_size(4 * sizeof(double))));
constexpr Eigen::Index kLanes = 4;

#if defined(__x86_64__) && defined(__GNUC__)
/// An AVX clone beside the baseline code, chosen once at load time by the CPU's features.
#define TELEASSIST_AVX_CLONE __attribute__((target_clones("avx", "default")))
#else
#define TELEASSIST_AVX_CLONE
#endif

/// Samples stored one coordinate per column (the transpose of a D × N data matrix), every column
/// starting on a 64-byte boundary: four-sample loads then never straddle a cache line (with
/// Eigen's 16-byte alignment half of them could; columns 16 bytes off made EM 4–5 % slower).
/// Each column has room up to the next multiple of kLanes (and of 8).
class SampleColumns {
 public:
  SampleColumns() = default;
  /// From x (D × N, one sample per column).
  explicit SampleColumns(const Eigen::Ref<const Eigen::MatrixXd>& x) { Assign(x); }
  void Assign(const Eigen::Ref<const Eigen::MatrixXd>& x);
  /// D columns of N samples, contents unspecified (the storage is kept when large enough): the
  /// writer fills each column up to the next multiple of kLanes.
  void Resize(int dim, Eigen::Index samples);

  Eigen::Index samples() const { return samples_; }
  int dim() const { return dim_; }
  /// Coordinate c of samples [0, samples()); Assign fills the rest of the last block with zeros.
  const double* column(int c) const { return data_.data() + offset_ + c * stride_; }
  double* column(int c) { return data_.data() + offset_ + c * stride_; }

 private:
  std::vector<double> data_;
  Eigen::Index samples_ = 0, stride_ = 0, offset_ = 0;
  int dim_ = 0;
};

// The helpers below take and return Lanes through pointers: a by-value vector argument would have
// another calling convention in the AVX clone (they are inlined anyway).

/// Elements [n, n + kLanes) of `column` (a SampleColumns column has room for whole blocks).
[[gnu::always_inline]] inline void LoadLanes(const double* column, Eigen::Index n, Lanes* v) {
  std::memcpy(v, column + n, sizeof *v);
}

[[gnu::always_inline]] inline void StoreLanes(const Lanes* v, double* column, Eigen::Index n) {
  std::memcpy(column + n, v, sizeof *v);
}

/// (l₀ + l₁) + (l₂ + l₃): the one order every build sums lanes in.
[[gnu::always_inline]] inline double SumLanes(const Lanes* v) {
  return ((*v)[0] + (*v)[1]) + ((*v)[2] + (*v)[3]);
}

}  // namespace teleassist::hsmm::detail
