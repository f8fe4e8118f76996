#pragma once
/// @file
/// EM's M-step moments of one state in one frame: the weighted mean and scatter of the samples,
/// over the samples whose weight is not negligible. Internal to hsmm.
///
/// The samples that count (about 270 of the valve's 1600 per state) are gathered into lanes
/// (sample_lanes.hpp: the same bits from the SSE2 code and its AVX clone); the scatter's lower
/// triangle is then accumulated in 2 × 2 tiles of coordinates, four samples per step. Eigen's
/// product of the gathered 14 × n block with its transpose packs both operands and spends about
/// 1.8 instructions per multiply-add at these sizes.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "sample_lanes.hpp"

namespace teleassist::hsmm::detail {

/// The gathered samples (centred and scaled by √w in place), their weights and √w, and the runs of
/// consecutive samples they came from as (first, length) (reused across calls).
struct MomentsScratch {
  SampleColumns y, weights;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> runs;
};

/// Over the samples n with w[n] > cut: μ = Σ w x / total, S = Σ w (x − μ)(x − μ)ᵀ (symmetric). The
/// other samples add less than round-off when the cut is small against the largest weight. Sums
/// run over the samples in order within each lane (sample n in lane n mod 4 of the gathered
/// block) and then across lanes in SumLanes' order.
void WeightedMoments(const SampleColumns& x, const Eigen::Ref<const Eigen::VectorXd>& w, double cut,
                     double total, MomentsScratch* scratch, Eigen::VectorXd* mu,
                     Eigen::MatrixXd* scatter);

}  // namespace teleassist::hsmm::detail
