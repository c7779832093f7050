#pragma once

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// j(w): the skew matrix with j(w) v = w × v.
inline Mat3 Skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

/// The inverse of Skew on the skew part: vee(A) = w for A = j(w); for a general A it returns the
/// vector of ½ (A − Aᵀ).
inline Vec3 Vee(const Mat3& A) {
  return 0.5 * Vec3(A(2, 1) - A(1, 2), A(0, 2) - A(2, 0), A(1, 0) - A(0, 1));
}

/// exp(j(w)), by Rodrigues' formula with a series near w = 0 so that it stays accurate to
/// round-off.
ORTHODYN_EXPORT Mat3 ExpSkew(const Vec3& w);

/// URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll) (fixed axes x, y, z).
ORTHODYN_EXPORT Mat3 RotationFromRpy(const Vec3& rpy);

/// max_kl |(RᵀR − I)_kl|: how far R is from orthonormal.
ORTHODYN_EXPORT double OrthonormalityError(const Mat3& R);

/// The homogeneous point p̃ = [p; 1].
inline Vec4 Homogeneous(const Vec3& p) { return Vec4(p.x(), p.y(), p.z(), 1.0); }

}  // namespace orthodyn
