#pragma once

// The explicit inverse of a body's 6×6 tangent inertia. Every joint row of the body needs M₆⁻¹ Aᵀ
// and every solve M₆⁻¹ ρ: one inverse per factorization turns those into small dense products,
// which vectorize, where a Cholesky factor needs two dependent triangular sweeps per column.

#include <Eigen/LU>

#include "orthodyn/core/types.h"

namespace orthodyn::internal {

/// True when the symmetric 3×3 matrix is positive definite (its leading minors are positive).
inline bool IsPositiveDefinite3(const Mat3& S) {
  const double minor2 = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  return S(0, 0) > 0.0 && minor2 > 0.0 && S.determinant() > 0.0;
}

/// inverse = M₆⁻¹ for M₆ = [P B; Bᵀ C] (rotation, translation blocks), by eliminating the
/// rotational block first, the order of a Cholesky factor: measured on a double pendulum of
/// dopri5 steps, the translation-first order (through the centroidal inertia P − B C⁻¹ Bᵀ) left a
/// run 4.5 times further from its half-step rerun (2.1e-13 against 4.5e-14 after 16 000 steps).
/// False, with `inverse` undefined, when M₆ is not positive definite.
inline bool InvertTangentInertia(const Mat6& M6, Mat6* inverse) {
  const Mat3 P = M6.topLeftCorner<3, 3>();
  if (!IsPositiveDefinite3(P)) return false;
  const Mat3 P_inverse = P.inverse();
  const Mat3 B = M6.topRightCorner<3, 3>();
  const Mat3 V = P_inverse * B;
  const Mat3 translational = M6.bottomRightCorner<3, 3>() - B.transpose() * V;
  if (!IsPositiveDefinite3(translational)) return false;
  const Mat3 T_inverse = translational.inverse();
  const Mat3 coupling = -V * T_inverse;
  inverse->topLeftCorner<3, 3>() = P_inverse - coupling * V.transpose();
  inverse->topRightCorner<3, 3>() = coupling;
  inverse->bottomLeftCorner<3, 3>() = coupling.transpose();
  inverse->bottomRightCorner<3, 3>() = T_inverse;
  return inverse->allFinite();
}

}  // namespace orthodyn::internal
