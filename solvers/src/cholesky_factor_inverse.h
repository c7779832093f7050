#pragma once

// The inverse of a Cholesky factor, formed in place: the diagonal blocks of the block-tree factor
// and the whitening of each body's tangent inertia.

#include <Eigen/Core>
#include <cmath>

namespace orthodyn::internal {

/// D = L⁻¹ for L the lower Cholesky factor of the symmetric m × m block D (column-major), in place:
/// the lower part is read and written, the strict upper part neither. Every later use of the
/// factor multiplies by L⁻¹, a dense product, where L itself would need a dependent substitution
/// with a division per row. M = m, or Eigen::Dynamic; inverse_diagonal has m entries. False at the
/// first pivot that is not positive and finite, with its column and value.
template <int M>
inline bool InvertCholeskyFactor(double* D, int m, double* inverse_diagonal, int* failed_column,
                                 double* failed_pivot) {
  const int rows = M == Eigen::Dynamic ? m : M;
#pragma GCC unroll 6
  for (int c = 0; c < rows; ++c) {
    double pivot = D[c + rows * c];
    for (int p = 0; p < c; ++p) pivot -= D[c + rows * p] * D[c + rows * p];
    if (!(pivot > 0.0) || !std::isfinite(pivot)) {
      *failed_column = c;
      *failed_pivot = pivot;
      return false;
    }
    // √p and 1/p do not depend on each other: the next column waits for one of them, not for
    // a square root and then a division (the pivots of a chain are one dependent sequence).
    const double inverse = std::sqrt(pivot) * (1.0 / pivot);
    inverse_diagonal[c] = inverse;
#pragma GCC unroll 6
    for (int r = c + 1; r < rows; ++r) {
      double value = D[r + rows * c];
      for (int p = 0; p < c; ++p) value -= D[r + rows * p] * D[c + rows * p];
      D[r + rows * c] = value * inverse;
    }
  }
  // L⁻¹ column by column, top down: X_cc = 1 / L_cc, X_rc = −(Σ_{c ≤ p < r} L_rp X_pc) / L_rr.
  // Entry (r, c) is read as L before it is overwritten by X, and the columns right of c, still L,
  // are what it reads of row r; L's diagonal is only ever needed as its inverse.
#pragma GCC unroll 6
  for (int c = 0; c < rows; ++c) {
    const double x_cc = inverse_diagonal[c];
#pragma GCC unroll 6
    for (int r = c + 1; r < rows; ++r) {
      double sum = D[r + rows * c] * x_cc;
      for (int p = c + 1; p < r; ++p) sum += D[r + rows * p] * D[p + rows * c];
      D[r + rows * c] = -sum * inverse_diagonal[r];
    }
    D[c + rows * c] = x_cc;
  }
  return true;
}

}  // namespace orthodyn::internal
