#include "orthodyn/core/math.h"

#include <Eigen/Geometry>
#include <cmath>

namespace orthodyn {

Mat3 ExpSkew(const Vec3& w) {
  const double theta2 = w.squaredNorm();
  const Mat3 W = Skew(w);
  double a;  // sin θ / θ
  double b;  // (1 − cos θ) / θ²
  if (theta2 < 1e-8) {
    // Taylor series: the closed forms lose all digits to cancellation here.
    a = 1.0 - theta2 / 6.0 * (1.0 - theta2 / 20.0);
    b = 0.5 * (1.0 - theta2 / 12.0 * (1.0 - theta2 / 30.0));
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    const double half = std::sin(0.5 * theta) / theta;
    b = 2.0 * half * half;  // 1 − cos θ = 2 sin²(θ/2), without cancellation
  }
  return Mat3::Identity() + a * W + b * W * W;
}

Mat3 RotationFromRpy(const Vec3& rpy) {
  const Eigen::AngleAxisd roll(rpy.x(), Vec3::UnitX());
  const Eigen::AngleAxisd pitch(rpy.y(), Vec3::UnitY());
  const Eigen::AngleAxisd yaw(rpy.z(), Vec3::UnitZ());
  return (yaw * pitch * roll).toRotationMatrix();
}

double OrthonormalityError(const Mat3& R) {
  return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
}

}  // namespace orthodyn
