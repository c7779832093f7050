#include "orthodyn/io/urdf_inertial.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orthodyn/core/error.h"

namespace orthodyn {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(UrdfInertial, RotatesTheInertiaIntoBodyAxes) {
  UrdfInertial in;
  in.mass = 2.0;
  in.xyz = Vec3(0.1, 0.2, 0.3);
  in.rpy = Vec3(0.0, 0.0, M_PI / 2);  // inertial x along body y
  in.ixx = 1.0;
  in.iyy = 2.0;
  in.izz = 2.5;
  const Body body = BodyFromUrdfInertial("link", in);
  // R = Rz(90°) is exact to ε, and R J Rᵀ costs a few roundings of numbers ≤ 2.5
  EXPECT_NEAR(body.inertia_G()(0, 0), 2.0, 1e-15);
  EXPECT_NEAR(body.inertia_G()(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(body.inertia_G()(2, 2), 2.5, 1e-15);
  EXPECT_EQ(body.com(), in.xyz);
  EXPECT_DOUBLE_EQ(body.mass(), 2.0);
}

TEST(UrdfInertial, RejectsANonFiniteRpy) {
  UrdfInertial in;
  in.mass = 1.0;
  in.ixx = in.iyy = in.izz = 1.0;
  in.rpy = Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_THAT([&] { BodyFromUrdfInertial("link", in); },
              ThrowsMessage<ModelError>(HasSubstr("body 'link': inertial rpy is not finite")));
}

}  // namespace
}  // namespace orthodyn
