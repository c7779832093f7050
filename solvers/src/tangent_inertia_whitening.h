#pragma once

// The whitening of a body's 6×6 tangent inertia, W = L⁻¹ for M₆ = L Lᵀ. With each joint's block
// of A = G T taken as B = A Wᵀ, the Schur path's products are S = A M₆⁻¹ Aᵀ = B Bᵀ and
// M₆⁻¹ ρ = Wᵀ (W ρ): one block per joint where A and M₆⁻¹ Aᵀ were two (at 10⁵ bodies one array
// fewer to write and read at every factorization), no inverse of M₆, and B costs a triangular
// product where M₆⁻¹ Aᵀ cost a full one.

#include <Eigen/Core>

#include "cholesky_factor_inverse.h"
#include "orthodyn/core/types.h"

namespace orthodyn::internal {

/// W = L⁻¹, lower triangular with its strict upper part zero (so that dense products with it
/// are exact), for the Cholesky factor L of M₆ in the order (ω, v): the rotational block first,
/// which measured more accurate than the translation-first order through the centroidal inertia
/// (on a double pendulum of dopri5 steps, 4.5e-14 against 2.1e-13 from its half-step rerun after
/// 16 000 steps). False, with W undefined, when M₆ is not positive definite.
inline bool WhitenTangentInertia(const Mat6& M6, Mat6* W) {
  *W = M6;
  double inverse_diagonal[kTangentDim];
  int failed_column = 0;
  double failed_pivot = 0.0;
  if (!InvertCholeskyFactor<kTangentDim>(W->data(), kTangentDim, inverse_diagonal, &failed_column,
                                         &failed_pivot)) {
    return false;
  }
  W->triangularView<Eigen::StrictlyUpper>().setZero();
  return W->allFinite();
}

/// B = A Wᵀ in place for the m × 6 column-major block A (M = m, or Eigen::Dynamic) and W lower
/// triangular: column c of B is Σ_{k ≤ c} W_ck A(:, k), so going from the last column to the
/// first each column of A is read before it is overwritten.
template <int M>
inline void WhitenJacobianBlock(const Mat6& W, int m, double* a) {
  const int rows = M == Eigen::Dynamic ? m : M;
  for (int r = 0; r < rows; ++r) {
    double* row = a + r;
    for (int c = kTangentDim - 1; c >= 0; --c) {
      double sum = 0.0;
      for (int k = 0; k <= c; ++k) sum += W(c, k) * row[rows * k];
      row[rows * c] = sum;
    }
  }
}

}  // namespace orthodyn::internal
