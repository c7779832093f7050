// The paper's example: a symmetric top on a fixed point at its centre of mass, B = 2, C = 3.5,
// ω0 = (0.3, −1.1, 2.0), t_end = 10, against the corrected closed form (DESIGN §1).

#include <gtest/gtest.h>

#include <cmath>

#include "orthodyn/core/state.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/closed_forms.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

double FinalRotationError(double h) {
  ModelBuilder builder;
  const BodyIndex top =
      builder.AddBody(Body("top", 1.0, Vec3::Zero(), Vec3(2, 2, 3.5).asDiagonal()));
  builder.AddJoint(testing::Spherical("pivot", kWorld, top, Vec3::Zero(), Vec3::Zero()));
  const Model model = std::move(builder).Build();
  const Vec3 omega0(0.3, -1.1, 2.0);
  State s(model);
  s.SetBody(top, Mat3::Identity(), Vec3::Zero(), omega0, Vec3::Zero(), VelocityFrame::kBodyAxes);
  Rattle rattle(model);
  const long steps = std::lround(10.0 / h);
  for (long n = 0; n < steps; ++n) rattle.Step(&s, h);
  return (s.R(top) - testing::SymmetricBodyRotation(2.0, 3.5, omega0, Mat3::Identity(), s.t))
      .norm();
}

TEST(SymmetricTop, ConvergesAtOrderTwoToTheClosedForm) {
  std::vector<double> errors;
  for (double h : {0.1, 0.05, 0.025, 0.0125, 0.00625}) errors.push_back(FinalRotationError(h));
  for (size_t i = 1; i < errors.size(); ++i) {
    const double slope = std::log2(errors[i - 1] / errors[i]);
    EXPECT_NEAR(slope, 2.0, 0.1) << "between h = " << 0.1 / std::pow(2.0, i - 1) << " and half";
  }
  EXPECT_LT(errors[3], 5e-3);  // h = 0.0125
}

}  // namespace
}  // namespace orthodyn
