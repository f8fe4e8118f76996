#pragma once
/// @file
/// Is an input inside the model's support? GMR (Eq. 4–9) extrapolates linearly: an operator pose
/// 1e6 m away gets a reference 7e5 m away, and the planner accepts any start. This check gives,
/// for the input part x (D_in entries) of an observation, the smallest Mahalanobis distance over
/// the states of the state's input marginal:
///   d(x) = min_i sqrt((x − μ_i^I)ᵀ (Σ_i^II)⁻¹ (x − μ_i^I)),
/// with a 7-D pose input's quaternion flipped into state i's hemisphere first (q and −q are the
/// same rotation, as in AdaptedModel::LogEmissionInput), and calls x inside when d(x) ≤ bound.
///
/// Which input marginal. The input part of every frame's data is the global pose (Eq. 1: the
/// input block of A_j is I and that of b_j is 0), and the frames share the responsibilities, so
/// N(μ_i^I, Σ_i^II) is the same in every frame (exactly, on the valve model) and no adaptation
/// changes it: it is where the operator's input was while state i was active, and it is what
/// GMR's responsibilities (Eq. 7) and regressions (Eq. 8) condition on, so outside it GMR
/// extrapolates. That is the default (SupportMarginal::kStateInput). The input block of the
/// adapted product (Eq. 3), Σ̃_i^II, counts the same input evidence once per frame and is
/// tightened further by the output coupling: on the valve data (K = 7 on demos 1–6) a training
/// demonstration's own samples reach d = 24.8 under it (5.4 under the state marginal) while
/// poses 1 m away give 25–31 (15–18): it cannot tell the two apart. It stays available as
/// SupportMarginal::kAdaptedProduct (it is the marginal of AdaptedModel::LogEmissionInput).
///
/// Default bound: sqrt(χ²_{D_in}(0.999)), the radius that a sample of state i's own Gaussian
/// exceeds with probability 0.1 % (4.93 for D_in = 7, 3.29 for the phase input D_in = 1). A
/// sample of the demonstrations that the model was learned on is then inside unless it is in
/// the far tail of every state: on the valve data 1198 of the 1200 training samples are inside
/// (the other two at 5.0 and 5.4), a pose 1 m from any sample is at d ≥ 15, and the held-out
/// demonstrations 7 and 8 (valve angles 131° and 176°, outside the trained 0–147°) leave the
/// support around their grasp (d up to 7.3 and 9.7).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "teleassist/core/status.hpp"

namespace teleassist::hsmm {

class AdaptedModel;

/// sqrt(χ²_dof(p)) for p = 0.999: the 99.9 % radius of a dof-dimensional standard Gaussian.
/// Tabulated for dof = 1..14, the Wilson–Hilferty approximation beyond (relative error < 0.2 %,
/// falling with dof).
/// @throws std::invalid_argument when dof < 1.
double SupportBound999(int dof);

enum class SupportMarginal {
  kStateInput,      ///< N(μ_i^I, Σ_i^II), the same in every frame (the file comment)
  kAdaptedProduct,  ///< N(μ̃_i^I, Σ̃_i^II) of the adapted product over frames (Eq. 3)
};

struct SupportOptions {
  SupportMarginal marginal = SupportMarginal::kStateInput;
  /// Mahalanobis radius of the support; 0 takes SupportBound999(D_in).
  double bound = 0.0;
};

/// Result of one check.
struct SupportCheck {
  double min_mahalanobis = std::numeric_limits<double>::infinity();  ///< d(x)
  int nearest_state = -1;  ///< argmin_i of d(x) (0-based); −1 when no result
  bool inside = false;     ///< d(x) ≤ bound
};

/// Support check of one adaptation (a workspace like Gmr): Cholesky factors of every state's
/// input marginal, refreshed when the AdaptedModel's generation changes (the adapted product's
/// changes with the frames; the state marginal's does not, but follows the hemisphere and the
/// validity of the adaptation). Holds a pointer
/// to `adapted`: @pre it outlives this object (cannot bind a temporary). Not thread-safe.
class SupportChecker {
 public:
  /// @throws std::invalid_argument when the model has no input (D_in = 0) or the bound is not
  ///         finite and > 0.
  explicit SupportChecker(const AdaptedModel& adapted, const SupportOptions& options = {});
  explicit SupportChecker(const AdaptedModel&& adapted,
                          const SupportOptions& options = {}) = delete;

  /// d(x) for the input x (D_in). No allocation, no throw.
  /// @return kOk; kSizeMismatch (x is not D_in long); kNotFinite (x not finite); kNotReset (the
  ///         adaptation is invalid); kNotPositiveDefinite (an input marginal is not PD). On any
  ///         status but kOk, *check is reset to its defaults (not inside).
  core::Status Step(const Eigen::Ref<const Eigen::VectorXd>& input, SupportCheck* check);

  double bound() const { return bound_; }
  const AdaptedModel& adapted() const { return *adapted_; }

 private:
  core::Status Refresh();

  const AdaptedModel* adapted_;
  int K_, din_, input_q_;
  double bound_;
  SupportMarginal marginal_;
  std::uint64_t generation_ = 0;
  bool cached_ = false;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_;  // of Σ̃_i^II
  std::vector<Eigen::VectorXd> mu_;               // μ̃_i^I
  Eigen::VectorXd r_;
};

}  // namespace teleassist::hsmm
