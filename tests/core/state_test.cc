#include "orthodyn/core/state.h"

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

TEST(State, WorldAndBodyVelocitiesDescribeTheSameMotion) {
  std::mt19937 rng(11);
  const Mat3 R = testing::RandomRotation(rng);
  const Vec3 w_body = testing::RandomVector(rng), v_body = testing::RandomVector(rng);
  State a(1), b(1);
  a.SetBody(BodyIndex(0), R, Vec3(1, 2, 3), w_body, v_body, VelocityFrame::kBodyAxes);
  b.SetBody(BodyIndex(0), R, Vec3(1, 2, 3), R * w_body, R * v_body, VelocityFrame::kWorldAxes);
  EXPECT_LE((a.xdot - b.xdot).norm(), 1e-15 * a.xdot.norm());
  EXPECT_LE((a.AngularVelocityBody(BodyIndex(0)) - w_body).norm(), 1e-15 * w_body.norm());
  EXPECT_LE((a.AngularVelocityWorld(BodyIndex(0)) - R * w_body).norm(), 1e-15 * w_body.norm());
}

TEST(State, RejectsAReflection) {
  State s(1);
  const Mat3 mirror = Vec3(1.0, 1.0, -1.0).asDiagonal();  // RᵀR = I, det R = −1
  EXPECT_THAT([&] { s.SetBody(BodyIndex(0), mirror, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()); },
              ThrowsMessage<StateError>(
                  HasSubstr("body 0: R is a reflection, not a rotation (det R = -1")));
}

TEST(State, RejectsANonOrthonormalMatrix) {
  State s(1);
  EXPECT_THAT(
      [&] {
        s.SetBody(BodyIndex(0), 1.01 * Mat3::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
      },
      ThrowsMessage<StateError>(HasSubstr("R is not orthonormal")));
}

TEST(State, CheckStateNamesTheBody) {
  const Model model = testing::SingleBody(Body("wheel", 1.0, Vec3::Zero(), Mat3::Identity()));
  State s(model);
  s.X(BodyIndex(0)).col(2) *= -1.0;  // a reflection written directly
  EXPECT_THAT([&] { CheckState(model, s); },
              ThrowsMessage<StateError>(HasSubstr("body 'wheel': R is a reflection")));
  State t(model);
  t.Xdot(BodyIndex(0)).leftCols<3>() = 0.1 * Mat3::Identity();  // RᵀṘ not skew
  EXPECT_THAT([&] { CheckState(model, t); },
              ThrowsMessage<StateError>(HasSubstr("body 'wheel': Ṙ is not tangent")));
  State u(model);
  u.xdot(10) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(
      [&] { CheckState(model, u); },
      ThrowsMessage<StateError>(HasSubstr("body 'wheel': position or velocity is not finite")));
  State wrong(2);
  EXPECT_THAT([&] { CheckState(model, wrong); },
              ThrowsMessage<StateError>(HasSubstr("expected x and xdot of size 12")));
}

}  // namespace
}  // namespace orthodyn
