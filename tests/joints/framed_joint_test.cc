#include "orthodyn/joints/framed_joint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "joints/joint_test_util.h"
#include "orthodyn/core/error.h"
#include "orthodyn/joints/cylindrical.h"
#include "orthodyn/joints/distance.h"
#include "orthodyn/joints/planar.h"
#include "orthodyn/joints/point_in_plane.h"
#include "orthodyn/joints/point_on_line.h"
#include "orthodyn/joints/prismatic.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/joints/revolute.h"
#include "orthodyn/joints/spherical.h"
#include "orthodyn/joints/universal.h"
#include "orthodyn/joints/weld.h"

namespace orthodyn {
namespace {

using ::testing::AllOf;
using testing::GeneralSpec;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

constexpr double kU = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------------------------------------
// Spec validation: every message names the joint.

TEST(FramedJointErrors, ZeroAxis) {
  JointSpec spec = GeneralSpec("revolute", "elbow");
  spec.axis = Vec3::Zero();
  EXPECT_THAT([&] { RevoluteJoint joint(spec); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("zero axis"))));
  spec.axis = Vec3(1e-13, 0.0, 0.0);  // below 1e-12
  for (const char* type : {"revolute", "continuous", "prismatic", "cylindrical", "planar",
                           "point_on_line", "point_in_plane"}) {
    SCOPED_TRACE(type);
    spec.type = type;
    EXPECT_THAT(
        [&] { JointRegistry::WithBuiltins().Create(spec); },
        ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("zero axis"))));
  }
}

TEST(FramedJointErrors, NonFiniteAxis) {
  JointSpec spec = GeneralSpec("prismatic", "elbow");
  spec.axis = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  EXPECT_THAT([&] { PrismaticJoint joint(spec); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("zero axis"))));
}

TEST(FramedJointErrors, AxisIgnoredWhereUnused) {
  // URDF fixed joints carry a zero axis; a universal joint's axes are J's x and y.
  JointSpec spec = GeneralSpec("weld", "elbow");
  spec.axis = Vec3::Zero();
  EXPECT_NO_THROW(WeldJoint{spec});
  EXPECT_NO_THROW(UniversalJoint{spec});
  EXPECT_NO_THROW(SphericalJoint{spec});
  EXPECT_NO_THROW(DistanceJoint{spec});
}

TEST(FramedJointErrors, NotOrthonormalFrame) {
  JointSpec spec = GeneralSpec("revolute", "elbow");
  spec.X_PJ.leftCols<3>() *= 1.001;
  EXPECT_THAT([&] { RevoluteJoint joint(spec); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("X_PJ"),
                                              HasSubstr("not orthonormal"))));
  spec = GeneralSpec("spherical", "elbow");
  spec.X_CJ(0, 1) += 1e-6;
  EXPECT_THAT([&] { SphericalJoint joint(spec); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("X_CJ"),
                                              HasSubstr("not orthonormal"))));
}

TEST(FramedJointErrors, ReflectionIsNotARotation) {
  JointSpec spec = GeneralSpec("weld", "elbow");
  spec.X_CJ.col(2) *= -1.0;  // orthonormal, det = −1
  EXPECT_THAT([&] { WeldJoint joint(spec); },
              ThrowsMessage<ModelError>(AllOf(HasSubstr("joint 'elbow'"), HasSubstr("X_CJ"),
                                              HasSubstr("not a rotation"))));
}

TEST(FramedJointErrors, NonFiniteFrame) {
  JointSpec spec = GeneralSpec("planar", "elbow");
  spec.X_PJ(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { PlanarJoint joint(spec); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("joint 'elbow'"), HasSubstr("X_PJ"), HasSubstr("not finite"))));
}

TEST(FramedJointErrors, NotTwoBodies) {
  JointSpec spec = GeneralSpec("revolute", "elbow");
  for (const std::vector<BodyIndex>& bodies :
       {std::vector<BodyIndex>{}, std::vector<BodyIndex>{kWorld},
        std::vector<BodyIndex>{kWorld, BodyIndex(0), BodyIndex(1)}}) {
    spec.bodies = bodies;
    for (const char* type : {"revolute", "prismatic", "universal", "cylindrical", "planar",
                             "spherical", "weld", "distance", "point_on_line", "point_in_plane"}) {
      SCOPED_TRACE(type);
      spec.type = type;
      EXPECT_THAT([&] { JointRegistry::WithBuiltins().Create(spec); },
                  ThrowsMessage<ModelError>(
                      AllOf(HasSubstr("joint 'elbow'"), HasSubstr("expected exactly 2 bodies"))));
    }
  }
}

TEST(FramedJointErrors, DistanceLengthMustBePositive) {
  JointSpec spec = GeneralSpec("distance", "elbow");
  for (const char* length : {"0", "-1.5", "inf", "nan"}) {
    SCOPED_TRACE(length);
    spec.attributes["length"] = length;
    EXPECT_THAT([&] { DistanceJoint joint(spec); },
                ThrowsMessage<ModelError>(
                    AllOf(HasSubstr("joint 'elbow'"), HasSubstr("length must be positive"))));
  }
  spec.attributes["length"] = "1.2m";
  EXPECT_THAT([&] { DistanceJoint joint(spec); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("joint 'elbow'"), HasSubstr("'1.2m' is not a number"))));
  // Without the attribute, coincident J origins at the reference pose give L = 0.
  spec.attributes.clear();
  spec.X_CJ.col(3) = spec.X_PJ.col(3);
  EXPECT_THAT([&] { DistanceJoint joint(spec); },
              ThrowsMessage<ModelError>(
                  AllOf(HasSubstr("joint 'elbow'"), HasSubstr("length must be positive"))));
  spec.attributes["length"] = " 0.5 ";
  EXPECT_DOUBLE_EQ(DistanceJoint(spec).length(), 0.5);
}

TEST(FramedJointErrors, MessageStartsWithTheSource) {
  JointSpec spec = GeneralSpec("revolute", "elbow");
  spec.axis = Vec3::Zero();
  spec.source = "scene.yaml:42";
  EXPECT_THAT([&] { RevoluteJoint joint(spec); },
              ThrowsMessage<ModelError>(StartsWith("scene.yaml:42: joint 'elbow' (revolute): zero "
                                                   "axis")));
  // A source that names the joint already is not repeated.
  spec.source = "robot.urdf: joint 'elbow'";
  EXPECT_THAT([&] { RevoluteJoint joint(spec); },
              ThrowsMessage<ModelError>(StartsWith("robot.urdf: joint 'elbow' (revolute): zero")));
}

// ---------------------------------------------------------------------------------------------
// Helpers.

TEST(FramedJointHelpers, PerpendicularBasisFollowsTheConventionTable) {
  Vec3 e1, e2;
  CalcPerpendicularBasis(Vec3::UnitZ(), &e1, &e2);  // |n_x| = |n_y| = 0: the first, x
  EXPECT_EQ(e1, Vec3::UnitX());
  EXPECT_EQ(e2, Vec3::UnitY());
  CalcPerpendicularBasis(Vec3::UnitX(), &e1, &e2);  // y first
  EXPECT_EQ(e1, Vec3::UnitY());
  EXPECT_EQ(e2, Vec3::UnitZ());
  const Vec3 n = Vec3(0.6, -0.1, 0.3).normalized();  // smallest |n_k|: k = 1
  CalcPerpendicularBasis(n, &e1, &e2);
  EXPECT_LE((e1 - (Vec3::UnitY() - n.y() * n).normalized()).norm(), 4 * kU);
  EXPECT_LE((e2 - n.cross(e1)).norm(), 4 * kU);
  EXPECT_NEAR(e1.dot(n), 0.0, 4 * kU);
  EXPECT_NEAR(e1.cross(e2).dot(n), 1.0, 4 * kU);  // right-handed (e1, e2, n)
}

TEST(FramedJointHelpers, WorldAngularVelocityOfARigidMotion) {
  std::mt19937 rng(5);
  namespace ci = testing::conformance_internal;
  for (int sample = 0; sample < 5; ++sample) {
    Mat34 X, Xdot;
    const Mat3 R = ci::RandomRotation(rng);
    const Vec3 omega = ci::RandomVec3(rng, 2.0);
    X << R, ci::RandomVec3(rng, 1.0);
    Xdot << Skew(omega) * R, ci::RandomVec3(rng, 1.0);
    EXPECT_LE((CalcWorldAngularVelocity(X, Xdot) - omega).norm(), 64 * kU * 4);
    const Vec12 xdot = Eigen::Map<const Vec12>(Xdot.data());
    EXPECT_LE((CalcWorldAngularVelocityMap(X) * xdot - omega).norm(), 64 * kU * 4);
  }
}

TEST(FramedJointHelpers, RelativeQuantitiesMatchTheirDefinitions) {
  // At a general placement, against the table's definitions computed here from the frames.
  std::mt19937 rng(6);
  namespace ci = testing::conformance_internal;
  JointSpec spec = GeneralSpec("spherical");
  spec.bodies = {BodyIndex(0), BodyIndex(1)};
  const SphericalJoint joint(spec);
  Mat34 X[2], Xdot[2];
  Vec3 omega[2];
  for (int k = 0; k < 2; ++k) {
    const Mat3 R = ci::RandomRotation(rng);
    omega[k] = ci::RandomVec3(rng, 1.0);
    X[k] << R, ci::RandomVec3(rng, 1.0);
    Xdot[k] << Skew(omega[k]) * R, ci::RandomVec3(rng, 1.0);
  }
  const double* xp[2] = {X[0].data(), X[1].data()};
  const double* vp[2] = {Xdot[0].data(), Xdot[1].data()};
  const JointInput in{0.0, xp, vp};
  const Mat3 R_Jp = X[0].leftCols<3>() * joint.R_PJ(), R_Jc = X[1].leftCols<3>() * joint.R_CJ();
  const Vec3 o_Jp = X[0].leftCols<3>() * joint.p_PJ() + X[0].col(3);
  const Vec3 o_Jc = X[1].leftCols<3>() * joint.p_CJ() + X[1].col(3);
  const double tol = 64 * kU * 16;
  EXPECT_LE((joint.CalcRelativeRotation(in) - R_Jp.transpose() * R_Jc).norm(), tol);
  EXPECT_LE((joint.CalcRelativePosition(in) - R_Jp.transpose() * (o_Jc - o_Jp)).norm(), tol);
  EXPECT_LE((joint.CalcRelativeAngularVelocity(in, FramedJoint::Axes::kParentJoint) -
             R_Jp.transpose() * (omega[1] - omega[0]))
                .norm(),
            tol);
  // ṗ_rel = R_Jpᵀ (ȯ_Jc − ȯ_Jp − ω_P × (o_Jc − o_Jp)) on rigid motions.
  const Vec3 odot_Jp = Xdot[0].leftCols<3>() * joint.p_PJ() + Xdot[0].col(3);
  const Vec3 odot_Jc = Xdot[1].leftCols<3>() * joint.p_CJ() + Xdot[1].col(3);
  EXPECT_LE((joint.CalcRelativeLinearVelocity(in) -
             R_Jp.transpose() * (odot_Jc - odot_Jp - omega[0].cross(o_Jc - o_Jp)))
                .norm(),
            tol);
}

// ---------------------------------------------------------------------------------------------
// The convention table of core/joint.h, computed independently here (Eigen::AngleAxisd), for
// CalcRelativePose; CalcRelativeVelocity against differences of that pose along q(t).

struct TableCase {
  const char* type;
  int nq;
};

// X_JpJc(q) by the table, written out independently of the joints.
Mat34 TablePose(const std::string& type, const Vec3& u, const Eigen::VectorXd& q) {
  const auto rot = [](const Vec3& axis, double angle) {
    return Mat3(Eigen::AngleAxisd(angle, axis.normalized()));
  };
  Mat34 X = Mat34::Identity();
  if (type == "revolute") X.leftCols<3>() = rot(u, q(0));
  if (type == "prismatic") X.col(3) = q(0) * u;
  if (type == "universal") X.leftCols<3>() = rot(Vec3::UnitX(), q(0)) * rot(Vec3::UnitY(), q(1));
  if (type == "cylindrical") {
    X.leftCols<3>() = rot(u, q(0));
    X.col(3) = q(1) * u;
  }
  if (type == "planar") {
    // n = u; k = index of the smallest |n_k| (first on ties); e1 = normalize(e_k − (n·e_k) n).
    Eigen::Index k;
    u.cwiseAbs().minCoeff(&k);  // Eigen returns the first minimum
    const Vec3 e1 = (Vec3::Unit(k) - u(k) * u).normalized(), e2 = u.cross(e1);
    X.leftCols<3>() = rot(u, q(2));
    X.col(3) = q(0) * e1 + q(1) * e2;
  }
  if (type == "spherical" && q.norm() > 0) X.leftCols<3>() = rot(q, q.norm());
  return X;
}

TEST(FramedJointConventions, RelativePoseAndVelocityFollowTheTable) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  std::mt19937 rng(7);
  namespace ci = testing::conformance_internal;
  for (const TableCase& c :
       {TableCase{"revolute", 1}, TableCase{"prismatic", 1}, TableCase{"universal", 2},
        TableCase{"cylindrical", 2}, TableCase{"planar", 3}, TableCase{"spherical", 3},
        TableCase{"weld", 0}}) {
    SCOPED_TRACE(c.type);
    const JointSpec spec = GeneralSpec(c.type);
    const std::unique_ptr<Joint> joint = registry.Create(spec);
    const Vec3 u = spec.axis.normalized();
    for (int sample = 0; sample < 5; ++sample) {
      const Eigen::VectorXd q = ci::RandomUniform(rng, c.nq, 1.5);
      const Eigen::VectorXd qdot = ci::RandomUniform(rng, c.nq, 1.5);
      Mat34 X;
      joint->CalcRelativePose(q, &X);
      EXPECT_LE((X - TablePose(c.type, u, q)).cwiseAbs().maxCoeff(), 64 * kU * 4);

      // ω_rel = vee(Ṙ_rel R_relᵀ), ṗ_rel = d/dt p_rel along q(t) = q + t q̇, by central
      // differences: O(h²) truncation (third derivatives ≤ ~|q̇|³ ≈ 4) + rounding 64 u / h.
      const double h = 1e-5;
      const double tol = 4.0 * h * h + 64 * kU / h;
      Mat34 Xa, Xb;
      joint->CalcRelativePose(q + h * qdot, &Xa);
      joint->CalcRelativePose(q - h * qdot, &Xb);
      const Mat34 Xdot = (Xa - Xb) / (2 * h);
      const Eigen::VectorXd v =
          std::string(c.type) == "spherical" ? testing::SphericalVelocityFromRate(q, qdot) : qdot;
      Vec3 omega_rel, pdot_rel;
      joint->CalcRelativeVelocity(q, v, &omega_rel, &pdot_rel);
      EXPECT_LE((omega_rel - Vee(Xdot.leftCols<3>() * X.leftCols<3>().transpose())).norm(), tol);
      EXPECT_LE((pdot_rel - Xdot.col(3)).norm(), tol);
    }
  }
}

TEST(FramedJointConventions, AnglesAreReadAsPrincipalValues) {
  JointSpec spec = GeneralSpec("revolute");
  const RevoluteJoint joint(spec);
  Mat34 X_C, Xdot_C;
  Eigen::VectorXd q(1), v(1);
  q << 4.0;  // beyond π: read back as 4 − 2π
  v << 0.0;
  testing::PlaceChildFromCoordinates(joint, Mat34::Identity(), Mat34::Zero(), q, v, &X_C, &Xdot_C);
  const Mat34 world = Mat34::Identity();
  const double* xp[2] = {world.data(), X_C.data()};
  Eigen::VectorXd read(1);
  joint.CalcPositions(JointInput{0.0, xp, nullptr}, read);
  EXPECT_NEAR(read(0), 4.0 - 2.0 * M_PI, 64 * kU * 8);
}

TEST(FramedJointConventions, UniversalNearItsSingularAnglesAndSphericalNearPi) {
  namespace ci = testing::conformance_internal;
  const Mat34 world = Mat34::Identity();
  const Mat34 zero = Mat34::Zero();
  {
    const UniversalJoint joint(GeneralSpec("universal"));
    for (const Vec3& qv : {Vec3(0.3, M_PI / 2 - 1e-9, 0), Vec3(-2.5, -3.0, 0), Vec3(3.1, 0.2, 0)}) {
      const Eigen::VectorXd q = qv.head<2>();
      Mat34 X_C, Xdot_C;
      testing::PlaceChildFromCoordinates(joint, world, zero, q, Eigen::VectorXd::Zero(2), &X_C,
                                         &Xdot_C);
      const double* xp[2] = {world.data(), X_C.data()};
      Eigen::VectorXd read(2);
      joint.CalcPositions(JointInput{0.0, xp, nullptr}, read);
      EXPECT_LE((read - q).cwiseAbs().maxCoeff(), 64 * kU * 8);
    }
  }
  {
    const SphericalJoint joint(GeneralSpec("spherical"));
    const Eigen::VectorXd q = (M_PI - 1e-6) * Vec3(0.2, -0.5, 0.7).normalized();
    Mat34 X_C, Xdot_C;
    testing::PlaceChildFromCoordinates(joint, world, zero, q, Eigen::VectorXd::Zero(3), &X_C,
                                       &Xdot_C);
    const double* xp[2] = {world.data(), X_C.data()};
    Eigen::VectorXd read(3);
    joint.CalcPositions(JointInput{0.0, xp, nullptr}, read);
    // 1e-6 from π, acos((tr R − 1)/2) would lose half the digits; the quaternion route keeps
    // them all: angle = 2 atan2(|v|, |w|) and axis = v/|v| with |v| ≈ 1, each rounded at ~u.
    EXPECT_LE((read - q).cwiseAbs().maxCoeff(), 64 * kU * 8);
  }
}

}  // namespace
}  // namespace orthodyn
