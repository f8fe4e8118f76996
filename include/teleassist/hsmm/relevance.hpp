#pragma once
/// @file
/// Frame relevance: how much each task frame should count in the product of Gaussians (Eq. 3,
/// and the fusion of GMR's per-frame predictions), after Sena, Michael & Howard, "Improving
/// task-parameterised movement learning generalisation with frame-weighted trajectory generation"
/// (IROS 2019): a frame in which the demonstrations agreed is the one the movement is relative
/// to, and a frame's relevance is the inverse of the data's spread seen from it, normalised over
/// the frames.
///
/// Here the spread of state i in frame j is v_ij = tr Σ_i^{p(j)}, the trace of the position block
/// of the state's output covariance in that frame (the responsibility-weighted scatter of the
/// demonstrations' positions while the state was active, which is what the learner fitted), and
///
///   w_ij = (1 / v_ij) / Σ_l (1 / v_il),   Σ_j w_ij = 1.
///
/// A weighted product multiplies frame j's precision by w_ij: Σ̂ = (Σ_j w_ij Σ_j⁻¹)⁻¹,
/// μ̂ = Σ̂ Σ_j w_ij Σ_j⁻¹ μ_j. With one frame, or frames of equal spread, it is the plain product
/// with every precision divided by P (the same mean). Where one frame's spread is small and the
/// others' large (the valve's handle during the grasp, the open pose at the end of the turn), the
/// weights sharpen the plain product's preference, so that when the frames move apart (a
/// configuration outside the demonstrations) the product stays on the relevant frame instead of
/// landing between frames, off both objects. Position only: quaternion spreads are unitless and
/// the orientation follows the same weights.

#include <Eigen/Core>

#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

/// How the frames' Gaussians are fused.
enum class FrameWeighting {
  kProduct,    ///< the paper's plain product (Eq. 3)
  kRelevance,  ///< the relevance-weighted product (file comment)
};

/// w_ij (K × P, rows sum to 1) of the file comment. Uses the output part's position entries
/// (the first three output entries); a model whose output has fewer than 3 entries, or a state
/// with a non-positive spread, gets equal weights 1/P.
Eigen::MatrixXd FrameRelevance(const TpHsmm& model);

}  // namespace teleassist::hsmm
