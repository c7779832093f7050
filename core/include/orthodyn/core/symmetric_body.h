#pragma once

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// The exact attitude of a torque-free symmetric body, inertia J = diag(A, A, C) about its centre
/// of mass, body angular velocity ω₀ and attitude R₀ at t = 0 (shared/references/README.md §1;
/// with R₀ = I the paper's corrected closed form, DESIGN.md §1):
///   R(t) = exp(t j(L)/A) · R₀ · exp(t (1/C − 1/A) C ω₀,₃ j(e₃)),  L = R₀ J ω₀.
/// The reference of the symmetric-top benchmark (a top on a fixed point at its centre of mass).
ORTHODYN_EXPORT Mat3 SymmetricBodyRotation(double A, double C, const Vec3& omega0, const Mat3& R0,
                                           double t);

}  // namespace orthodyn
