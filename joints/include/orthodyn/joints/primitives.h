#pragma once

#include <Eigen/Core>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn::primitives {

// The classical joint primitives (Haug 1989) on x = vec([R | a]); all are polynomials of degree ≤ 2
// in x (DESIGN §2). Each writes whole blocks so that a joint is a short table of primitives.

/// ∂(X p̃)/∂vec(X) = p̃ᵀ ⊗ I₃ (3 × 12), times `sign`, written into G (3 × 12).
ORTHODYN_EXPORT void PointJacobian(const Vec3& p, double sign, Eigen::Ref<Eigen::MatrixXd> G);

/// The world position X p̃ of body point p.
inline Vec3 Point(const Eigen::Ref<const Mat34>& X, const Vec3& p) {
  return X.leftCols<3>() * p + X.col(3);
}

}  // namespace orthodyn::primitives
