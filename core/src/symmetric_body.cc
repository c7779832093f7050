#include "orthodyn/core/symmetric_body.h"

#include "orthodyn/core/math.h"

namespace orthodyn {

Mat3 SymmetricBodyRotation(double A, double C, const Vec3& omega0, const Mat3& R0, double t) {
  const Vec3 L = R0 * Vec3(A * omega0.x(), A * omega0.y(), C * omega0.z());
  return ExpSkew(t * L / A) * R0 *
         ExpSkew(t * (1.0 / C - 1.0 / A) * C * omega0.z() * Vec3::UnitZ());
}

}  // namespace orthodyn
