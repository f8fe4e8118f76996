#pragma once
/// @file
/// Preallocated Cholesky factorisations that are safe to copy. Eigen's LLT(n) allocates but leaves
/// info() uninitialised until compute(), so copying one (vector::assign of n copies) or moving it
/// reads an indeterminate enum: undefined behaviour, which UBSan reports as "load of value ...,
/// which is not a valid value for type 'ComputationInfo'". Internal to hsmm.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace teleassist::hsmm::detail {

/// An n×n LLT holding the factorisation of the identity (info() Success). Every user computes its
/// own factorisation before reading one, so the identity is never seen: it only makes the object
/// copyable, with the storage of the size it will hold (compute() then does not allocate).
inline Eigen::LLT<Eigen::MatrixXd> PreparedLlt(Eigen::Index n) {
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  llt.compute(Eigen::MatrixXd::Identity(n, n));
  return llt;
}

}  // namespace teleassist::hsmm::detail
