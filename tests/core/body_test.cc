#include "orthodyn/core/body.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// N = ∫ p̃ p̃ᵀ dm, so for point masses it is Σ mᵢ p̃ᵢ p̃ᵢᵀ: an independent oracle for the
// pseudo-inertia built from (m, c, J_G).
TEST(Body, PseudoInertiaEqualsSecondMomentOfPointMasses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mass(0.5, 2.0);
  double m = 0.0;
  Vec3 first = Vec3::Zero();
  Mat4 N_expected = Mat4::Zero();
  std::vector<std::pair<double, Vec3>> points;
  for (int i = 0; i < 7; ++i) {
    points.emplace_back(mass(rng), testing::RandomVector(rng, 0.8) + Vec3(0.3, -0.2, 0.1));
  }
  for (const auto& [mi, p] : points) {
    m += mi;
    first += mi * p;
    N_expected += mi * Homogeneous(p) * Homogeneous(p).transpose();
  }
  const Vec3 c = first / m;
  Mat3 J_G = Mat3::Zero();
  for (const auto& [mi, p] : points) {
    const Vec3 d = p - c;
    J_G += mi * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  const Body body("cloud", m, c, J_G);
  EXPECT_LE((body.N() - N_expected).norm(), 1e-13 * N_expected.norm());
  EXPECT_TRUE(body.warnings().empty());
}

TEST(Body, TangentInertiaIsTheSpatialInertiaAboutTheFrameOrigin) {
  const Vec3 c(0.1, -0.4, 0.25);
  const Body body("b", 3.0, c, Vec3(0.2, 0.3, 0.4).asDiagonal());
  // Kinetic energy ½ tr(Ẋ N Ẋᵀ) with Ẋ = [R j(ω) | R v] must equal ½ νᵀ M₆ ν for any R.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3 R = testing::RandomRotation(rng);
    const Vec3 w = testing::RandomVector(rng), v = testing::RandomVector(rng);
    Mat34 Xdot;
    Xdot << R * Skew(w), R * v;
    Vec6 nu;
    nu << w, v;
    const double T_matrix = 0.5 * (Xdot * body.N() * Xdot.transpose()).trace();
    const double T_tangent = 0.5 * nu.dot(body.tangent_inertia() * nu);
    EXPECT_NEAR(T_matrix, T_tangent, 1e-14 * T_matrix);
  }
}

TEST(Body, RejectsNonPositiveMass) {
  const Mat3 J = Mat3::Identity();
  EXPECT_THAT([&] { Body("arm", 0.0, Vec3::Zero(), J); },
              ThrowsMessage<ModelError>(HasSubstr("body 'arm': mass must be positive, got 0")));
  EXPECT_THAT([&] { Body("arm", -1.5, Vec3::Zero(), J); },
              ThrowsMessage<ModelError>(HasSubstr("mass must be positive, got -1.5")));
}

TEST(Body, RejectsNonFiniteNumbers) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Mat3 J = Mat3::Identity();
  EXPECT_THAT([&] { Body("a", nan, Vec3::Zero(), J); },
              ThrowsMessage<ModelError>(HasSubstr("body 'a': mass is not finite")));
  EXPECT_THAT([&] { Body("b", 1.0, Vec3(0, inf, 0), J); },
              ThrowsMessage<ModelError>(HasSubstr("body 'b': centre of mass is not finite")));
  Mat3 J_nan = J;
  J_nan(1, 2) = nan;
  EXPECT_THAT([&] { Body("c", 1.0, Vec3::Zero(), J_nan); },
              ThrowsMessage<ModelError>(HasSubstr("body 'c': inertia is not finite")));
}

TEST(Body, RejectsUnsymmetricInertia) {
  Mat3 J = Mat3::Identity();
  J(0, 1) = 0.1;
  EXPECT_THAT([&] { Body("plate", 1.0, Vec3::Zero(), J); },
              ThrowsMessage<ModelError>(HasSubstr("body 'plate': inertia is not symmetric")));
}

TEST(Body, RejectsNegativePrincipalMoment) {
  EXPECT_THAT([&] { Body("rod", 1.0, Vec3::Zero(), Vec3(-0.1, 1.0, 1.0).asDiagonal()); },
              ThrowsMessage<ModelError>(HasSubstr(
                  "body 'rod': inertia has a negative principal moment (principal moments -0.1")));
}

// kInertiaRoundOff is 16 ε relative to max |λ| (body.cc): far below it is round-off, far above a
// real violation.
TEST(Body, NegativeMomentWithinRoundOffCountsAsZero) {
  const Body rod("rod", 1.0, Vec3::Zero(), Vec3(-1e-30, 1.0, 1.0).asDiagonal());
  EXPECT_EQ(rod.principal_moments()(0), -1e-30);  // reported as computed
  ASSERT_EQ(rod.warnings().size(), 1u);
  EXPECT_THAT(rod.warnings()[0], HasSubstr("body 'rod': zero principal moment"));
  EXPECT_FALSE(rod.has_definite_tangent_inertia());
  // 1e-13 relative is ≈ 30 times the tolerance: in the data, not in the arithmetic
  EXPECT_THAT([&] { Body("rod", 1.0, Vec3::Zero(), Vec3(-1e-13, 1.0, 1.0).asDiagonal()); },
              ThrowsMessage<ModelError>(HasSubstr("negative principal moment")));
}

// A rod's inertia written in rotated axes: the rotation's rounding leaves a principal moment of
// O(ε) of either sign where the rod has none, which must count as zero, never as negative.
TEST(Body, RotatedRodIsARodWhateverTheRounding) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 R = testing::RandomRotation(rng);
    const Mat3 J = R * Vec3(0.0, 0.3, 0.3).asDiagonal() * R.transpose();
    const PrincipalMoments p = ComputePrincipalMoments(J);
    EXPECT_FALSE(p.has_negative()) << p.ToString();
    EXPECT_TRUE(p.has_zero()) << p.ToString();
    EXPECT_NO_THROW(Body("rod", 1.0, Vec3::Zero(), J));
  }
}

TEST(Body, PrincipalMomentsClassifyTheInertia) {
  const PrincipalMoments antenna =
      ComputePrincipalMoments(Vec3(-3.5e-8, 3.5e-8, 9.1e-8).asDiagonal());
  EXPECT_TRUE(antenna.has_negative());
  EXPECT_FALSE(antenna.is_physical());
  EXPECT_EQ(antenna.ToString(), "principal moments -3.5e-08, 3.5e-08, 9.1e-08 kg m²");
  const PrincipalMoments flat = ComputePrincipalMoments(Vec3(1.0, 1.0, 3.0).asDiagonal());
  EXPECT_FALSE(flat.has_negative());
  EXPECT_TRUE(flat.violates_triangle_inequality());
  EXPECT_FALSE(flat.is_physical());
  // a rod: zero is physical
  EXPECT_TRUE(ComputePrincipalMoments(Vec3(0.0, 1.0, 1.0).asDiagonal()).is_physical());
}

// Finite but too large: m·g, J·ω² and the KKT pivots would overflow, and every energy be NaN.
TEST(Body, RejectsNumbersTooLargeToComputeWith) {
  const Mat3 J = Mat3::Identity();
  EXPECT_THAT([&] { Body("heavy", 1e308, Vec3::Zero(), J); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("body 'heavy': mass 1e+308 kg is too large to compute with"),
                        HasSubstr("m·g = inf N"))));
  EXPECT_THAT([&] { Body("far", 1.0, Vec3(1e200, 0.0, 0.0), J); },
              ThrowsMessage<ModelError>(HasSubstr(
                  "body 'far': inertia about the body origin is too large to compute with")));
  EXPECT_THAT([&] { Body("wide", 1.0, Vec3::Zero(), 1e200 * J); },
              ThrowsMessage<ModelError>(HasSubstr("body 'wide': inertia about the body origin")));
  // the bound itself: √(largest double), whose square is finite
  EXPECT_TRUE(std::isfinite(Body::kMaxMagnitude * Body::kMaxMagnitude));
  EXPECT_NO_THROW(Body("star", 1e150, Vec3::Zero(), 1e150 * J));
}

TEST(Body, WarnsWhenTheTriangleInequalityFails) {
  const Body body("flat", 1.0, Vec3::Zero(), Vec3(1.0, 1.0, 3.0).asDiagonal());
  ASSERT_EQ(body.warnings().size(), 1u);
  EXPECT_THAT(body.warnings()[0],
              HasSubstr("body 'flat': inertia violates the triangle inequality"));
  EXPECT_THAT(body.warnings()[0], HasSubstr("3 > 1 + 1"));
  EXPECT_TRUE(body.has_definite_tangent_inertia());
  // N is indefinite: K0 = diag(1.5, 1.5, -0.5).
  EXPECT_NEAR(body.K0()(2, 2), -0.5, 1e-15);
}

TEST(Body, WarnsOnZeroPrincipalMoment) {
  const Body rod("rod", 1.0, Vec3::Zero(), Vec3(0.0, 0.5, 0.5).asDiagonal());
  ASSERT_EQ(rod.warnings().size(), 1u);
  EXPECT_THAT(rod.warnings()[0], HasSubstr("body 'rod': zero principal moment"));
  EXPECT_FALSE(rod.has_definite_tangent_inertia());
}

}  // namespace
}  // namespace orthodyn
