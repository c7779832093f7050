#pragma once

#include "orthodyn/export.h"

namespace orthodyn {

/// Jacobi's elliptic functions of argument u and parameter m = k² (A&S 16.1), the closed form of
/// a free asymmetric body's rotation (torque_free_body.h).
struct JacobiElliptic {
  double sn = 0.0;
  double cn = 1.0;
  double dn = 1.0;
};

/// sn, cn and dn of u for 0 ≤ m ≤ 1, by the arithmetic–geometric mean (A&S 16.4.3); m = 1 gives
/// tanh u and sech u.
/// @throws std::invalid_argument for m outside [0, 1] or a non-finite u.
ORTHODYN_EXPORT JacobiElliptic JacobiSnCnDn(double u, double m);

/// The complete elliptic integral of the first kind K(m) = F(π/2 | m), the quarter period of sn,
/// for 0 ≤ m < 1.
ORTHODYN_EXPORT double EllipticK(double m);

/// The incomplete elliptic integral of the first kind F(φ | m) = ∫₀^φ (1 − m sin²θ)^{-1/2} dθ for
/// any real φ and 0 ≤ m < 1 (Carlson's R_F): the inverse of the amplitude, sn(F(φ | m)) = sin φ.
ORTHODYN_EXPORT double EllipticF(double phi, double m);

}  // namespace orthodyn
