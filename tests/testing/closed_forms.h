#pragma once

// Exact solutions used as oracles (shared/references/README.md).

#include "orthodyn/core/math.h"
#include "orthodyn/core/symmetric_body.h"

namespace orthodyn::testing {

/// Torque-free symmetric body (core/symmetric_body.h, where the library's benchmark reference
/// evaluates it too).
inline Mat3 SymmetricBodyRotation(double A, double C, const Vec3& omega0, const Mat3& R0,
                                  double t) {
  return orthodyn::SymmetricBodyRotation(A, C, omega0, R0, t);
}

}  // namespace orthodyn::testing
