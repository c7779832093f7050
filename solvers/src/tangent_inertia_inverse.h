#pragma once

// The explicit inverse of a body's 6×6 tangent inertia. Every joint row of the body needs M₆⁻¹ Aᵀ
// and every solve M₆⁻¹ ρ: one inverse per factorization turns those into small dense products,
// which vectorize, where a Cholesky factor needs two dependent triangular sweeps per column.

#include <Eigen/Core>

#include "orthodyn/core/types.h"

namespace orthodyn::internal {

/// inverse = S⁻¹ for a symmetric 3×3 S by its cofactors, false when S is not positive definite
/// (its leading minors S₀₀, the 2×2 one, which is the cofactor c₂₂, and det S are not all
/// positive): the definiteness test and the inverse share one set of products.
inline bool InvertPositiveDefinite3(const Mat3& S, Mat3* inverse) {
  const double c00 = S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
  const double c01 = S(0, 2) * S(1, 2) - S(0, 1) * S(2, 2);
  const double c02 = S(0, 1) * S(1, 2) - S(0, 2) * S(1, 1);
  const double c11 = S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2);
  const double c12 = S(0, 1) * S(0, 2) - S(0, 0) * S(1, 2);
  const double c22 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1);
  const double det = S(0, 0) * c00 + S(0, 1) * c01 + S(0, 2) * c02;
  if (!(S(0, 0) > 0.0 && c22 > 0.0 && det > 0.0)) return false;
  const double f = 1.0 / det;
  *inverse << f * c00, f * c01, f * c02, f * c01, f * c11, f * c12, f * c02, f * c12, f * c22;
  return true;
}

/// inverse = M₆⁻¹ for M₆ = [P B; Bᵀ C] (rotation, translation blocks), by eliminating the
/// rotational block first, the order of a Cholesky factor: measured on a double pendulum of
/// dopri5 steps, the translation-first order (through the centroidal inertia P − B C⁻¹ Bᵀ) left a
/// run 4.5 times further from its half-step rerun (2.1e-13 against 4.5e-14 after 16 000 steps).
/// False, with `inverse` undefined, when M₆ is not positive definite.
inline bool InvertTangentInertia(const Mat6& M6, Mat6* inverse) {
  Mat3 P_inverse;
  if (!InvertPositiveDefinite3(M6.topLeftCorner<3, 3>(), &P_inverse)) return false;
  const Mat3 B = M6.topRightCorner<3, 3>();
  const Mat3 V = P_inverse * B;
  const Mat3 translational = M6.bottomRightCorner<3, 3>() - B.transpose() * V;
  Mat3 T_inverse;
  if (!InvertPositiveDefinite3(translational, &T_inverse)) return false;
  const Mat3 coupling = -V * T_inverse;
  inverse->topLeftCorner<3, 3>() = P_inverse - coupling * V.transpose();
  inverse->topRightCorner<3, 3>() = coupling;
  inverse->bottomLeftCorner<3, 3>() = coupling.transpose();
  inverse->bottomRightCorner<3, 3>() = T_inverse;
  return inverse->allFinite();
}

}  // namespace orthodyn::internal
