#include "teleassist/control/dare.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "checks.hpp"

namespace teleassist::control {
namespace {

void CheckSizes(const char* fn, const Eigen::Ref<const Eigen::MatrixXd>& A,
                const Eigen::Ref<const Eigen::MatrixXd>& B,
                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                const Eigen::Ref<const Eigen::MatrixXd>& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n < 1 || m < 1) throw std::invalid_argument(std::string(fn) + ": A and B must not be empty");
  detail::RequireShape(fn, "A", A.rows(), A.cols(), n, n);
  detail::RequireShape(fn, "B", B.rows(), B.cols(), n, m);
  detail::RequireShape(fn, "Q", Q.rows(), Q.cols(), n, n);
  detail::RequireShape(fn, "R", R.rows(), R.cols(), m, m);
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw std::invalid_argument(std::string(fn) + ": A, B, Q or R has a non-finite entry");
  }
}

Eigen::MatrixXd Symmetric(const Eigen::MatrixXd& X) { return 0.5 * (X + X.transpose()); }

}  // namespace

double DareResidual(const Eigen::Ref<const Eigen::MatrixXd>& A,
                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                    const Eigen::Ref<const Eigen::MatrixXd>& R,
                    const Eigen::Ref<const Eigen::MatrixXd>& X) {
  CheckSizes("DareResidual()", A, B, Q, R);
  detail::RequireShape("DareResidual()", "X", X.rows(), X.cols(), A.rows(), A.rows());
  const Eigen::MatrixXd XA = X * A;
  const Eigen::MatrixXd BtXA = B.transpose() * XA;
  const Eigen::MatrixXd S = R + B.transpose() * X * B;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  const Eigen::MatrixXd res = A.transpose() * XA - X - BtXA.transpose() * ldlt.solve(BtXA) + Q;
  const double scale = std::max(X.norm(), Q.norm());
  return scale > 0.0 ? res.norm() / scale : res.norm();
}

DareResult SolveDare(const Eigen::Ref<const Eigen::MatrixXd>& A,
                     const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q,
                     const Eigen::Ref<const Eigen::MatrixXd>& R, const DareOptions& options) {
  static constexpr const char* kFn = "SolveDare()";
  CheckSizes(kFn, A, B, Q, R);
  const Eigen::Index n = A.rows();
  const Eigen::LLT<Eigen::MatrixXd> R_llt(Symmetric(R));
  if (R_llt.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(kFn) + ": R is not positive definite");
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // SDA initial values: A_0 = A, G_0 = B R⁻¹ Bᵀ, H_0 = Q
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = Symmetric(B * R_llt.solve(B.transpose()));
  Eigen::MatrixXd Hk = Symmetric(Q);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  Eigen::MatrixXd Y(n, n), Z(n, n), H_next(n, n);
  double change = std::numeric_limits<double>::infinity();
  bool converged = false;
  int k = 0;
  while (k < options.max_iterations) {
    ++k;
    // W_k = I + G_k H_k; Y = W⁻¹ A_k, Z = W⁻¹ G_k
    lu.compute(I + Gk * Hk);
    Y = lu.solve(Ak);
    Z = lu.solve(Gk);
    // H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k,  G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,  A_{k+1} = A_k W⁻¹ A_k
    H_next = Symmetric(Hk + Ak.transpose() * Hk * Y);
    Gk = Symmetric(Gk + Ak * Z * Ak.transpose());
    Ak = Ak * Y;
    if (!H_next.allFinite()) break;
    const double scale = H_next.norm();
    change = (H_next - Hk).norm() / (scale > 0.0 ? scale : 1.0);
    Hk.swap(H_next);
    // stop on a relative change at round-off, or once A_k (whose norm carries the error factor
    // ρ(A − BK)^(2^k)) has vanished
    if (change <= options.tolerance || Ak.norm() <= options.tolerance * (1.0 + A.norm())) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    throw std::invalid_argument(std::string(kFn) + ": no stabilising solution after " +
                                std::to_string(k) + " doubling steps (relative change " +
                                std::to_string(change) +
                                "); is (A, B) stabilisable and (A, Q) detectable?");
  }
  DareResult result;
  result.X = Hk;
  result.iterations = k;
  // K = (R + BᵀXB)⁻¹ BᵀXA
  const Eigen::LLT<Eigen::MatrixXd> S_llt(Symmetric(R + B.transpose() * Hk * B));
  result.K = S_llt.solve(B.transpose() * Hk * A);
  result.residual = DareResidual(A, B, Q, R, result.X);
  const Eigen::MatrixXd Acl = A - B * result.K;
  const Eigen::VectorXcd eigenvalues =
      Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
  result.spectral_radius = eigenvalues.array().abs().maxCoeff();
  if (!(result.spectral_radius < 1.0)) {
    throw std::invalid_argument(
        std::string(kFn) + ": the solution found is not stabilising (" +
        "spectral radius of A − BK = " + std::to_string(result.spectral_radius) +
        "); is (A, Q) detectable?");
  }
  return result;
}

}  // namespace teleassist::control
