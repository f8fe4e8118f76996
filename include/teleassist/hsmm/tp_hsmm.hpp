#pragma once
/// @file
/// The learned task-parameterized hidden semi-Markov model (paper Sec. II-B): a const parameter
/// object shared by the learner (which fills it), the model file (which stores it) and inference
/// (which reads it). Kept a plain struct so each algorithm lives in its own header.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace teleassist::hsmm {

/// What the learner was given and how it ran; stored in the model file for provenance.
struct TrainingInfo {
  std::vector<std::string> data_files;  ///< demonstration and frames files, as given
  unsigned seed = 0;                    ///< k-means seed
  std::string init = "kmeans";          ///< "kmeans" or "kbins"
  int iterations = 0;                   ///< EM iterations run
  double log_likelihood = 0.0;          ///< final total log-likelihood of the training data
  double reg_absolute = 0.0;            ///< λ of the absolute covariance regularisation λI
  double reg_relative = 0.0;            ///< factor of the per-dimension data variance added
  bool phase_input = false;  ///< the input is a phase variable s ∈ [0, 1] (virtual fixtures)
};

/// What the model knows of one of its task frames, besides its Gaussians.
struct FrameInfo {
  /// The task frame it is adapted to online (teleop::TaskFrameNames: "target"; the valve's
  /// "handle_initial", "handle", "open"); empty for a model file that does not say (format 1).
  std::string name;
  /// A time-varying task parameter: the data had the frame's pose at every sample (the handle that
  /// turns with the valve), and online it follows the sensed object.
  bool moving = false;
  /// The frame's pose differed between the demonstrations (always true for a moving frame). A
  /// frame that never varied carries no evidence that the data is relative to it rather than to
  /// the world (frame relevance, relevance.hpp).
  bool varied = true;
};

/// Parameters θ_h of a TP-HSMM with K states, P frames and D dimensions.
///
/// Layout of an observation ξ (D = D_in + D_out): the first `input_dim` entries are the input part
/// (the operator's global pose, 7 = x y z qw qx qy qz, or a phase variable), the remaining entries
/// the output part (the same pose as seen from a task frame, Eq. 1).
struct TpHsmm {
  int num_states = 0;                       ///< K
  int num_frames = 0;                       ///< P
  int dim = 0;                              ///< D
  int input_dim = 0;                        ///< D_in, the leading entries that GMR conditions on
  std::vector<std::string> variable_names;  ///< D names, e.g. x, y, z, qw, ..., ox, oy, ...

  /// mu[j][i]: mean of state i in frame j (D), sigma[j][i]: its covariance (D×D, symmetric PD).
  std::vector<std::vector<Eigen::VectorXd>> mu;
  std::vector<std::vector<Eigen::MatrixXd>> sigma;

  Eigen::VectorXd initial;  ///< Π_i, initial state distribution (K, sums to 1)
  Eigen::VectorXd mixing;   ///< π_i, mixture weights used by GMR (Eq. 7) (K, sums to 1)
  /// a_ij of the HSMM (K×K): zero diagonal (self-transitions live in the duration model); every row
  /// sums to 1, except that a final state with no successor has an all-zero row.
  Eigen::MatrixXd transition;
  Eigen::VectorXd duration_mean;  ///< μ_i^S in steps (K)
  Eigen::VectorXd duration_std;   ///< σ_i^S in steps (K), floored
  int s_max = 0;                  ///< longest duration evaluated, p_i(s) on s = 1..s_max
  double dt = 0.1;                ///< sample period of the demonstrations (s)
  /// P entries: the frames' names and kinds (empty names, static and varied when the file has
  /// none).
  std::vector<FrameInfo> frames;
  /// P(gripper closed | state i) from the demonstrations' gripper annotation (K), or empty when
  /// the data had none.
  Eigen::VectorXd gripper;

  TrainingInfo training;

  /// D_out = D − D_in.
  int output_dim() const { return dim - input_dim; }
  /// Number of free parameters as the paper counts it:
  /// N_p = P·K·(D + D(D+1)/2) + K² + K + 2K (1736 for K=7, P=2, D=14).
  long ParameterCount() const {
    const long K = num_states, P = num_frames, D = dim;
    return P * K * (D + D * (D + 1) / 2) + K * K + K + 2 * K;
  }
};

}  // namespace teleassist::hsmm
