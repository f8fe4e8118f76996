#include "teleassist/hsmm/learn.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "teleassist/core/error.hpp"
#include "teleassist/gauss/gaussian.hpp"
#include "teleassist/gauss/logsumexp.hpp"
#include "teleassist/hsmm/task_frame.hpp"
#include "weighted_moments.hpp"
#include "whitened_norm.hpp"

namespace teleassist::hsmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
/// A state whose total responsibility is below this keeps its previous Gaussian (it explains no
/// data; re-estimating it would divide by ~0).
constexpr double kMinStateWeight = 1e-8;
/// Relative change of the total log-likelihood that summation round-off explains (about 1e3
/// samples of |log b| ~ 1e2 summed in double give ~1e-13 relative; 1e-10 leaves margin).
constexpr double kEmRoundOff = 1e-10;

/// A sample whose responsibility is below this fraction of the state's largest adds less than
/// round-off to the state's mean and covariance (each such sample adds under 1e-17 of the largest
/// sample's share, a thousand of them under 1e-14 of it, against a total of a few hundred such
/// shares): skipped.
constexpr double kNegligibleWeight = 1e-17;

[[noreturn]] void Bad(const std::string& what) {
  throw std::invalid_argument("LearnTpHsmm(): " + what);
}

std::string DemoName(const Demonstration& d, size_t index) {
  return d.source.empty() ? "demonstration " + std::to_string(index + 1) : d.source;
}

void ValidateInputs(const std::vector<Demonstration>& demos, const LearnOptions& o) {
  if (o.num_states < 1) Bad("num_states is " + std::to_string(o.num_states) + ", expected >= 1");
  if (!(o.reg_absolute > 0.0) || !std::isfinite(o.reg_absolute)) {
    Bad("reg_absolute must be > 0 (it keeps covariances positive definite)");
  }
  if (!(o.reg_relative >= 0.0) || !std::isfinite(o.reg_relative)) {
    Bad("reg_relative must be >= 0");
  }
  if (o.max_iterations < 0) Bad("max_iterations must be >= 0");
  if (!(o.tolerance >= 0.0)) Bad("tolerance must be >= 0");
  if (!(o.duration_std_floor > 0.0)) Bad("duration_std_floor must be > 0");
  if (o.s_max < 0) Bad("s_max must be >= 0 (0 derives it from the data)");
  if (!(o.s_max_sigmas >= 0.0)) Bad("s_max_sigmas must be >= 0");
  if (o.phase_input && !(o.phase_steepness >= 0.0)) Bad("phase_steepness must be >= 0");
  if (demos.empty()) Bad("no demonstrations");
  if (!o.frame_names.empty()) {
    if (o.frame_names.size() != demos.front().frames.size()) {
      Bad(std::to_string(o.frame_names.size()) + " frame names for " +
          std::to_string(demos.front().frames.size()) + " task frames");
    }
    std::set<std::string> seen;
    for (const std::string& name : o.frame_names) {
      if (name.empty() || !seen.insert(name).second) {
        Bad("frame name '" + name + "' is empty or given twice");
      }
    }
  }
  for (size_t d = 0; d < demos.size(); ++d) {
    const Demonstration& demo = demos[d];
    const std::string name = DemoName(demo, d);
    if (demo.pose.cols() != kPoseDim) {
      Bad(name + ": pose is " + std::to_string(demo.pose.rows()) + "x" +
          std::to_string(demo.pose.cols()) + ", expected Nx7 (x y z qw qx qy qz)");
    }
    if (demo.size() < std::max(2, o.num_states)) {
      Bad(name + ": " + std::to_string(demo.size()) + " samples, expected at least " +
          std::to_string(std::max(2, o.num_states)) + " (K = " + std::to_string(o.num_states) +
          ")");
    }
    if (!demo.pose.allFinite()) Bad(name + ": pose has a non-finite value");
    if (demo.t.size() != demo.size()) {
      Bad(name + ": " + std::to_string(demo.t.size()) + " times for " +
          std::to_string(demo.size()) + " samples");
    }
    for (int n = 1; n < demo.size(); ++n) {
      if (!(demo.t(n) > demo.t(n - 1))) {
        Bad(name + ": time is not strictly increasing at sample " + std::to_string(n + 1));
      }
    }
    if (demo.frames.empty()) Bad(name + ": no task frames");
    if (demo.frames.size() != demos.front().frames.size()) {
      Bad(name + ": " + std::to_string(demo.frames.size()) + " task frames, expected " +
          std::to_string(demos.front().frames.size()) + " as in " + DemoName(demos.front(), 0));
    }
    for (int j = 0; j < static_cast<int>(demo.frames.size()); ++j) {
      if (demo.moving(j) != demos.front().moving(j)) {
        Bad(name + ": frame " + std::to_string(j + 1) + " is " +
            (demo.moving(j) ? "moving" : "static") + ", but " +
            (demos.front().moving(j) ? "moving" : "static") + " in " + DemoName(demos.front(), 0));
      }
      if (demo.moving(j) && (demo.frame_tracks[static_cast<size_t>(j)].rows() != demo.size() ||
                             demo.frame_tracks[static_cast<size_t>(j)].cols() != kPoseDim ||
                             !demo.frame_tracks[static_cast<size_t>(j)].allFinite())) {
        Bad(name + ": moving frame " + std::to_string(j + 1) +
            " needs a finite pose (x y z qw qx qy qz) at each of the " +
            std::to_string(demo.size()) + " samples");
      }
    }
    if (demo.gripper.size() != 0 && demo.gripper.size() != demo.size()) {
      Bad(name + ": " + std::to_string(demo.gripper.size()) + " gripper values for " +
          std::to_string(demo.size()) + " samples");
    }
    for (int n = 0; n < demo.size(); ++n) {
      if (demo.pose.row(n).tail<4>().norm() == 0.0) {
        Bad(name + ": zero quaternion at sample " + std::to_string(n + 1));
      }
    }
  }
}

/// Uniform double in [0, 1) from the raw 32-bit output (portable, unlike std distributions).
double Uniform(std::mt19937& rng) {
  const std::uint64_t a = rng() >> 5, b = rng() >> 6;
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) / 9007199254740992.0;
}

struct ForwardBackward {
  Eigen::MatrixXd gamma;   // K × T
  Eigen::MatrixXd xi_sum;  // K × K, Σ_t ξ_t(i, j)
  double log_likelihood = 0.0;
  Eigen::MatrixXd alpha, b, beta;  // scratch of the scaled pass, K × T
  Eigen::VectorXd c, w;            // its normalisers (T) and backward weights (K)
};

/// The non-zero entries of the HMM transition matrix, by column (for the forward sums) and by row
/// (for the backward sums), each list in increasing index. EM keeps a zero transition zero (its ξ
/// sum is zero), so a left-right model has about 2K of the K² entries. The sums skip only exact
/// zero terms, so they equal the dense loops bit for bit.
struct SparseTransitions {
  std::vector<int> col_start, from;  // entries (from[e], j) for e in [col_start[j], col_start[j+1])
  std::vector<double> col_value;
  std::vector<int> row_start, to;  // entries (i, to[e]) for e in [row_start[i], row_start[i+1])
  std::vector<double> row_value;

  void Build(const Eigen::MatrixXd& A) {
    const int K = static_cast<int>(A.rows());
    col_start.assign(1, 0);
    row_start.assign(1, 0);
    from.clear();
    to.clear();
    col_value.clear();
    row_value.clear();
    for (int j = 0; j < K; ++j) {
      for (int i = 0; i < K; ++i) {
        if (A(i, j) == 0.0) continue;
        from.push_back(i);
        col_value.push_back(A(i, j));
      }
      col_start.push_back(static_cast<int>(from.size()));
    }
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < K; ++j) {
        if (A(i, j) == 0.0) continue;
        to.push_back(j);
        row_value.push_back(A(i, j));
      }
      row_start.push_back(static_cast<int>(to.size()));
    }
  }
};

/// Baum–Welch E-step of one sequence with per-step rescaling by the largest log-emission of a
/// reachable state (fast: K exponentials per sample). Returns false, leaving `out` unspecified,
/// when a scaled normaliser falls below kMinScaledNormaliser: the belief then sits in states that
/// explain the sample far worse than a barely reachable one, and only the log-domain pass is exact.
bool RunForwardBackwardScaled(const Eigen::Ref<const Eigen::MatrixXd>& log_b,
                              const Eigen::VectorXd& initial, const SparseTransitions& A,
                              ForwardBackward* out) {
  constexpr double kMinScaledNormaliser = 1e-250;  // far above the denormal range (1e-308)
  const int K = static_cast<int>(log_b.rows()), T = static_cast<int>(log_b.cols());
  out->alpha.resize(K, T);
  out->b.resize(K, T);
  out->c.resize(T);
  double* const alpha = out->alpha.data();
  double* const b = out->b.data();
  out->log_likelihood = 0.0;
  for (int t = 0; t < T; ++t) {
    double* const a_t = alpha + static_cast<Eigen::Index>(t) * K;
    // prediction into α_t: pred(j) = Σ_i a_ij α_{t−1}(i)
    for (int j = 0; j < K; ++j) {
      if (t == 0) {
        a_t[j] = initial(j);
        continue;
      }
      double p = 0.0;
      for (int e = A.col_start[j]; e < A.col_start[j + 1]; ++e) {
        p += A.col_value[e] * a_t[A.from[e] - K];
      }
      a_t[j] = p;
    }
    double m = kNegInf;
    for (int i = 0; i < K; ++i) {
      if (a_t[i] > 0.0) m = std::max(m, log_b(i, t));
    }
    if (!std::isfinite(m)) return false;
    // unreachable states get 0 (their emission may exceed the scale and would overflow)
    double* const b_t = b + static_cast<Eigen::Index>(t) * K;
    double sum = 0.0;
    for (int i = 0; i < K; ++i) {
      b_t[i] = a_t[i] > 0.0 ? std::exp(log_b(i, t) - m) : 0.0;
      a_t[i] *= b_t[i];
      sum += a_t[i];
    }
    if (!(sum > kMinScaledNormaliser)) return false;
    out->c(t) = sum;
    for (int i = 0; i < K; ++i) a_t[i] /= sum;
    out->log_likelihood += m + std::log(sum);
  }
  out->beta.resize(K, T);
  double* const beta = out->beta.data();
  for (int i = 0; i < K; ++i) beta[static_cast<Eigen::Index>(T - 1) * K + i] = 1.0;
  out->xi_sum.setZero(K, K);
  out->w.resize(K);
  double* const w = out->w.data();
  for (int t = T - 2; t >= 0; --t) {
    const Eigen::Index next = static_cast<Eigen::Index>(t + 1) * K, now = next - K;
    for (int j = 0; j < K; ++j) w[j] = b[next + j] * beta[next + j] / out->c(t + 1);
    // β_t(i) = Σ_j a_ij w_j and ξ_t(i, j) = α_t(i) a_ij b_j(t+1) β_{t+1}(j) / c_{t+1}
    for (int i = 0; i < K; ++i) {
      double s = 0.0;
      const double a_t = alpha[now + i];
      for (int e = A.row_start[i]; e < A.row_start[i + 1]; ++e) {
        const double aw = A.row_value[e] * w[A.to[e]];
        s += aw;
        out->xi_sum(i, A.to[e]) += a_t * aw;
      }
      beta[now + i] = s;
    }
  }
  out->gamma = out->alpha.cwiseProduct(out->beta);
  for (int t = 0; t < T; ++t) out->gamma.col(t) /= out->gamma.col(t).sum();
  return out->gamma.allFinite() && out->xi_sum.allFinite();
}

/// Baum–Welch E-step of one sequence, in the log domain (K² exponentials per sample). Needed on
/// real 14-D data: when the state the belief is in explains a sample ~700 nats worse than a state
/// the belief barely reaches, every rescaled term underflows at once (seen with k-means, K = 7,
/// valve).
void RunForwardBackwardLog(const Eigen::Ref<const Eigen::MatrixXd>& log_b,
                           const Eigen::VectorXd& initial, const Eigen::MatrixXd& A,
                           const std::string& source, ForwardBackward* out) {
  const int K = static_cast<int>(log_b.rows()), T = static_cast<int>(log_b.cols());
  const auto safe_log = [](double x) { return gauss::SafeLog(x); };
  const Eigen::MatrixXd log_A = A.unaryExpr(safe_log);
  Eigen::MatrixXd log_alpha(K, T), log_beta(K, T);
  Eigen::VectorXd terms(K);
  // forward: log α_t(j) = log b_j(t) + logsumexp_i (log α_{t−1}(i) + log a_ij)
  for (int j = 0; j < K; ++j) log_alpha(j, 0) = safe_log(initial(j)) + log_b(j, 0);
  for (int t = 1; t < T; ++t) {
    for (int j = 0; j < K; ++j) {
      terms = log_alpha.col(t - 1) + log_A.col(j);
      log_alpha(j, t) = gauss::LogSumExp(terms) + log_b(j, t);
    }
  }
  out->log_likelihood = gauss::LogSumExp(log_alpha.col(T - 1));
  if (!std::isfinite(out->log_likelihood)) {
    int t = 0;
    while (t < T && std::isfinite(gauss::LogSumExp(log_alpha.col(t)))) ++t;
    // bad data (exit 65), not a bug: e.g. a sample far outside every state after a jump
    throw core::FileFormatError(source, "sample " + std::to_string(t + 1),
                                "no state of the model explains this sample (zero likelihood "
                                "during EM); check the demonstration for jumps or outliers");
  }
  // backward: log β_t(i) = logsumexp_j (log a_ij + log b_j(t+1) + log β_{t+1}(j))
  log_beta.col(T - 1).setZero();
  out->xi_sum.setZero(K, K);
  for (int t = T - 2; t >= 0; --t) {
    const Eigen::VectorXd next = log_b.col(t + 1) + log_beta.col(t + 1);
    for (int i = 0; i < K; ++i) {
      terms = log_A.row(i).transpose() + next;
      log_beta(i, t) = gauss::LogSumExp(terms);
      // ξ_t(i, j) = α_t(i) a_ij b_j(t+1) β_{t+1}(j) / P(ξ)
      for (int j = 0; j < K; ++j) {
        const double log_xi = log_alpha(i, t) + terms(j) - out->log_likelihood;
        if (log_xi > kNegInf) out->xi_sum(i, j) += std::exp(log_xi);
      }
    }
  }
  out->gamma = (log_alpha + log_beta).array() - out->log_likelihood;
  out->gamma = out->gamma.array().exp();
  for (int t = 0; t < T; ++t) out->gamma.col(t) /= out->gamma.col(t).sum();
}

/// Per-frame Gaussian fit of the weighted data plus the regularisation, over the samples whose
/// weight is not negligible (weighted_moments.hpp). `scratch` is reused across calls so that EM
/// does not allocate data-sized temporaries every M-step.
void FitGaussian(const detail::SampleColumns& x, const Eigen::Ref<const Eigen::VectorXd>& w,
                 const Eigen::VectorXd& reg_diag, detail::MomentsScratch* scratch,
                 Eigen::VectorXd* mu, Eigen::MatrixXd* sigma) {
  const double total = w.sum();
  detail::WeightedMoments(x, w, kNegligibleWeight * w.maxCoeff(), total, scratch, mu, sigma);
  *sigma /= total;
  sigma->diagonal() += reg_diag;
}

/// Where the samples of the concatenated data come from: demonstration d owns the columns
/// [offset[d], offset[d + 1]).
struct SampleIndex {
  const std::vector<Demonstration>* demos;
  const std::vector<int>* offset;
  /// (demonstration, 1-based sample) of column c
  std::pair<size_t, int> Locate(Eigen::Index c) const {
    size_t d = 0;
    while (d + 1 < demos->size() && (*offset)[d + 1] <= c) ++d;
    return {d, static_cast<int>(c - (*offset)[d]) + 1};
  }
};

/// A state's fitted Gaussian must be usable (finite, positive definite) for the next E-step. When
/// it is not, the data is bad (exit 65), not the program: a sample far from all others (a jump or
/// an outlier) has blown up a spread. Names the sample farthest from the data's per-coordinate
/// median (the regularisation scales with the data's variance, so the outlier need not be the
/// state's).
void CheckFit(const Eigen::MatrixXd& X, const Eigen::VectorXd& mu, const Eigen::MatrixXd& sigma,
              int state, int frame, const SampleIndex& index) {
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  if (mu.allFinite() && sigma.allFinite() && llt.info() == Eigen::Success &&
      llt.matrixLLT().diagonal().allFinite()) {
    return;
  }
  Eigen::VectorXd median(X.rows());
  std::vector<double> row(static_cast<size_t>(X.cols()));
  for (Eigen::Index r = 0; r < X.rows(); ++r) {
    for (Eigen::Index c = 0; c < X.cols(); ++c) row[static_cast<size_t>(c)] = X(r, c);
    std::nth_element(row.begin(), row.begin() + row.size() / 2, row.end());
    median(r) = row[row.size() / 2];
  }
  Eigen::Index worst = 0;
  (X.colwise() - median).cwiseAbs().colwise().maxCoeff().maxCoeff(&worst);
  const auto [d, n] = index.Locate(worst);
  throw core::FileFormatError(
      DemoName((*index.demos)[d], d), "sample " + std::to_string(n),
      "state " + std::to_string(state + 1) + " (frame " + std::to_string(frame + 1) +
          ") has no usable Gaussian during EM (covariance not finite or not positive definite); "
          "this sample is the farthest from the others: check the demonstration for jumps or "
          "outliers");
}

/// Scratch of AddLogDensity: the inverse Cholesky factor.
struct DensityScratch {
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::MatrixXd l_inv;
};

/// log_b(row, n) += log N(x_n | μ, Σ) for every sample x_n of x, Σ = L Lᵀ given by `llt`: through
/// M = L⁻¹, one D × D inverse per state and frame, then a triangular product per sample
/// (whitened_norm.hpp; a blocked solve over N columns costs more).
void AddLogDensity(const detail::SampleColumns& x, const Eigen::VectorXd& mu,
                   const Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::MatrixXd* log_b, int row,
                   DensityScratch* s) {
  const int D = x.dim();
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  const double offset = gauss::LogNormalizer(D) - 0.5 * log_det;
  s->l_inv.setIdentity(D, D);
  llt.matrixL().solveInPlace(s->l_inv);
  detail::AddScaledWhitenedNorms(x, mu, s->l_inv, offset, -0.5, log_b->data() + row, log_b->rows());
}

/// log b_i(ξ_n) of every sample of every demonstration at once (the frames' data concatenated, in
/// the kernel's layout): b_i(ξ) = Π_j N(ξ^(j) | μ_i^(j), Σ_i^(j)), one factorisation per
/// state and frame per E-step instead of one per demonstration.
void TpLogEmissionAll(const TpHsmm& model, const std::vector<detail::SampleColumns>& Xt,
                      DensityScratch* scratch, Eigen::MatrixXd* log_b) {
  const int K = model.num_states, P = model.num_frames;
  log_b->setZero(K, Xt.front().samples());
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < P; ++j) {
      scratch->llt.compute(model.sigma[j][i]);  // positive definite: CheckFit after every fit
      AddLogDensity(Xt[j], model.mu[j][i], scratch->llt, log_b, i, scratch);
    }
  }
}

}  // namespace

double LogisticPhase(double tau, double steepness) {
  tau = std::clamp(tau, 0.0, 1.0);
  if (steepness < 1e-9) return tau;
  auto sigmoid = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  const double lo = sigmoid(-0.5 * steepness), hi = sigmoid(0.5 * steepness);
  return (sigmoid(steepness * (tau - 0.5)) - lo) / (hi - lo);
}

Eigen::MatrixXd GlobalObservations(const Demonstration& demo, const LearnOptions& options,
                                   const Eigen::Vector4d& reference) {
  const int N = demo.size();
  const int din = options.phase_input ? 1 : kPoseDim;
  Eigen::MatrixXd pose = demo.pose.transpose();  // 7 × N
  MakeQuaternionsContinuous(pose, 3, reference);
  Eigen::MatrixXd xi(din + kPoseDim, N);
  if (options.phase_input) {
    for (int n = 0; n < N; ++n) {
      xi(0, n) = LogisticPhase(static_cast<double>(n) / (N - 1), options.phase_steepness);
    }
  } else {
    xi.topRows(kPoseDim) = pose;
  }
  xi.bottomRows(kPoseDim) = pose;
  return xi;
}

std::vector<std::vector<Eigen::MatrixXd>> BuildLocalData(const std::vector<Demonstration>& demos,
                                                         const LearnOptions& options) {
  const int din = options.phase_input ? 1 : kPoseDim;
  const int P = static_cast<int>(demos.front().frames.size());
  std::vector<std::vector<Eigen::MatrixXd>> local(demos.size());
  Eigen::Vector4d global_ref = Eigen::Vector4d::Zero();
  std::vector<Eigen::Vector4d> local_ref(P, Eigen::Vector4d::Zero());
  for (size_t d = 0; d < demos.size(); ++d) {
    const Eigen::MatrixXd xi = GlobalObservations(demos[d], options, global_ref);
    if (d == 0) global_ref = xi.block<4, 1>(din + 3, 0);
    local[d].resize(P);
    for (int j = 0; j < P; ++j) {
      // Eq. (1): ξ^(j) = A_j⁻¹ (ξ − b_j), with a moving frame's pose at each sample
      if (demos[d].moving(j)) {
        local[d][j].resize(xi.rows(), xi.cols());
        TaskFrame frame;
        for (int n = 0; n < static_cast<int>(xi.cols()); ++n) {
          MakeTaskFrameInto(demos[d].FrameAt(j, n), din, &frame);
          local[d][j].col(n) = ToLocal(frame, xi.col(n));
        }
      } else {
        local[d][j] = ToLocal(MakeTaskFrame(demos[d].frames[j], din), xi);
      }
      MakeQuaternionsContinuous(local[d][j], din + 3, local_ref[j]);
      if (d == 0) local_ref[j] = local[d][j].block<4, 1>(din + 3, 0);
    }
  }
  return local;
}

Eigen::VectorXi KMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, int num_clusters,
                       unsigned seed, int max_iterations, Eigen::MatrixXd* centers_out) {
  const int N = static_cast<int>(data.cols()), K = num_clusters;
  if (K < 1 || K > N) {
    throw std::invalid_argument("KMeans(): " + std::to_string(K) + " clusters for " +
                                std::to_string(N) + " points, expected 1..N");
  }
  std::mt19937 rng(seed);
  Eigen::MatrixXd centers(data.rows(), K);
  // k-means++: the first centre uniformly, the next ones with probability ∝ squared distance
  Eigen::VectorXd d2(N);
  int first = std::min(N - 1, static_cast<int>(Uniform(rng) * N));
  centers.col(0) = data.col(first);
  d2 = (data.colwise() - centers.col(0)).colwise().squaredNorm().transpose();
  for (int k = 1; k < K; ++k) {
    const double total = d2.sum();
    int pick = N - 1;
    if (total > 0.0) {
      const double u = Uniform(rng) * total;
      double acc = 0.0;
      for (int n = 0; n < N; ++n) {
        acc += d2(n);
        if (acc > u) {
          pick = n;
          break;
        }
      }
    } else {
      pick = std::min(N - 1, static_cast<int>(Uniform(rng) * N));
    }
    centers.col(k) = data.col(pick);
    d2 = d2.cwiseMin((data.colwise() - centers.col(k)).colwise().squaredNorm().transpose());
  }
  // Lloyd iterations
  Eigen::VectorXi labels = Eigen::VectorXi::Constant(N, -1);
  Eigen::VectorXd best(N);
  for (int it = 0; it < std::max(1, max_iterations); ++it) {
    bool changed = false;
    for (int n = 0; n < N; ++n) {
      int arg = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k) {
        const double dist = (data.col(n) - centers.col(k)).squaredNorm();
        if (dist < bd) {
          bd = dist;
          arg = k;
        }
      }
      best(n) = bd;
      if (labels(n) != arg) {
        labels(n) = arg;
        changed = true;
      }
    }
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(data.rows(), K);
    Eigen::VectorXi counts = Eigen::VectorXi::Zero(K);
    for (int n = 0; n < N; ++n) {
      sums.col(labels(n)) += data.col(n);
      ++counts(labels(n));
    }
    for (int k = 0; k < K; ++k) {
      if (counts(k) > 0) {
        centers.col(k) = sums.col(k) / counts(k);
      } else {
        // empty cluster: re-seed with the point farthest from its centre
        Eigen::Index far = 0;
        best.maxCoeff(&far);
        centers.col(k) = data.col(far);
        best(far) = 0.0;
        labels(far) = k;
        changed = true;
      }
    }
    if (!changed) break;
  }
  if (centers_out) *centers_out = centers;
  return labels;
}

Eigen::VectorXi Viterbi(const Eigen::Ref<const Eigen::MatrixXd>& log_emission,
                        const Eigen::Ref<const Eigen::VectorXd>& initial,
                        const Eigen::Ref<const Eigen::MatrixXd>& transition) {
  const int K = static_cast<int>(log_emission.rows()), T = static_cast<int>(log_emission.cols());
  const auto safe_log = [](double x) { return gauss::SafeLog(x); };
  Eigen::MatrixXd log_a(K, K);
  for (int r = 0; r < K; ++r)
    for (int c = 0; c < K; ++c) log_a(r, c) = safe_log(transition(r, c));
  Eigen::MatrixXd delta(K, T);
  Eigen::MatrixXi back(K, T);
  for (int i = 0; i < K; ++i) delta(i, 0) = safe_log(initial(i)) + log_emission(i, 0);
  for (int t = 1; t < T; ++t) {
    for (int i = 0; i < K; ++i) {
      double bv = kNegInf;
      int arg = 0;
      for (int j = 0; j < K; ++j) {
        const double v = delta(j, t - 1) + log_a(j, i);
        if (v > bv) {
          bv = v;
          arg = j;
        }
      }
      delta(i, t) = bv + log_emission(i, t);
      back(i, t) = arg;
    }
  }
  Eigen::VectorXi path(T);
  Eigen::Index last = 0;
  delta.col(T - 1).maxCoeff(&last);
  path(T - 1) = static_cast<int>(last);
  for (int t = T - 1; t > 0; --t) path(t - 1) = back(path(t), t);
  return path;
}

Eigen::MatrixXd TpLogEmission(const TpHsmm& model, const std::vector<Eigen::MatrixXd>& local) {
  const int K = model.num_states, P = model.num_frames;
  const int T = static_cast<int>(local.front().cols());
  Eigen::MatrixXd log_b = Eigen::MatrixXd::Zero(K, T);
  DensityScratch scratch;
  std::vector<detail::SampleColumns> local_t(P);
  for (int j = 0; j < P; ++j) local_t[j].Assign(local[j]);
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < P; ++j) {
      const gauss::Gaussian g(model.mu[j][i], model.sigma[j][i]);  // throws if not usable
      AddLogDensity(local_t[j], model.mu[j][i], g.llt(), &log_b, i, &scratch);
    }
  }
  return log_b;
}

std::vector<Demonstration> SelectFrames(const std::vector<Demonstration>& demos,
                                        const std::vector<int>& keep) {
  std::vector<Demonstration> out = demos;
  std::set<int> seen;
  for (Demonstration& d : out) {
    d.frames.clear();
    d.frame_tracks.clear();
  }
  for (const int j : keep) {
    if (!seen.insert(j).second) {
      throw std::invalid_argument("SelectFrames(): frame " + std::to_string(j) + " given twice");
    }
    for (size_t d = 0; d < demos.size(); ++d) {
      if (j < 0 || j >= static_cast<int>(demos[d].frames.size())) {
        throw std::invalid_argument("SelectFrames(): frame " + std::to_string(j) + " of " +
                                    std::to_string(demos[d].frames.size()));
      }
      out[d].frames.push_back(demos[d].frames[static_cast<size_t>(j)]);
      out[d].frame_tracks.push_back(
          demos[d].moving(j) ? demos[d].frame_tracks[static_cast<size_t>(j)] : Eigen::MatrixXd());
    }
  }
  return out;
}

std::vector<FrameInfo> FrameInfos(const std::vector<Demonstration>& demos,
                                  const LearnOptions& options) {
  const int P = static_cast<int>(demos.front().frames.size());
  std::vector<FrameInfo> info(static_cast<size_t>(P));
  for (int j = 0; j < P; ++j) {
    FrameInfo& f = info[static_cast<size_t>(j)];
    if (!options.frame_names.empty()) f.name = options.frame_names[static_cast<size_t>(j)];
    f.moving = demos.front().moving(j);
    // a static frame varied when some demonstration has it elsewhere than the first (beyond
    // what 9 significant digits in a file round away)
    const core::Pose& first = demos.front().frames[static_cast<size_t>(j)];
    f.varied = f.moving;
    for (const Demonstration& demo : demos) {
      const core::Pose& X = demo.frames[static_cast<size_t>(j)];
      f.varied |= (X.p - first.p).norm() > kFrameVariedTolerance ||
                  1.0 - std::abs(X.q.dot(first.q)) > kFrameVariedTolerance;
    }
  }
  return info;
}

TpHsmm LearnTpHsmm(const std::vector<Demonstration>& demos, const LearnOptions& options,
                   LearnReport* report) {
  ValidateInputs(demos, options);
  LearnReport local_report;
  LearnReport& rep = report ? *report : local_report;
  rep = LearnReport();

  const int K = options.num_states;
  const int P = static_cast<int>(demos.front().frames.size());
  const int din = options.phase_input ? 1 : kPoseDim;
  const int D = din + kPoseDim;
  const int M = static_cast<int>(demos.size());

  TpHsmm model;
  model.num_states = K;
  model.num_frames = P;
  model.dim = D;
  model.input_dim = din;
  const std::vector<std::string> pose_names = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  if (options.phase_input) {
    model.variable_names.push_back("s");
  } else {
    model.variable_names = pose_names;
  }
  for (const std::string& n : pose_names) model.variable_names.push_back("o" + n);

  // task-parameterized data, concatenated per frame (D × N_total)
  const std::vector<std::vector<Eigen::MatrixXd>> local = BuildLocalData(demos, options);
  std::vector<int> offset(M + 1, 0);
  for (int d = 0; d < M; ++d) offset[d + 1] = offset[d] + demos[d].size();
  const int Ntot = offset[M];
  std::vector<Eigen::MatrixXd> X(P, Eigen::MatrixXd(D, Ntot));
  Eigen::VectorXd tau(Ntot);
  for (int d = 0; d < M; ++d) {
    const int N = demos[d].size();
    for (int j = 0; j < P; ++j) X[j].middleCols(offset[d], N) = local[d][j];
    for (int n = 0; n < N; ++n) tau(offset[d] + n) = static_cast<double>(n) / (N - 1);
  }
  // regularisation: λ I + factor · diag(data variance of the frame)
  std::vector<Eigen::VectorXd> reg(P);
  for (int j = 0; j < P; ++j) {
    const Eigen::VectorXd mean = X[j].rowwise().mean();
    const Eigen::VectorXd var = (X[j].colwise() - mean).rowwise().squaredNorm() / Ntot;
    reg[j] = Eigen::VectorXd::Constant(D, options.reg_absolute) + options.reg_relative * var;
  }

  // initial hard assignment of every sample to a state
  Eigen::VectorXi labels(Ntot);
  if (options.init == InitMethod::kKBins) {
    for (int d = 0; d < M; ++d) {
      const int N = demos[d].size();
      for (int n = 0; n < N; ++n) labels(offset[d] + n) = std::min(K - 1, n * K / N);
    }
  } else {
    // k-means on the stacked frames, each feature standardised, clusters ordered by mean time
    Eigen::MatrixXd F(P * D, Ntot);
    for (int j = 0; j < P; ++j) F.middleRows(j * D, D) = X[j];
    const Eigen::VectorXd mean = F.rowwise().mean();
    F.colwise() -= mean;
    for (int r = 0; r < F.rows(); ++r) {
      const double sd = std::sqrt(F.row(r).squaredNorm() / Ntot);
      if (sd > 0.0) F.row(r) /= sd;
    }
    const Eigen::VectorXi raw = KMeans(F, K, options.seed, options.kmeans_iterations);
    std::vector<double> mean_tau(K, 0.0);
    std::vector<int> count(K, 0);
    for (int n = 0; n < Ntot; ++n) {
      mean_tau[raw(n)] += tau(n);
      ++count[raw(n)];
    }
    for (int k = 0; k < K; ++k) mean_tau[k] = count[k] ? mean_tau[k] / count[k] : 2.0;
    std::vector<int> order(K);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return mean_tau[a] < mean_tau[b]; });
    std::vector<int> rank(K);
    for (int k = 0; k < K; ++k) rank[order[k]] = k;
    for (int n = 0; n < Ntot; ++n) labels(n) = rank[raw(n)];
  }
  std::vector<detail::SampleColumns> Xt(P);  // one contiguous column per coordinate (kernels)
  for (int j = 0; j < P; ++j) Xt[j].Assign(X[j]);
  detail::MomentsScratch scratch;
  model.mu.assign(P, std::vector<Eigen::VectorXd>(K));
  model.sigma.assign(P, std::vector<Eigen::MatrixXd>(K));
  const SampleIndex index{&demos, &offset};
  for (int i = 0; i < K; ++i) {
    Eigen::VectorXd w = (labels.array() == i).cast<double>().matrix();
    if (w.sum() == 0.0) w.setOnes();  // an empty bin or cluster starts from all the data
    for (int j = 0; j < P; ++j) {
      FitGaussian(Xt[j], w, reg[j], &scratch, &model.mu[j][i], &model.sigma[j][i]);
      CheckFit(X[j], model.mu[j][i], model.sigma[j][i], i, j, index);
    }
  }
  // left-right HMM: π = [1, 0, ...], a_ii = 1 − K/N, a_i,i+1 = K/N (N = samples per demo)
  const double n_mean = static_cast<double>(Ntot) / M;
  const double step = std::min(1.0, K / n_mean);
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(K);
  initial(0) = 1.0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K, K);
  for (int i = 0; i < K - 1; ++i) {
    A(i, i) = 1.0 - step;
    A(i, i + 1) = step;
  }
  A(K - 1, K - 1) = 1.0;

  // EM (Baum–Welch, rescaled)
  ForwardBackward fb;
  SparseTransitions sparse_A;
  DensityScratch density_scratch;
  Eigen::MatrixXd log_b_all(K, Ntot);
  Eigen::MatrixXd gamma(K, Ntot);
  Eigen::MatrixXd xi_sum(K, K);
  Eigen::VectorXd gamma_first(K);
  auto e_step = [&]() {
    double ll = 0.0;
    xi_sum.setZero();
    gamma_first.setZero();
    TpLogEmissionAll(model, Xt, &density_scratch, &log_b_all);
    sparse_A.Build(A);
    for (int d = 0; d < M; ++d) {
      const auto log_b = log_b_all.middleCols(offset[d], demos[d].size());
      if (!RunForwardBackwardScaled(log_b, initial, sparse_A, &fb)) {
        RunForwardBackwardLog(log_b, initial, A, DemoName(demos[d], d), &fb);
      }
      ll += fb.log_likelihood;
      gamma.middleCols(offset[d], demos[d].size()) = fb.gamma;
      xi_sum += fb.xi_sum;
      gamma_first += fb.gamma.col(0);
    }
    return ll;
  };
  double ll = 0.0, ll_prev = 0.0;
  int iteration = 0;
  for (; iteration <= options.max_iterations; ++iteration) {
    ll = e_step();
    rep.log_likelihood.push_back(ll);
    if (options.progress) options.progress(iteration + 1, ll);
    if (iteration > 0 && ll - ll_prev < -kEmRoundOff * std::abs(ll_prev)) {
      // EM never lowers the likelihood: a decrease beyond round-off is a problem, not convergence
      rep.stop = EmStop::kLikelihoodDecreased;
      rep.likelihood_decrease = ll_prev - ll;
      break;
    }
    if (iteration > 0 && ll - ll_prev < options.tolerance * std::abs(ll_prev)) {
      rep.converged = true;
      rep.stop = EmStop::kConverged;
      break;
    }
    if (iteration == options.max_iterations) break;
    // M-step
    initial = gamma_first / M;
    for (int i = 0; i < K; ++i) {
      double out = 0.0;
      for (int d = 0; d < M; ++d) {
        out += gamma.block(i, offset[d], 1, demos[d].size() - 1).sum();
      }
      if (out > kMinStateWeight) A.row(i) = xi_sum.row(i) / xi_sum.row(i).sum();
    }
    for (int i = 0; i < K; ++i) {
      const Eigen::VectorXd w = gamma.row(i).transpose();
      if (w.sum() < kMinStateWeight) continue;
      for (int j = 0; j < P; ++j) {
        FitGaussian(Xt[j], w, reg[j], &scratch, &model.mu[j][i], &model.sigma[j][i]);
        CheckFit(X[j], model.mu[j][i], model.sigma[j][i], i, j, index);
      }
    }
    ll_prev = ll;
  }
  rep.iterations = static_cast<int>(rep.log_likelihood.size()) - 1;

  // mixing weights: normalised state occupancy
  model.initial = initial;
  model.mixing = gamma.rowwise().sum();
  model.mixing /= model.mixing.sum();

  // durations from every demonstration's Viterbi path, counted per demonstration; EM stops after
  // an E-step, so log_b_all holds the final model's emissions
  std::vector<std::vector<int>> runs(K);
  rep.viterbi.clear();
  for (int d = 0; d < M; ++d) {
    const Eigen::VectorXi path =
        Viterbi(log_b_all.middleCols(offset[d], demos[d].size()), initial, A);
    rep.viterbi.push_back(path);
    int length = 1;
    for (int n = 1; n <= path.size(); ++n) {
      if (n < path.size() && path(n) == path(n - 1)) {
        ++length;
      } else {
        runs[path(n - 1)].push_back(length);
        length = 1;
      }
    }
  }
  model.duration_mean.resize(K);
  model.duration_std.resize(K);
  for (int i = 0; i < K; ++i) {
    if (runs[i].empty()) {
      rep.states_without_segments.push_back(i);
      model.duration_mean(i) = n_mean / K;
      model.duration_std(i) = std::max(options.duration_std_floor, n_mean / (4.0 * K));
      continue;
    }
    const double n = static_cast<double>(runs[i].size());
    const double mean = std::accumulate(runs[i].begin(), runs[i].end(), 0.0) / n;
    double var = 0.0;
    for (int r : runs[i]) var += (r - mean) * (r - mean);
    var /= n;
    model.duration_mean(i) = mean;
    model.duration_std(i) = std::max(options.duration_std_floor, std::sqrt(var));
  }
  if (options.s_max > 0) {
    model.s_max = options.s_max;
  } else {
    const double longest =
        (model.duration_mean.array() + options.s_max_sigmas * model.duration_std.array())
            .maxCoeff();
    model.s_max = std::max(1, static_cast<int>(std::ceil(longest)));
  }
  // HSMM transitions: the HMM's without the diagonal, rows renormalised (no successor: zero row)
  model.transition = A;
  model.transition.diagonal().setZero();
  for (int i = 0; i < K; ++i) {
    const double s = model.transition.row(i).sum();
    if (s > 0.0) {
      model.transition.row(i) /= s;
    } else {
      model.transition.row(i).setZero();
    }
  }
  // sample period: median step over all demonstrations
  std::vector<double> steps;
  for (const Demonstration& demo : demos) {
    for (int n = 1; n < demo.size(); ++n) steps.push_back(demo.t(n) - demo.t(n - 1));
  }
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  model.dt = steps[steps.size() / 2];

  model.frames = FrameInfos(demos, options);
  // P(gripper closed | state i): the posterior-weighted mean of the annotation, when every
  // demonstration has one
  bool all_gripper = true;
  for (const Demonstration& demo : demos) all_gripper &= demo.gripper.size() == demo.size();
  if (all_gripper) {
    Eigen::VectorXd g(Ntot);
    for (int d = 0; d < M; ++d) g.segment(offset[d], demos[d].size()) = demos[d].gripper;
    model.gripper = (gamma * g).cwiseQuotient(gamma.rowwise().sum());
    model.gripper = model.gripper.cwiseMax(0.0).cwiseMin(1.0);
  }

  model.training.data_files = options.data_files;
  model.training.seed = options.seed;
  model.training.init = options.init == InitMethod::kKBins ? "kbins" : "kmeans";
  model.training.iterations = rep.iterations;
  model.training.log_likelihood = ll;
  model.training.reg_absolute = options.reg_absolute;
  model.training.reg_relative = options.reg_relative;
  model.training.phase_input = options.phase_input;
  return model;
}

}  // namespace teleassist::hsmm
