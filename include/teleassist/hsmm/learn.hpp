#pragma once
/// @file
/// Learning a TP-HSMM from demonstrations (paper Sec. II-B): the learner builds the
/// task-parameterized data ξ^(j) = A_j⁻¹(ξ − b_j) (Eq. 1) itself, initialises a left-right model by
/// k-means or time-based k-bins, runs EM (Baum–Welch with per-step rescaling) on the HMM whose
/// emission is b_i(ξ) = Π_j N(ξ^(j) | μ_i^(j), Σ_i^(j)), then fits the explicit durations on each
/// demonstration's Viterbi path and turns the HMM transitions into HSMM ones.
///
/// Observation layouts:
/// - default: ξ = [global pose (7); global pose (7)], D = 14; in frame j the second half becomes
/// the
///   pose seen from frame j, and GMR predicts it from the first half;
/// - phase_input (virtual fixtures, Sec. III): ξ = [s; global pose (7)], D = 8, where s ∈ [0, 1] is
///   the logistic phase of normalised time, replacing the global-pose input (D_in = 1).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "teleassist/hsmm/demonstration.hpp"
#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

enum class InitMethod {
  kKMeans,  ///< k-means++ (seeded) on the standardised stacked frame data, states ordered by time
  kKBins,   ///< every demonstration cut into K equal time bins
};

struct LearnOptions {
  int num_states = 7;  ///< K
  /// k-bins by default: on the valve demonstrations k-means (the paper's choice) leaves one-sample
  /// "transit" states that EM then shrinks to the regularisation (lower log-likelihood, an unused
  /// state); k-bins gives a higher log-likelihood and uses every state.
  InitMethod init = InitMethod::kKBins;
  unsigned seed = 0;  ///< std::mt19937 seed of k-means++
  int kmeans_iterations = 100;
  int max_iterations = 100;  ///< EM iterations at most
  /// Stop when the log-likelihood rises by less than tolerance·|log-likelihood|. A decrease
  /// beyond round-off (1e-10 relative) also stops EM and is reported
  /// (EmStop::kLikelihoodDecreased).
  double tolerance = 1e-6;
  double reg_absolute = 1e-4;  ///< λ of λI added to every covariance after each M-step (> 0)
  double reg_relative = 0.0;   ///< plus this factor × each dimension's data variance (per frame)
  double duration_std_floor = 1.0;  ///< σ_i^S ≥ this (steps)
  /// s_max (steps); 0 derives it from the data as ceil(max_i μ_i^S + s_max_sigmas · σ_i^S).
  int s_max = 0;
  double s_max_sigmas = 4.0;
  bool phase_input = false;             ///< see the file comment
  double phase_steepness = 8.0;         ///< k of the logistic phase, see LogisticPhase()
  std::vector<std::string> data_files;  ///< copied into TrainingInfo for provenance
  /// Names of the P task frames (TpHsmm::frames), in the data's order; empty: unnamed. The engine
  /// adapts a named frame to the task frame of that name (teleop::TaskFrameNames).
  std::vector<std::string> frame_names;
  /// Called after every E-step with the iteration (1-based) and the log-likelihood.
  std::function<void(int iteration, double log_likelihood)> progress;
};

/// Why EM stopped.
enum class EmStop {
  kMaxIterations,        ///< max_iterations M-steps ran
  kConverged,            ///< the rise fell below the tolerance
  kLikelihoodDecreased,  ///< the log-likelihood fell by more than round-off: a problem (e.g. a
                         ///< regularisation that dominates a state); the model of the last
                         ///< M-step is returned
};

struct LearnReport {
  std::vector<double> log_likelihood;  ///< after each E-step, in order
  bool converged = false;              ///< stopped by the tolerance rather than max_iterations
  EmStop stop = EmStop::kMaxIterations;
  double likelihood_decrease = 0.0;  ///< by how much, when stop is kLikelihoodDecreased
  int iterations = 0;                ///< M-steps run
  /// States visited by no Viterbi path (their duration falls back to N/K, σ = max(floor, N/4K)).
  std::vector<int> states_without_segments;
  std::vector<Eigen::VectorXi> viterbi;  ///< most likely state sequence of every demonstration
};

/// A static frame whose pose differs between demonstrations by more than this (m, and 1 − |q·q'|)
/// varied (FrameInfo::varied); values stored with 9 significant digits differ by less.
inline constexpr double kFrameVariedTolerance = 1e-6;

/// The frames' names and kinds of a model learned from `demos`: names from the options, moving as
/// in the data, varied when a static frame's pose differs between demonstrations.
std::vector<FrameInfo> FrameInfos(const std::vector<Demonstration>& demos,
                                  const LearnOptions& options);

/// The demonstrations with only frames `keep` (0-based, in that order; e.g. the paper's two
/// static valve frames out of demonstrations that also recorded the moving handle).
/// @throws std::invalid_argument for an index out of range or given twice.
std::vector<Demonstration> SelectFrames(const std::vector<Demonstration>& demos,
                                        const std::vector<int>& keep);

/// Learns a TP-HSMM. Deterministic: the same data and options give the identical model.
/// @param report optional.
/// @throws core::FileFormatError (bad data, exit 65) naming the demonstration and sample when no
///         state explains a sample during EM;
/// @throws std::invalid_argument on bad options (K < 1, reg_absolute ≤ 0, ...) or demonstrations
///         (none, fewer samples than K, pose not N×7, non-finite values, time not increasing,
///         differing frame counts or kinds, a moving frame without a pose per sample, frame
///         names that are not one per frame), naming the demonstration's source.
TpHsmm LearnTpHsmm(const std::vector<Demonstration>& demos, const LearnOptions& options,
                   LearnReport* report = nullptr);

/// The logistic phase of normalised time τ ∈ [0, 1]:
/// s(τ) = (σ(k(τ − ½)) − σ(−k/2)) / (σ(k/2) − σ(−k/2)), σ the logistic function; s(0) = 0,
/// s(1) = 1, slow at both ends. k → 0 gives the linear ramp.
double LogisticPhase(double tau, double steepness);

/// The global observations of one demonstration (D × N) for the layout of the options (see the
/// file comment); quaternions renormalised, continuous along the demo, the first in the hemisphere
/// of `reference` (when non-zero).
Eigen::MatrixXd GlobalObservations(const Demonstration& demo, const LearnOptions& options,
                                   const Eigen::Vector4d& reference = Eigen::Vector4d::Zero());

/// ξ^(j) for every demonstration and frame: local[d][j] is D × N_d; quaternions continuous along
/// each demo and, across demos, in the hemisphere of the first demo's first local quaternion.
std::vector<std::vector<Eigen::MatrixXd>> BuildLocalData(const std::vector<Demonstration>& demos,
                                                         const LearnOptions& options);

/// Seeded k-means++ then Lloyd iterations on the columns of `data` (F × N). Returns the label of
/// every column (0..K−1); `centers` (F × K) optional. Empty clusters are re-seeded with the point
/// farthest from its centre. @throws std::invalid_argument when K < 1 or K > N.
Eigen::VectorXi KMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, int num_clusters,
                       unsigned seed, int max_iterations, Eigen::MatrixXd* centers = nullptr);

/// Most likely HMM state sequence (log domain) for log-emissions K×T, initial Π and HMM
/// transitions (K×K, rows sum to 1, self-transitions included).
Eigen::VectorXi Viterbi(const Eigen::Ref<const Eigen::MatrixXd>& log_emission,
                        const Eigen::Ref<const Eigen::VectorXd>& initial,
                        const Eigen::Ref<const Eigen::MatrixXd>& transition);

/// log b_i(ξ_t) = Σ_j log N(ξ_t^(j) | μ_i^(j), Σ_i^(j)) for one demonstration's local data
/// (local[j] is D × T): K × T.
Eigen::MatrixXd TpLogEmission(const TpHsmm& model, const std::vector<Eigen::MatrixXd>& local);

}  // namespace teleassist::hsmm
