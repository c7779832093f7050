// The revolute and prismatic joints write their one-row velocity map, its bias and (revolute) the
// relative pose directly instead of through FramedJoint's 3 × 24 maps and ExpSkew. These tests
// hold the direct forms to the generic ones they replace, at arbitrary x (not rigid, not
// orthonormal: every formula is evaluated as written at any x).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "joints/joint_test_util.h"
#include "orthodyn/core/math.h"
#include "orthodyn/joints/framed_joint.h"
#include "orthodyn/joints/prismatic.h"
#include "orthodyn/joints/revolute.h"

namespace orthodyn {
// Named, so that the unity build keeps these helpers apart from the other joint tests'.
namespace one_axis_test {
namespace {

using testing::GeneralSpec;

constexpr double kU = std::numeric_limits<double>::epsilon();
// Each entry of a map or bias is a polynomial of degree ≤ 2 in x (and ẋ) that both forms evaluate
// in about a dozen roundings, in a different order: they agree to ~12 u times the size of the
// terms, which is at most ~10 for entries of x in [−1, 1]. 1e-14 (≈ 45 u) relative to
// max(1, |entry|) bounds that with room to spare, and is far below any error in a formula.
constexpr double kAgreement = 1e-14;

using Row24 = Eigen::Matrix<double, 1, 2 * kBodyCoords>;

// What the direct forms replace: uᵀ of FramedJoint's relative velocity map and bias, angular
// (revolute) or linear (prismatic), in Jp axes.
Row24 GenericMap(const FramedJoint& joint, bool angular, const JointInput& in) {
  PairVelocityMap W;
  if (angular) {
    joint.CalcRelativeAngularVelocityMap(in, FramedJoint::Axes::kParentJoint, &W);
  } else {
    joint.CalcRelativeLinearVelocityMap(in, &W);
  }
  return joint.axis().transpose() * W;
}

double GenericBias(const FramedJoint& joint, bool angular, const JointInput& in) {
  return joint.axis().dot(
      angular ? joint.CalcRelativeAngularVelocityBias(in, FramedJoint::Axes::kParentJoint)
              : joint.CalcRelativeLinearVelocityBias(in));
}

void ExpectMatchesGenericForms(const FramedJoint& joint, bool angular, bool world_parent) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Mat34 X[2], Xdot[2];
    for (int k = 0; k < 2; ++k) {
      X[k] = Mat34::NullaryExpr([&] { return uniform(rng); });
      Xdot[k] = Mat34::NullaryExpr([&] { return uniform(rng); });
    }
    if (world_parent) {
      X[0] << Mat3::Identity(), Vec3::Zero();
      Xdot[0].setZero();
    }
    const double* xp[2] = {X[0].data(), X[1].data()};
    const double* vp[2] = {Xdot[0].data(), Xdot[1].data()};
    const JointInput in{0.0, xp, vp};

    const Row24 expected = GenericMap(joint, angular, in);
    const double tol = kAgreement * std::max(1.0, expected.cwiseAbs().maxCoeff());
    // A contiguous 1 × 24 map, as JointSpace passes, and a row of a taller matrix (strided).
    Eigen::MatrixXd V(1, 2 * kBodyCoords);
    joint.CalcVelocityMap(in, V);
    EXPECT_LE((V - expected).cwiseAbs().maxCoeff(), tol) << "trial " << trial;
    Eigen::MatrixXd tall = Eigen::MatrixXd::Constant(3, 2 * kBodyCoords, 7.0);
    joint.CalcVelocityMap(in, tall.middleRows(1, 1));
    EXPECT_LE((tall.row(1) - expected).cwiseAbs().maxCoeff(), tol) << "trial " << trial;
    EXPECT_TRUE((tall.row(0).array() == 7.0).all() && (tall.row(2).array() == 7.0).all())
        << "the strided write touched another row";

    const double expected_bias = GenericBias(joint, angular, in);
    Eigen::VectorXd bias(1);
    joint.CalcVelocityMapBias(in, bias);
    EXPECT_LE(std::abs(bias(0) - expected_bias),
              kAgreement * std::max(1.0, std::abs(expected_bias)))
        << "trial " << trial;
  }
}

TEST(OneAxisJointFastPaths, RevoluteMapAndBiasAreTheAxisRowOfTheAngularOnes) {
  for (const char* type : {"revolute", "continuous"}) {
    for (const bool world_parent : {true, false}) {
      SCOPED_TRACE(std::string(type) + (world_parent ? ", world parent" : ", body parent"));
      JointSpec spec = GeneralSpec(type);
      if (!world_parent) spec.bodies = {BodyIndex(0), BodyIndex(1)};
      ExpectMatchesGenericForms(RevoluteJoint(spec), true, world_parent);
    }
  }
}

TEST(OneAxisJointFastPaths, PrismaticMapAndBiasAreTheAxisRowOfTheLinearOnes) {
  for (const bool world_parent : {true, false}) {
    SCOPED_TRACE(world_parent ? "world parent" : "body parent");
    JointSpec spec = GeneralSpec("prismatic");
    if (!world_parent) spec.bodies = {BodyIndex(0), BodyIndex(1)};
    ExpectMatchesGenericForms(PrismaticJoint(spec), false, world_parent);
  }
}

TEST(OneAxisJointFastPaths, RevolutePoseIsExpSkewOfTheAxisAngle) {
  const RevoluteJoint joint(GeneralSpec("revolute"));
  // Both evaluate sin and cos of the angle, whose argument they round differently by ≤ u |q|
  // (ExpSkew takes θ = |q u|), plus a few roundings of entries ≤ 1.
  for (const double q : {0.0, 1e-12, -1e-9, 1e-4, 0.3, -2.5, M_PI, 7.0, -40.0}) {
    SCOPED_TRACE(q);
    Mat34 X;
    joint.CalcRelativePose(Eigen::VectorXd::Constant(1, q), &X);
    const double tol = 16 * kU * (1.0 + std::abs(q));
    EXPECT_LE((X.leftCols<3>() - ExpSkew(q * joint.axis())).cwiseAbs().maxCoeff(), tol);
    EXPECT_EQ(X.col(3), Vec3::Zero());
  }
}

}  // namespace
}  // namespace one_axis_test
}  // namespace orthodyn
