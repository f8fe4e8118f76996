#include "teleassist/control/finite_horizon_lqt.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "checks.hpp"

namespace teleassist::control {
namespace {

// In-place symmetrisation without an aliasing temporary.
void Symmetrize(Eigen::MatrixXd& X) {
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < X.cols(); ++j) {
      const double m = 0.5 * (X(i, j) + X(j, i));
      X(i, j) = m;
      X(j, i) = m;
    }
  }
}

// Plain loops on fixed N below, fully unrolled (gcc does not unroll the triangular ones by itself:
// 2.6x fewer instructions for N = 6).
#if defined(__GNUC__) && !defined(__clang__)
#define TELEASSIST_UNROLL _Pragma("GCC unroll 8")
#else
#define TELEASSIST_UNROLL
#endif

/// X's strict upper triangle replaced by the lower one.
template <int N, typename M>
void MirrorLower(M* X) {
  TELEASSIST_UNROLL
  for (int j = 1; j < N; ++j) {
    TELEASSIST_UNROLL
    for (int i = 0; i < j; ++i) (*X)(i, j) = (*X)(j, i);
  }
}

// S⁻¹ of a small symmetric positive definite S (its lower triangle is read) by S = L D Lᵀ with L
// unit lower triangular: M = L⁻¹, S⁻¹ = Mᵀ D⁻¹ M. No square roots and one division per column:
// the solve's steps are a chain through this inverse, and a sqrt-free factorisation shortens it
// (8 % of the step's time against L Lᵀ). Returns false when S is not positive definite (or has a
// NaN). Used for SetReference's precisions and for S_t in the recursion.
template <int N, typename In, typename Out>
bool SpdInverse(const In& S, Out* S_inv) {
  double L[N][N] = {}, E[N][N] = {}, inv_d[N];
  // E(i, j) = L(i, j) d_j
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    double d = S(j, j);
    TELEASSIST_UNROLL
    for (int k = 0; k < j; ++k) d -= L[j][k] * E[j][k];
    if (!(d > 0.0)) return false;  // not positive definite (or NaN)
    inv_d[j] = 1.0 / d;
    TELEASSIST_UNROLL
    for (int i = j + 1; i < N; ++i) {
      double v = S(i, j);
      TELEASSIST_UNROLL
      for (int k = 0; k < j; ++k) v -= L[i][k] * E[j][k];
      E[i][j] = v;
      L[i][j] = v * inv_d[j];
    }
  }
  // M = L⁻¹ (unit lower triangular), column by column; W(k, j) = M(k, j) / d_k
  double M[N][N] = {}, W[N][N] = {};
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    M[j][j] = 1.0;
    W[j][j] = inv_d[j];
    TELEASSIST_UNROLL
    for (int i = j + 1; i < N; ++i) {
      double v = -L[i][j];
      TELEASSIST_UNROLL
      for (int k = j + 1; k < i; ++k) v -= L[i][k] * M[k][j];
      M[i][j] = v;
      W[i][j] = v * inv_d[i];
    }
  }
  // S⁻¹(i, j) = Σ_{k >= max(i, j)} M(k, i) M(k, j) / d_k
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    TELEASSIST_UNROLL
    for (int i = j; i < N; ++i) {
      double v = 0.0;
      TELEASSIST_UNROLL
      for (int k = i; k < N; ++k) v += M[k][i] * W[k][j];
      (*S_inv)(i, j) = v;
      (*S_inv)(j, i) = v;
    }
  }
  return true;
}

/// Two doubles (one SSE2 register; GCC/Clang vector extension).
typedef double Packet __attribute__((vector_size(2 * sizeof(double))));

/// {a[i], b[i]} (unpcklpd / unpckhpd; building the packet from elements costs 2 % more per solve).
template <int kI>
Packet Interleave(const Packet& a, const Packet& b) {
#if defined(__clang__)
  return __builtin_shufflevector(a, b, kI, 2 + kI);
#else
  typedef long long Mask __attribute__((vector_size(sizeof(Packet))));
  return __builtin_shuffle(a, b, Mask{kI, 2 + kI});
#endif
}

/// An N×N matrix stored column-major with each column padded to whole packets (rows past N stay
/// zero), for the fixed-size recursion: every elementwise blend and product below then runs on
/// whole packets with the operation order written out (Eigen's fixed-size products of 6×6 blocks
/// took 1.4x the instructions of PackedProduct).
template <int N>
struct PackedBlock {
  static constexpr int kPackets = (N + 1) / 2;  // per column
  static constexpr int kLd = 2 * kPackets;      // leading dimension
  static constexpr int kAll = kPackets * N;     // packets in the matrix
  alignas(16) double v[kLd * N] = {};

  double& operator()(int i, int j) { return v[j * kLd + i]; }
  double operator()(int i, int j) const { return v[j * kLd + i]; }
  Packet packet(int q) const {
    Packet x;
    std::memcpy(&x, v + 2 * q, sizeof x);
    return x;
  }
  void set_packet(int q, const Packet& x) { std::memcpy(v + 2 * q, &x, sizeof x); }
};

/// B = src (N×N, column-major with leading dimension N).
template <int N>
void LoadPacked(const double* src, PackedBlock<N>* B) {
  if constexpr (PackedBlock<N>::kLd == N) {
    std::memcpy(B->v, src, sizeof B->v);
  } else {
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i < N; ++i) (*B)(i, j) = src[j * N + i];
    }
  }
}

/// C = base − A·op(B) (base = nullptr: C = A·op(B)), op(B) = B or Bᵀ (kTransposeB), column by
/// column: C_j = Σ_k A_k op(B)(k, j) in k order. kLower computes only the packets that hold the
/// lower triangle (for a symmetric result that MirrorLower completes): two thirds of the work for
/// N = 6.
template <int N, bool kTransposeB = false, bool kLower = false>
void PackedProduct(const PackedBlock<N>& A, const PackedBlock<N>& B, const PackedBlock<N>* base,
                   PackedBlock<N>* C) {
  constexpr int kP = PackedBlock<N>::kPackets;
  TELEASSIST_UNROLL
  for (int j = 0; j < N; ++j) {
    const int q0 = kLower ? j / 2 : 0;  // the packet holding row j
    Packet acc[kP] = {};
    TELEASSIST_UNROLL
    for (int k = 0; k < N; ++k) {
      const double b_kj = kTransposeB ? B(j, k) : B(k, j);
      const Packet b = {b_kj, b_kj};
      TELEASSIST_UNROLL
      for (int q = q0; q < kP; ++q) acc[q] += A.packet(k * kP + q) * b;
    }
    TELEASSIST_UNROLL
    for (int q = q0; q < kP; ++q) {
      C->set_packet(j * kP + q, base ? base->packet(j * kP + q) - acc[q] : acc[q]);
    }
  }
}

/// dst = Bᵀ, dst column-major with leading dimension `ld` (kLd, or N for a gain). For even N by
/// 2×2 blocks (two shuffles each) instead of N² scalar copies.
template <int N>
void TransposePacked(const PackedBlock<N>& B, double* dst, int ld) {
  if constexpr (N % 2 == 0) {
    constexpr int kP = PackedBlock<N>::kPackets;
    TELEASSIST_UNROLL
    for (int bj = 0; bj < kP; ++bj) {
      TELEASSIST_UNROLL
      for (int bi = 0; bi < kP; ++bi) {
        // rows 2bi, 2bi + 1 of columns 2bj and 2bj + 1 become columns 2bi, 2bi + 1 of dst
        const Packet c0 = B.packet(2 * bj * kP + bi), c1 = B.packet((2 * bj + 1) * kP + bi);
        const Packet r0 = Interleave<0>(c0, c1), r1 = Interleave<1>(c0, c1);
        std::memcpy(dst + 2 * bi * ld + 2 * bj, &r0, sizeof r0);
        std::memcpy(dst + (2 * bi + 1) * ld + 2 * bj, &r1, sizeof r1);
      }
    }
  } else {
    TELEASSIST_UNROLL
    for (int j = 0; j < N; ++j) {
      TELEASSIST_UNROLL
      for (int i = 0; i < N; ++i) dst[j * ld + i] = B(j, i);
    }
  }
}

/// y = A x (N), summed in column order, in packets.
template <int N>
Eigen::Matrix<double, N, 1> PackedTimes(const PackedBlock<N>& A,
                                        const Eigen::Matrix<double, N, 1>& x) {
  constexpr int kP = PackedBlock<N>::kPackets;
  Packet acc[kP] = {};
  TELEASSIST_UNROLL
  for (int k = 0; k < N; ++k) {
    const Packet b = {x(k), x(k)};
    TELEASSIST_UNROLL
    for (int q = 0; q < kP; ++q) acc[q] += A.packet(k * kP + q) * b;
  }
  alignas(16) double y[2 * kP];
  std::memcpy(y, acc, sizeof y);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(y);
}

}  // namespace

FiniteHorizonLqt::FiniteHorizonLqt(int horizon, int dim, double dt, double r) {
  Reset(horizon, dim, dt, r);
}

void FiniteHorizonLqt::Reset(int horizon, int dim, double dt, double r) {
  if (horizon < 2) {
    throw std::invalid_argument("FiniteHorizonLqt::Reset(): horizon must be >= 2 steps, got " +
                                std::to_string(horizon));
  }
  detail::RequirePositive("FiniteHorizonLqt::Reset()", "r", r);
  sys_ = MakeDoubleIntegrator(dim, dt);  // checks dim and dt
  horizon_ = horizon;
  dim_ = dim;
  dt_ = dt;
  r_ = r;
  const int n = dim, n2 = 2 * dim;
  mu_.assign(horizon, Eigen::VectorXd::Zero(n));
  Lambda_.assign(horizon, Eigen::MatrixXd::Identity(n, n));
  K_.assign(horizon, Eigen::MatrixXd::Zero(n, n2));
  k_.assign(horizon, Eigen::VectorXd::Zero(n));
  P_.setZero(n2, n2);
  P_next_.setZero(n2, n2);
  PB_.setZero(n2, n);
  S_.setZero(n, n);
  BtPA_.setZero(n, n2);
  k_tmp_.setZero(n);
  p_.setZero(n2);
  p_next_.setZero(n2);
  llt_n_ = Eigen::LLT<Eigen::MatrixXd>(n);
  llt_n_.compute(Eigen::MatrixXd::Identity(n, n));
}

void FiniteHorizonLqt::SetReference(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  static constexpr const char* kFn = "FiniteHorizonLqt::SetReference()";
  if (t < 0 || t >= horizon_) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                " outside the horizon [0, " + std::to_string(horizon_) + ")");
  }
  detail::RequireShape(kFn, "mu", mu.rows(), mu.cols(), dim_, 1);
  detail::RequireShape(kFn, "Sigma", Sigma.rows(), Sigma.cols(), dim_, dim_);
  if (!mu.allFinite() || !Sigma.allFinite()) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": mean or covariance is not finite");
  }
  if (SetPrecisionFixed(t, Sigma)) {
    mu_[t] = mu;
    return;
  }
  llt_n_.compute(Sigma);
  if (llt_n_.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": covariance is not positive definite");
  }
  // Q_t position block Σ⁻¹ by Cholesky solves against the identity
  Lambda_[t].setIdentity();
  llt_n_.solveInPlace(Lambda_[t]);
  Symmetrize(Lambda_[t]);
  mu_[t] = mu;
}

template <int N>
bool FiniteHorizonLqt::SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  using MatN = Eigen::Matrix<double, N, N>;
  const MatN S = 0.5 * (Sigma + Sigma.transpose());
  MatN S_inv;
  if (!SpdInverse<N>(S, &S_inv)) {
    throw std::invalid_argument("FiniteHorizonLqt::SetReference(): step " + std::to_string(t) +
                                ": covariance is not positive definite");
  }
  Eigen::Map<MatN>(Lambda_[t].data()) = S_inv;  // exactly symmetric by construction
  return true;
}

bool FiniteHorizonLqt::SetPrecisionFixed(int t, const Eigen::Ref<const Eigen::MatrixXd>& Sigma) {
  switch (dim_) {
    case 1:
      return SetPrecisionFixed<1>(t, Sigma);
    case 2:
      return SetPrecisionFixed<2>(t, Sigma);
    case 3:
      return SetPrecisionFixed<3>(t, Sigma);
    case 6:
      return SetPrecisionFixed<6>(t, Sigma);
    default:
      return false;
  }
}

void FiniteHorizonLqt::SetReferencePrecision(int t, const Eigen::Ref<const Eigen::VectorXd>& mu,
                                             const Eigen::Ref<const Eigen::MatrixXd>& Lambda) {
  static constexpr const char* kFn = "FiniteHorizonLqt::SetReferencePrecision()";
  if (t < 0 || t >= horizon_) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                " outside the horizon [0, " + std::to_string(horizon_) + ")");
  }
  detail::RequireShape(kFn, "mu", mu.rows(), mu.cols(), dim_, 1);
  detail::RequireShape(kFn, "Lambda", Lambda.rows(), Lambda.cols(), dim_, dim_);
  if (!mu.allFinite() || !Lambda.allFinite()) {
    throw std::invalid_argument(std::string(kFn) + ": step " + std::to_string(t) +
                                ": mean or precision is not finite");
  }
  Lambda_[t] = Lambda;
  Symmetrize(Lambda_[t]);
  mu_[t] = mu;
}

void FiniteHorizonLqt::Solve() {
  switch (dim_) {
    case 1:
      return SolveFixed<1>();
    case 2:
      return SolveFixed<2>();
    case 3:
      return SolveFixed<3>();
    case 6:
      return SolveFixed<6>();
    default:
      return SolveDynamic();
  }
}

// The recursion of the file comment on fixed-size n×n blocks (PackedBlock, unrolled products).
// With P = [[X, Y], [Yᵀ, Z]] (X, Z symmetric) and a = h²/2:
//   PB = P B = [aX + hY; aYᵀ + hZ],  S_t = R + aPB₁ + hPB₂
//   G = BᵀPA = [G₁, G₂] = [PB₁ᵀ, hPB₁ᵀ + PB₂ᵀ],  K_t = S⁻¹G = [K₁, K₂]
//   X' = X − G₁ᵀK₁ + Λ_t,  Y' = hX + Y − G₁ᵀK₂,  Z' = h²X + h(Y + Yᵀ) + Z − G₂ᵀK₂
//   k_t = S⁻¹ Bᵀp,  p' = Aᵀp − Gᵀ k_t + Λ_t μ_t   (K_tᵀ Bᵀp = Gᵀ S⁻¹ Bᵀp)
// A and B never appear as matrices: the double integrator is the same on every axis, so their
// products are the scalar blends above, done in one pass over the packets. G₁ᵀ = aX + hY and
// G₂ᵀ = hG₁ᵀ + aYᵀ + hZ are blended directly (equal to the transposes bit for bit, X and Z being
// exactly symmetric), so that every product has a plain left factor: K_tᵀ = Gᵀ S⁻¹ (S⁻¹ from the
// square-root-free inverse; triangular solves on Gᵀ instead took as many instructions and 15 %
// more time, their steps being one dependency chain). X and Z are made exactly symmetric again
// from their lower triangles.
template <int N>
void FiniteHorizonLqt::SolveFixed() {
  using Block = PackedBlock<N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  const int T = horizon_;
  const double h = dt_, a = 0.5 * dt_ * dt_, hh = dt_ * dt_;
  const double aa = a * a, ah = a * h;
  Block X, Y, Z, Yt, Lambda, G1t, G2t, S, S_inv, K1t, K2t, X_pre, Y_pre, Z_pre;
  LoadPacked<N>(Lambda_[T - 1].data(), &X);
  VecN p1 = PackedTimes<N>(X, Eigen::Map<const VecN>(mu_[T - 1].data())), p2 = VecN::Zero();
  K_[T - 1].setZero();
  k_[T - 1].setZero();
  for (int t = T - 2; t >= 0; --t) {
    TransposePacked<N>(Y, Yt.v, Block::kLd);
    LoadPacked<N>(Lambda_[t].data(), &Lambda);
    // G₁ᵀ = aX + hY, G₂ᵀ = hG₁ᵀ + aYᵀ + hZ, S = R + a²X + ah(Y + Yᵀ) + h²Z (exactly symmetric),
    // and the parts of X', Y', Z' before the products
    TELEASSIST_UNROLL
    for (int q = 0; q < Block::kAll; ++q) {
      const Packet x = X.packet(q), y = Y.packet(q), yt = Yt.packet(q), z = Z.packet(q);
      const Packet yyt = y + yt, g1t = a * x + h * y;
      S.set_packet(q, aa * x + ah * yyt + hh * z);
      G1t.set_packet(q, g1t);
      G2t.set_packet(q, h * g1t + a * yt + h * z);
      X_pre.set_packet(q, x + Lambda.packet(q));
      Y_pre.set_packet(q, y + h * x);
      Z_pre.set_packet(q, z + hh * x + h * yyt);
    }
    TELEASSIST_UNROLL
    for (int i = 0; i < N; ++i) S(i, i) += r_;
    SpdInverse<N>(S, &S_inv);  // S >= r·I: always succeeds
    // K_tᵀ = [G₁ G₂]ᵀ S⁻¹ (S⁻¹ symmetric) and k_t = S⁻¹ Bᵀp
    PackedProduct<N>(G1t, S_inv, nullptr, &K1t);
    PackedProduct<N>(G2t, S_inv, nullptr, &K2t);
    TransposePacked<N>(K1t, K_[t].data(), N);
    TransposePacked<N>(K2t, K_[t].data() + N * N, N);
    Eigen::Map<VecN> k(k_[t].data());
    k = PackedTimes<N>(S_inv, a * p1 + h * p2);
    // p' = Aᵀp − Gᵀ k + Λ μ
    const VecN g1 = PackedTimes<N>(G1t, k);
    const VecN g2 = PackedTimes<N>(G2t, k);
    p2 += h * p1 - g2;
    p1 -= g1;
    p1 += PackedTimes<N>(Lambda, Eigen::Map<const VecN>(mu_[t].data()));
    // P' = AᵀPA − GᵀK + Q
    PackedProduct<N, true, true>(G1t, K1t, &X_pre, &X);  // symmetric: lower triangle, mirrored
    PackedProduct<N, true, true>(G2t, K2t, &Z_pre, &Z);
    PackedProduct<N, true>(G1t, K2t, &Y_pre, &Y);
    MirrorLower<N>(&X);
    MirrorLower<N>(&Z);
  }
}

void FiniteHorizonLqt::SolveDynamic() {
  const int n = dim_;
  const int T = horizon_;
  const double h = dt_, a = 0.5 * dt_ * dt_;
  // terminal cost-to-go: P_{T−1} = Q_{T−1}, p_{T−1} = Q_{T−1} μ̄_{T−1}
  P_.setZero();
  P_.topLeftCorner(n, n) = Lambda_[T - 1];
  p_.setZero();
  p_.head(n).noalias() = Lambda_[T - 1] * mu_[T - 1];
  K_[T - 1].setZero();
  k_[T - 1].setZero();
  // The recursion of the file comment, written on n×n blocks so that A = [[I, hI], [0, I]] and
  // B = [[aI], [hI]] (a = h²/2) cost O(n²) instead of dense 2n×2n products.
  for (int t = T - 2; t >= 0; --t) {
    const Eigen::Ref<const Eigen::MatrixXd> P11 = P_.topLeftCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P12 = P_.topRightCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P21 = P_.bottomLeftCorner(n, n);
    const Eigen::Ref<const Eigen::MatrixXd> P22 = P_.bottomRightCorner(n, n);
    // PB = P B (2n×n)
    PB_.topRows(n) = a * P11 + h * P12;
    PB_.bottomRows(n) = a * P21 + h * P22;
    // S_t = R + Bᵀ P B
    S_ = a * PB_.topRows(n) + h * PB_.bottomRows(n);
    S_.diagonal().array() += r_;
    Symmetrize(S_);
    llt_n_.compute(S_);
    // G = Bᵀ P A = (PB)ᵀ A = [(PB)_1ᵀ, h (PB)_1ᵀ + (PB)_2ᵀ]  (n×2n)
    BtPA_.leftCols(n) = PB_.topRows(n).transpose();
    BtPA_.rightCols(n) = h * PB_.topRows(n).transpose() + PB_.bottomRows(n).transpose();
    // K_t = S⁻¹ G, k_t = S⁻¹ Bᵀ p
    K_[t] = BtPA_;
    llt_n_.solveInPlace(K_[t]);
    k_[t] = a * p_.head(n) + h * p_.tail(n);
    llt_n_.solveInPlace(k_[t]);
    // P_t = Q_t + AᵀPA − Gᵀ K_t (= Q_t + AᵀP(A − BK_t)), AᵀPA by blocks
    Eigen::Ref<Eigen::MatrixXd> N11 = P_next_.topLeftCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N12 = P_next_.topRightCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N21 = P_next_.bottomLeftCorner(n, n);
    Eigen::Ref<Eigen::MatrixXd> N22 = P_next_.bottomRightCorner(n, n);
    N11 = P11;
    N12 = h * P11 + P12;
    N21 = h * P11 + P21;
    N22 = (h * h) * P11 + h * (P12 + P21) + P22;
    P_next_.noalias() -= BtPA_.transpose().lazyProduct(K_[t]);  // small: no GEMM blocking
    N11 += Lambda_[t];
    Symmetrize(P_next_);
    // p_t = Q_t μ̄_t + (A − B K_t)ᵀ p = Q_t μ̄_t + Aᵀp − K_tᵀ (Bᵀp)
    p_next_.head(n) = p_.head(n);
    p_next_.tail(n) = h * p_.head(n) + p_.tail(n);
    k_tmp_ = a * p_.head(n) + h * p_.tail(n);
    p_next_.noalias() -= K_[t].transpose() * k_tmp_;
    p_next_.head(n).noalias() += Lambda_[t] * mu_[t];
    std::swap(P_, P_next_);
    std::swap(p_, p_next_);
  }
}

void FiniteHorizonLqt::Control(int t, const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> u) const {
  u.noalias() = -K_[t] * x;
  u += k_[t];
}

void FiniteHorizonLqt::Rollout(const Eigen::Ref<const Eigen::VectorXd>& x0, Eigen::MatrixXd* states,
                               Eigen::MatrixXd* inputs) const {
  detail::RequireShape("FiniteHorizonLqt::Rollout()", "x0", x0.rows(), x0.cols(), 2 * dim_, 1);
  states->resize(2 * dim_, horizon_);
  inputs->resize(dim_, horizon_);
  states->col(0) = x0;
  for (int t = 0; t < horizon_; ++t) {
    Control(t, states->col(t), inputs->col(t));
    if (t + 1 < horizon_) {
      states->col(t + 1).noalias() = sys_.A * states->col(t);
      states->col(t + 1).noalias() += sys_.B * inputs->col(t);
    }
  }
}

double FiniteHorizonLqt::Cost(const Eigen::Ref<const Eigen::MatrixXd>& states,
                              const Eigen::Ref<const Eigen::MatrixXd>& inputs) const {
  static constexpr const char* kFn = "FiniteHorizonLqt::Cost()";
  detail::RequireShape(kFn, "states", states.rows(), states.cols(), 2 * dim_, horizon_);
  if (inputs.rows() != dim_ || (inputs.cols() != horizon_ && inputs.cols() != horizon_ - 1)) {
    throw std::invalid_argument(
        std::string(kFn) + ": inputs is " + detail::Shape(inputs.rows(), inputs.cols()) +
        ", expected " + detail::Shape(dim_, horizon_) + " or " + detail::Shape(dim_, horizon_ - 1));
  }
  double cost = 0.0;
  for (int t = 0; t < horizon_; ++t) {
    const Eigen::VectorXd e = states.col(t).head(dim_) - mu_[t];
    cost += e.dot(Lambda_[t] * e);
  }
  for (int t = 0; t + 1 < horizon_; ++t) cost += r_ * inputs.col(t).squaredNorm();
  return cost;
}

}  // namespace teleassist::control
