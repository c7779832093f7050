#include "orthodyn/core/body.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"

namespace orthodyn {
namespace {

// A principal moment with |λ| ≤ kInertiaRoundOff · max|λ| is indistinguishable from 0 and counts
// as 0. Why 16 ε: by Weyl's inequality a symmetric perturbation E moves every eigenvalue by at
// most ‖E‖₂, and the J_G a body is built from carries ‖E‖₂ of a few ε·‖J_G‖₂ = a few ε·max|λ|:
// rotating an inertia into body axes (R J Rᵀ, two products of a rotation known to ε) costs ≈ 2ε,
// summing a handful of merged links and their parallel-axis terms ≈ 1ε each (the terms are
// positive semi-definite, so their norms add up to the sum's), and the symmetric eigensolver's
// backward error is a small multiple of ε. 16 ε ≈ 3.6e-15 covers these with room; anything more
// negative is in the data, not in the arithmetic (a moment of −1e−30 next to 1 is round-off; the
// −3.5e−8 of a 9.1e−8 antenna is not).
constexpr double kInertiaRoundOff = 16.0 * std::numeric_limits<double>::epsilon();

std::string FormatMatrix(const Mat3& J) {
  return fmt::format("[{}], [{}], [{}]", fmt::streamed(J.row(0)), fmt::streamed(J.row(1)),
                     fmt::streamed(J.row(2)));
}

}  // namespace

const double Body::kMaxMagnitude = std::sqrt(std::numeric_limits<double>::max());

std::string PrincipalMoments::ToString() const {
  return fmt::format("principal moments {:.6g}, {:.6g}, {:.6g} kg m²", values(0), values(1),
                     values(2));
}

PrincipalMoments ComputePrincipalMoments(const Mat3& inertia_G) {
  const Mat3 J = 0.5 * (inertia_G + inertia_G.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> eig(J, Eigen::EigenvaluesOnly);
  PrincipalMoments p;
  p.values = eig.eigenvalues();  // ascending
  p.zero_tolerance = kInertiaRoundOff * p.values.cwiseAbs().maxCoeff();
  return p;
}

void Body::ValidateMassProperties(const std::string& name, double mass, const Vec3& com,
                                  const Mat3& J) {
  if (!std::isfinite(mass)) {
    throw ModelError(fmt::format("Body(): body '{}': mass is not finite (got {})", name, mass));
  }
  if (!com.allFinite()) {
    throw ModelError(fmt::format("Body(): body '{}': centre of mass is not finite (got [{}])", name,
                                 fmt::streamed(com.transpose())));
  }
  if (!J.allFinite()) {
    throw ModelError(fmt::format("Body(): body '{}': inertia is not finite (got [{}])", name,
                                 fmt::streamed(J.reshaped().transpose())));
  }
  if (!(mass > 0.0)) {
    throw ModelError(
        fmt::format("Body(): body '{}': mass must be positive, got {} kg", name, mass));
  }
  // Finite is not enough: the solvers and the energies multiply the model's numbers by each other
  // and by the state (m·g, m·g·z, J·ω², the pivots of the KKT factor). Below √(largest double)
  // any product of two of them is finite; mass 1e308 would make m·g infinite and every energy NaN.
  if (mass > kMaxMagnitude) {
    throw ModelError(fmt::format(
        "Body(): body '{}': mass {:g} kg is too large to compute with (m·g = {:g} N for g = 9.81 "
        "m/s²); the largest mass accepted is {:.3g} kg (√ of the largest double, so that a product "
        "of two such numbers stays finite)",
        name, mass, mass * 9.81, kMaxMagnitude));
  }
  const double scale = std::max(J.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const double asymmetry = (J - J.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * scale) {
    throw ModelError(
        fmt::format("Body(): body '{}': inertia is not symmetric (|J - Jᵀ| = {:.3g}; got rows {})",
                    name, asymmetry, FormatMatrix(J)));
  }
  // J_A = J_G + m (|c|² I − c cᵀ) and m c enter the mass matrix; each entry must stay below the
  // same bound (the trace in K0 = ½ tr(J_A) I − J_A then stays finite too).
  const Mat3 J_A = J + mass * (com.squaredNorm() * Mat3::Identity() - com * com.transpose());
  const double largest_J_A =
      J_A.allFinite() ? J_A.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
  if (!(largest_J_A <= kMaxMagnitude)) {
    throw ModelError(fmt::format(
        "Body(): body '{}': inertia about the body origin is too large to compute with "
        "(J_A = J_G + m (|c|² I - c cᵀ) has an entry of magnitude {:g} kg m², from mass {:g} kg, "
        "centre of mass [{}] m and J_G rows {}); the largest accepted is {:.3g} (√ of the largest "
        "double, so that a product of two such numbers stays finite)",
        name, largest_J_A, mass, fmt::streamed(com.transpose()), FormatMatrix(J), kMaxMagnitude));
  }
  const double largest_mc = (mass * com).cwiseAbs().maxCoeff();
  if (!(largest_mc <= kMaxMagnitude)) {
    throw ModelError(fmt::format(
        "Body(): body '{}': first moment m c = {:g} kg m is too large to compute with (mass {:g} "
        "kg, centre of mass [{}] m); the largest accepted is {:.3g}",
        name, largest_mc, mass, fmt::streamed(com.transpose()), kMaxMagnitude));
  }
}

Body::Body(std::string name, double mass, const Vec3& com, const Mat3& inertia_G)
    : name_(std::move(name)), mass_(mass), com_(com) {
  Validate(inertia_G);
  J_G_ = 0.5 * (inertia_G + inertia_G.transpose());
  const Mat3 J_A = inertia_A();
  N_.setZero();
  N_.topLeftCorner<3, 3>() = 0.5 * J_A.trace() * Mat3::Identity() - J_A;
  N_.topRightCorner<3, 1>() = mass_ * com_;
  N_.bottomLeftCorner<1, 3>() = mass_ * com_.transpose();
  N_(3, 3) = mass_;
  if (tangent_definite_) {
    tangent_definite_ = Eigen::LLT<Mat6>(tangent_inertia()).info() == Eigen::Success;
  }
}

Mat3 Body::inertia_A() const {
  return J_G_ + mass_ * (com_.squaredNorm() * Mat3::Identity() - com_ * com_.transpose());
}

Mat6 Body::tangent_inertia() const {
  Mat6 M6;
  // A particle turning freely: rows meet it only at its centre, so this block never enters the
  // Schur complement or a force; the mass keeps M₆ scaled like its translational block.
  M6.topLeftCorner<3, 3>() = turns_freely_ ? Mat3(mass_ * Mat3::Identity()) : inertia_A();
  M6.topRightCorner<3, 3>() = mass_ * Skew(com_);
  M6.bottomLeftCorner<3, 3>() = -mass_ * Skew(com_);
  M6.bottomRightCorner<3, 3>() = mass_ * Mat3::Identity();
  return M6;
}

void Body::LetTurnFreely() {
  ORTHODYN_DEMAND(particle_);
  tangent_definite_ = true;
  turns_freely_ = true;
}

void Body::Validate(const Mat3& J) {
  ValidateMassProperties(name_, mass_, com_, J);
  const PrincipalMoments moments = ComputePrincipalMoments(J);
  principal_moments_ = moments.values;
  const Vec3& p = principal_moments_;
  if (moments.has_negative()) {
    throw ModelError(fmt::format(
        "Body(): body '{}': inertia has a negative principal moment ({}); a physical inertia has "
        "all principal moments >= 0 (up to round-off, {:.3g} here)",
        name_, moments.ToString(), moments.zero_tolerance));
  }
  tangent_definite_ = !moments.has_zero();
  particle_ = J.isZero(0.0) && com_.isZero(0.0);
  if (!tangent_definite_ && !particle_) {
    warnings_.push_back(
        fmt::format("body '{}': zero principal moment ({}): N is singular, and the body has no "
                    "inertia about one axis",
                    name_, moments.ToString()));
  }
  // The largest moment must not exceed the sum of the other two; C > A + B makes K_G, and so N,
  // indefinite (DESIGN §1). Real files do this; the motion is still defined, so only warn.
  if (moments.violates_triangle_inequality()) {
    warnings_.push_back(fmt::format(
        "body '{}': inertia violates the triangle inequality ({}: {:.6g} > {:.6g} + {:.6g}): N is "
        "indefinite, no physical body has this inertia",
        name_, moments.ToString(), p(2), p(0), p(1)));
  }
}

}  // namespace orthodyn
