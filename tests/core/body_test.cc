#include "orthodyn/core/body.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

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

TEST(Body, UrdfInertialRotatesTheInertiaIntoBodyAxes) {
  UrdfInertial in;
  in.mass = 2.0;
  in.xyz = Vec3(0.1, 0.2, 0.3);
  in.rpy = Vec3(0.0, 0.0, M_PI / 2);  // inertial x along body y
  in.ixx = 1.0;
  in.iyy = 2.0;
  in.izz = 2.5;
  const Body body = Body::FromUrdfInertial("link", in);
  EXPECT_NEAR(body.inertia_G()(0, 0), 2.0, 1e-15);
  EXPECT_NEAR(body.inertia_G()(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(body.inertia_G()(2, 2), 2.5, 1e-15);
  EXPECT_EQ(body.com(), in.xyz);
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
