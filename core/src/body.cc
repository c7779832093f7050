#include "orthodyn/core/body.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"

namespace orthodyn {
namespace {

// Principal moments below this fraction of the largest count as zero: URDF exporters write
// round-off such as -1e-20 for a moment that is meant to vanish.
constexpr double kRelativeMomentTolerance = 1e-12;

bool AllFinite(const Vec3& v) { return v.allFinite(); }

}  // namespace

Body::Body(std::string name, double mass, const Vec3& com, const Mat3& inertia_G)
    : name_(std::move(name)), mass_(mass), com_(com) {
  Validate(inertia_G);
  J_G_ = 0.5 * (inertia_G + inertia_G.transpose());
  const double m = mass_;
  const Vec3& c = com_;
  J_A_ = J_G_ + m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  K0_ = 0.5 * J_A_.trace() * Mat3::Identity() - J_A_;
  N_.setZero();
  N_.topLeftCorner<3, 3>() = K0_;
  N_.topRightCorner<3, 1>() = m * c;
  N_.bottomLeftCorner<1, 3>() = m * c.transpose();
  N_(3, 3) = m;
  M6_.topLeftCorner<3, 3>() = J_A_;
  M6_.topRightCorner<3, 3>() = m * Skew(c);
  M6_.bottomLeftCorner<3, 3>() = -m * Skew(c);
  M6_.bottomRightCorner<3, 3>() = m * Mat3::Identity();
  if (tangent_definite_) tangent_definite_ = Eigen::LLT<Mat6>(M6_).info() == Eigen::Success;
}

void Body::Validate(const Mat3& J) {
  if (!std::isfinite(mass_)) {
    throw ModelError(fmt::format("Body(): body '{}': mass is not finite (got {})", name_, mass_));
  }
  if (!AllFinite(com_)) {
    throw ModelError(fmt::format("Body(): body '{}': centre of mass is not finite (got [{}])",
                                 name_, fmt::streamed(com_.transpose())));
  }
  if (!J.allFinite()) {
    throw ModelError(fmt::format("Body(): body '{}': inertia is not finite (got [{}])", name_,
                                 fmt::streamed(J.reshaped().transpose())));
  }
  if (!(mass_ > 0.0)) {
    throw ModelError(
        fmt::format("Body(): body '{}': mass must be positive, got {} kg", name_, mass_));
  }
  const double scale = std::max(J.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const double asymmetry = (J - J.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * scale) {
    throw ModelError(
        fmt::format("Body(): body '{}': inertia is not symmetric (|J - Jᵀ| = {:.3g}; got rows "
                    "[{}], [{}], [{}])",
                    name_, asymmetry, fmt::streamed(J.row(0)), fmt::streamed(J.row(1)),
                    fmt::streamed(J.row(2))));
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(J, Eigen::EigenvaluesOnly);
  principal_moments_ = eig.eigenvalues();  // ascending
  const double largest = std::max(principal_moments_(2), 0.0);
  const double zero_tol = kRelativeMomentTolerance * std::max(largest, 1e-300);
  const Vec3& p = principal_moments_;
  if (p(0) < -zero_tol) {
    throw ModelError(fmt::format(
        "Body(): body '{}': inertia has a negative principal moment (principal moments {:.6g}, "
        "{:.6g}, {:.6g} kg m²); a physical inertia has all principal moments >= 0",
        name_, p(0), p(1), p(2)));
  }
  tangent_definite_ = p(0) > zero_tol;
  if (!tangent_definite_) {
    warnings_.push_back(fmt::format(
        "body '{}': zero principal moment (principal moments {:.6g}, {:.6g}, {:.6g} kg m²): "
        "N is singular, and the body has no inertia about one axis",
        name_, p(0), p(1), p(2)));
  }
  // The largest moment must not exceed the sum of the other two; C > A + B makes K_G, and so N,
  // indefinite (DESIGN §1). Real files do this; the motion is still defined, so only warn.
  if (p(2) > p(0) + p(1) + zero_tol) {
    warnings_.push_back(fmt::format(
        "body '{}': inertia violates the triangle inequality (principal moments {:.6g}, {:.6g}, "
        "{:.6g} kg m²: {:.6g} > {:.6g} + {:.6g}): N is indefinite, no physical body has this "
        "inertia",
        name_, p(0), p(1), p(2), p(2), p(0), p(1)));
  }
}

Body Body::FromUrdfInertial(std::string name, const UrdfInertial& in) {
  const Vec3 rpy = in.rpy;
  if (!rpy.allFinite()) {
    throw ModelError(fmt::format("Body(): body '{}': inertial rpy is not finite (got [{}])", name,
                                 fmt::streamed(rpy.transpose())));
  }
  Mat3 J_inertial;
  J_inertial << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Mat3 J_body = J_inertial;
  if (J_inertial.allFinite()) {
    const Mat3 R = RotationFromRpy(rpy);
    J_body = R * J_inertial * R.transpose();
  }
  return Body(std::move(name), in.mass, in.xyz, J_body);
}

}  // namespace orthodyn
