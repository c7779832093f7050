#include "orthodyn/core/invariants.h"

#include <gtest/gtest.h>

#include <random>

#include "orthodyn/core/math.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

// Classical rigid-body formulas, independent of the pseudo-inertia: T = ½ m |v_G|² + ½ ω·J_G ω and
// L = m x_G × v_G + R J_G Rᵀ ω (world axes).
TEST(Invariants, MatchTheClassicalRigidBodyFormulas) {
  std::mt19937 rng(5);
  const Vec3 c(0.3, -0.1, 0.2);
  const Mat3 J_G = Vec3(0.5, 0.7, 1.1).asDiagonal();
  const double m = 2.5;
  const Model model = testing::SingleBody(Body("b", m, c, J_G), Vec3(0, 0, -9.81));
  State s(model);
  const Mat3 R = testing::RandomRotation(rng);
  const Vec3 a = testing::RandomVector(rng), w = testing::RandomVector(rng),
             v = testing::RandomVector(rng);
  s.SetBody(BodyIndex(0), R, a, w, v, VelocityFrame::kWorldAxes);
  const Vec3 x_G = R * c + a;
  const Vec3 v_G = v + w.cross(R * c);
  const double T = 0.5 * m * v_G.squaredNorm() + 0.5 * w.dot(R * J_G * R.transpose() * w);
  EXPECT_NEAR(KineticEnergy(model, s), T, 1e-14 * T);
  EXPECT_LE((LinearMomentum(model, s) - m * v_G).norm(), 1e-14 * m * v_G.norm());
  const Vec3 L = m * x_G.cross(v_G) + R * J_G * R.transpose() * w;
  EXPECT_LE((AngularMomentum(model, s) - L).norm(), 1e-14 * L.norm());
  ASSERT_TRUE(PotentialEnergy(model, s).has_value());
  EXPECT_NEAR(*PotentialEnergy(model, s), m * 9.81 * x_G.z(), 1e-14 * m * 9.81);
}

}  // namespace
}  // namespace orthodyn
