#pragma once
/// @file
/// The squared whitened distance |M (x − μ)|² of many samples at once, with M = L⁻¹ the inverse of
/// a covariance's Cholesky factor (lower triangular): the emissions of EM's E-step and of Viterbi.
/// Internal to hsmm.
///
/// Eigen's triangular-times-dense product runs these D × N products through its blocked kernel
/// (zeroing, packing, 14-row blocks: about 7 instructions per multiply-add on the valve data).
/// Here the samples lie across SIMD lanes, four at a time (sample_lanes.hpp: the same bits from
/// the SSE2 code and its AVX clone), and the product is unrolled for the model sizes in use
/// (D = 14 and 8).

#include <Eigen/Core>

#include "sample_lanes.hpp"

namespace teleassist::hsmm::detail {

/// out[n · stride] += offset + scale · |M (x_n − μ)|² for each sample x_n of `x`. M is D × D; only
/// its lower triangle is read. For a log-density: offset = log normaliser − ½ log det Σ,
/// scale = −½. Each product is summed in column order and the squares in row order (as a
/// triangular product followed by a squared norm).
void AddScaledWhitenedNorms(const SampleColumns& x, const Eigen::VectorXd& mu,
                            const Eigen::MatrixXd& m, double offset, double scale, double* out,
                            Eigen::Index stride);

}  // namespace teleassist::hsmm::detail
