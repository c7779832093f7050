#pragma once

// Exact solutions used as oracles (shared/references/README.md).

#include "orthodyn/core/math.h"

namespace orthodyn::testing {

/// Torque-free symmetric body, J = diag(A, A, C) about its centre of mass, body angular velocity ω0
/// and attitude R0 at t = 0 (references §1; with R0 = I the paper's corrected closed form):
/// R(t) = exp(t j(L)/A) · R0 · exp(t (1/C − 1/A) C ω0,3 j(e3)), L = R0 J ω0.
inline Mat3 SymmetricBodyRotation(double A, double C, const Vec3& omega0, const Mat3& R0,
                                  double t) {
  const Vec3 L = R0 * Vec3(A * omega0.x(), A * omega0.y(), C * omega0.z());
  return ExpSkew(t * L / A) * R0 *
         ExpSkew(t * (1.0 / C - 1.0 / A) * C * omega0.z() * Vec3::UnitZ());
}

}  // namespace orthodyn::testing
