// Every built-in joint through the finite-difference conformance suite, created through the
// registry exactly as a scene would create it, plus the registry's list of built-ins.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <orthodyn/testing/joint_conformance.h>

#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "joints/joint_test_util.h"
#include "orthodyn/joints/distance.h"
#include "orthodyn/joints/primitives.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/joints/spherical.h"

namespace orthodyn {
namespace {

using testing::GeneralSpec;
using testing::JointConformanceOptions;

testing::JointConformanceReport RunSuite(const JointSpec& spec,
                                         const JointConformanceOptions& options = {}) {
  static const JointRegistry registry = JointRegistry::WithBuiltins();
  return testing::ExpectJointConforms([](const JointSpec& s) { return registry.Create(s); }, spec,
                                      options);
}

// The axis in J coordinates, normalized as the joints do.
Vec3 UnitAxis(const JointSpec& spec) { return spec.axis.normalized(); }

TEST(BuiltinJointConformance, Revolute) { RunSuite(GeneralSpec("revolute")); }
TEST(BuiltinJointConformance, Continuous) { RunSuite(GeneralSpec("continuous")); }
TEST(BuiltinJointConformance, Prismatic) { RunSuite(GeneralSpec("prismatic")); }
TEST(BuiltinJointConformance, Universal) { RunSuite(GeneralSpec("universal")); }
TEST(BuiltinJointConformance, Cylindrical) { RunSuite(GeneralSpec("cylindrical")); }
TEST(BuiltinJointConformance, Planar) { RunSuite(GeneralSpec("planar")); }
TEST(BuiltinJointConformance, Weld) { RunSuite(GeneralSpec("weld")); }
TEST(BuiltinJointConformance, Fixed) { RunSuite(GeneralSpec("fixed")); }

TEST(BuiltinJointConformance, Spherical) {
  JointConformanceOptions options;
  options.velocity_from_qdot = testing::SphericalVelocityFromRate;  // v = J_r(q) q̇ ≠ q̇
  RunSuite(GeneralSpec("spherical"), options);
}

// Axis-aligned axes exercise the tie-breaking of the perpendicular basis and rows whose
// coefficients are mostly zero.
TEST(BuiltinJointConformance, AxisAlignedAxes) {
  for (const std::string type : {"revolute", "prismatic", "cylindrical", "planar"}) {
    for (const Vec3& axis : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, -2, 0), Vec3(1, 1, 1)}) {
      SCOPED_TRACE(type + " axis " + std::to_string(axis.x()) + " " + std::to_string(axis.y()) +
                   " " + std::to_string(axis.z()));
      JointSpec spec = GeneralSpec(type);
      spec.axis = axis;
      JointConformanceOptions options;
      options.num_samples = 3;
      RunSuite(spec, options);
    }
  }
}

// Identity joint frames, as URDF's child frames usually are.
TEST(BuiltinJointConformance, IdentityFrames) {
  for (const std::string type :
       {"revolute", "prismatic", "universal", "cylindrical", "planar", "weld"}) {
    SCOPED_TRACE(type);
    JointSpec spec = GeneralSpec(type);
    spec.X_PJ.setIdentity();
    spec.X_CJ.setIdentity();
    JointConformanceOptions options;
    options.num_samples = 3;
    RunSuite(spec, options);
  }
  JointSpec spec = GeneralSpec("spherical");
  spec.X_PJ.setIdentity();
  spec.X_CJ.setIdentity();
  JointConformanceOptions options;
  options.num_samples = 3;
  options.velocity_from_qdot = testing::SphericalVelocityFromRate;
  RunSuite(spec, options);
}

TEST(BuiltinJointConformance, Distance) {
  JointSpec spec = GeneralSpec("distance");
  spec.attributes["length"] = "0.7";
  JointConformanceOptions options;
  options.place_child = testing::DistancePlacer(0.7);
  RunSuite(spec, options);
}

TEST(BuiltinJointConformance, DistanceFromReferencePose) {
  const JointSpec spec = GeneralSpec("distance");  // no "length": L = |p_PJ − p_CJ|
  const double L = (spec.X_PJ.col(3) - spec.X_CJ.col(3)).norm();
  EXPECT_DOUBLE_EQ(DistanceJoint(spec).length(), L);
  JointConformanceOptions options;
  options.place_child = testing::DistancePlacer(L);
  RunSuite(spec, options);
}

TEST(BuiltinJointConformance, PointOnLine) {
  const JointSpec spec = GeneralSpec("point_on_line");
  JointConformanceOptions options;
  options.place_child = testing::OffsetPlacer({UnitAxis(spec)});
  RunSuite(spec, options);
}

TEST(BuiltinJointConformance, PointInPlane) {
  const JointSpec spec = GeneralSpec("point_in_plane");
  Vec3 e1, e2;
  CalcPerpendicularBasis(UnitAxis(spec), &e1, &e2);
  JointConformanceOptions options;
  options.place_child = testing::OffsetPlacer({e1, e2});
  RunSuite(spec, options);
}

TEST(BuiltinJointRegistry, RegistersEveryBuiltin) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  EXPECT_THAT(registry.types(), ::testing::UnorderedElementsAre(
                                    "revolute", "continuous", "prismatic", "spherical", "universal",
                                    "cylindrical", "planar", "weld", "fixed", "distance",
                                    "point_on_line", "point_in_plane", "coupling"));
}

TEST(BuiltinJointRegistry, RowsAndCoordinatesPerType) {
  struct Expected {
    const char* type;
    const char* type_name;
    int rows, nq, nv;
    bool places_child;  // defines_relative_pose(): can be a joint of the tree
  };
  const Expected table[] = {
      {"revolute", "revolute", 5, 1, 1, true},
      {"continuous", "continuous", 5, 1, 1, true},
      {"prismatic", "prismatic", 5, 1, 1, true},
      {"universal", "universal", 4, 2, 2, true},
      {"cylindrical", "cylindrical", 4, 2, 2, true},
      {"planar", "planar", 3, 3, 3, true},
      {"spherical", "spherical", 3, 3, 3, true},
      {"weld", "weld", 6, 0, 0, true},
      {"fixed", "fixed", 6, 0, 0, true},
      {"distance", "distance", 1, 0, 0, false},
      {"point_on_line", "point_on_line", 2, 0, 0, false},
      {"point_in_plane", "point_in_plane", 1, 0, 0, false},
  };
  const JointRegistry registry = JointRegistry::WithBuiltins();
  for (const Expected& e : table) {
    SCOPED_TRACE(e.type);
    const std::unique_ptr<Joint> joint = registry.Create(GeneralSpec(e.type));
    EXPECT_EQ(joint->type_name(), e.type_name);
    EXPECT_EQ(joint->num_rows(), e.rows);
    EXPECT_EQ(joint->num_positions(), e.nq);
    EXPECT_EQ(joint->num_velocities(), e.nv);
    EXPECT_EQ(joint->defines_relative_pose(), e.places_child);
    EXPECT_TRUE(joint->is_quadratic());
  }
}

TEST(BuiltinJointRegistry, JointsWithoutCoordinatesSayWhy) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  for (const char* type : {"distance", "point_on_line", "point_in_plane"}) {
    const std::unique_ptr<Joint> joint = registry.Create(GeneralSpec(type, "rod"));
    Mat34 X;
    EXPECT_THAT([&] { joint->CalcRelativePose(Eigen::VectorXd(0), &X); },
                ::testing::ThrowsMessage<std::logic_error>(::testing::HasSubstr("joint 'rod'")));
  }
}

// ---------------------------------------------------------------------------------------------
// Cross-checks (Pinocchio's "equivalent composition"): each joint's rows equal its primitive
// table assembled here by hand, at general x, ẋ (not on the manifold, R not orthonormal), so
// that the comparison covers the whole polynomial and not only its values on the joint.

namespace ci = testing::conformance_internal;
using Vec24 = ci::Vec24;

// The rows of a hand-made table: Φ, G, γ, H(μ) stacked like a joint's.
class HandTable {
 public:
  void AddPoint(const Vec3& p_P, const Vec3& p_C) {
    point_ = primitives::PointCoincidence{p_P, p_C};
    has_point_ = true;
  }
  void Add(const primitives::BilinearRow& row) { rows_.push_back(row); }
  // Rows 0–2 from another joint (e.g. a SphericalJoint) instead of the point primitive.
  void UsePointRowsOf(const Joint* joint) { point_joint_ = joint; }
  int rows() const { return (has_point_ || point_joint_ ? 3 : 0) + static_cast<int>(rows_.size()); }

  void Eval(const Vec24& x, const Vec24& xdot, const Eigen::VectorXd& mu, Eigen::VectorXd* phi,
            Eigen::MatrixXd* G, Eigen::VectorXd* gamma, Eigen::MatrixXd* H) const {
    const Eigen::Map<const Mat34> X_P(x.data()), X_C(x.data() + 12);
    const Eigen::Map<const Mat34> Xdot_P(xdot.data()), Xdot_C(xdot.data() + 12);
    phi->resize(rows());
    G->setZero(rows(), 24);
    gamma->resize(rows());
    H->setZero(24, 24);
    int r = 0;
    if (point_joint_ != nullptr) {
      const ci::PairInput in(x, &xdot, 0.0);
      point_joint_->CalcResidual(in.get(), phi->head(3));
      point_joint_->CalcJacobian(in.get(), G->topRows(3));
      point_joint_->CalcGamma(in.get(), gamma->head(3));
      point_joint_->AddHessianContraction(in.get(), mu.head(3), *H);
      r = 3;
    } else if (has_point_) {
      phi->head(3) = point_.Residual(X_P, X_C);
      point_.CalcJacobian(G->block(0, 0, 3, 12), G->block(0, 12, 3, 12));
      gamma->head(3).setZero();
      r = 3;
    }
    for (const primitives::BilinearRow& row : rows_) {
      (*phi)(r) = row.Residual(X_P, X_C);
      row.CalcJacobian(X_P, X_C, G->block(r, 0, 1, 12), G->block(r, 12, 1, 12));
      (*gamma)(r) = row.CalcGamma(Xdot_P, Xdot_C);
      row.AddHessianContraction(mu(r), H->topLeftCorner(12, 12), H->topRightCorner(12, 12),
                                H->bottomLeftCorner(12, 12), H->bottomRightCorner(12, 12));
      ++r;
    }
  }

 private:
  bool has_point_ = false;
  primitives::PointCoincidence point_;
  const Joint* point_joint_ = nullptr;
  std::vector<primitives::BilinearRow> rows_;
};

// The perpendicular basis by the rule of the convention table, written out again here.
void TableBasis(const Vec3& u, Vec3* e1, Vec3* e2) {
  Eigen::Index k;
  u.cwiseAbs().minCoeff(&k);
  *e1 = (Vec3::Unit(k) - u(k) * u).normalized();
  *e2 = u.cross(*e1);
}

void ExpectSameRows(const Joint& joint, const HandTable& table) {
  ASSERT_EQ(joint.num_rows(), table.rows());
  std::mt19937 rng(11);
  for (int sample = 0; sample < 5; ++sample) {
    const Vec24 x = ci::RandomUniform(rng, 24, 1.0), xdot = ci::RandomUniform(rng, 24, 1.0);
    const Eigen::VectorXd mu = ci::RandomUniform(rng, table.rows(), 1.0);
    Eigen::VectorXd phi, gamma;
    Eigen::MatrixXd G, H;
    table.Eval(x, xdot, mu, &phi, &G, &gamma, &H);
    const ci::PairInput in(x, &xdot, 0.0);
    // Same polynomials, evaluated in possibly different order: rounding only, δ = 64 u s² with
    // s = 2 (|entries| ≤ 1 plus the frames' offsets ≤ 1).
    const double delta = 64 * std::numeric_limits<double>::epsilon() * 4;
    EXPECT_LE(ci::MaxAbs(ci::Phi(joint, x, 0.0) - phi), delta);
    EXPECT_LE(ci::MaxAbs(ci::Jacobian(joint, x, 0.0) - G), delta);
    EXPECT_LE(ci::MaxAbs(ci::Gamma(joint, x, xdot, 0.0) - gamma), delta);
    EXPECT_LE(ci::MaxAbs(ci::Hessian(joint, x, mu, 0.0) - H), delta);
  }
}

TEST(BuiltinJointCrossCheck, RevoluteEqualsItsPrimitiveTable) {
  const JointSpec spec = GeneralSpec("revolute");
  const std::unique_ptr<Joint> joint = JointRegistry::WithBuiltins().Create(spec);
  const Mat3 R_PJ = spec.X_PJ.leftCols<3>(), R_CJ = spec.X_CJ.leftCols<3>();
  const Vec3 u = UnitAxis(spec);
  Vec3 e1, e2;
  TableBasis(u, &e1, &e2);
  HandTable table;
  table.AddPoint(spec.X_PJ.col(3), spec.X_CJ.col(3));
  table.Add(primitives::Dot1(R_PJ * u, R_CJ * e1));
  table.Add(primitives::Dot1(R_PJ * u, R_CJ * e2));
  ExpectSameRows(*joint, table);

  // And the rows are the world-frame formulas of DESIGN §2.
  std::mt19937 rng(12);
  const Vec24 x = ci::RandomUniform(rng, 24, 1.0);
  const Eigen::Map<const Mat34> X_P(x.data()), X_C(x.data() + 12);
  const Mat3 R_Jp = X_P.leftCols<3>() * R_PJ, R_Jc = X_C.leftCols<3>() * R_CJ;
  Eigen::VectorXd expected(5);
  expected << X_P * primitives::PointCoefficients(spec.X_PJ.col(3)) -
                  X_C * primitives::PointCoefficients(spec.X_CJ.col(3)),
      (R_Jp * u).dot(R_Jc * e1), (R_Jp * u).dot(R_Jc * e2);
  EXPECT_LE(ci::MaxAbs(ci::Phi(*joint, x, 0.0) - expected), 1e-14);
}

TEST(BuiltinJointCrossCheck, WeldEqualsSphericalPlusThreeDot1) {
  JointSpec spec = GeneralSpec("weld");
  const std::unique_ptr<Joint> weld = JointRegistry::WithBuiltins().Create(spec);
  spec.type = "spherical";
  const SphericalJoint spherical(spec);
  const Mat3 R_PJ = spec.X_PJ.leftCols<3>(), R_CJ = spec.X_CJ.leftCols<3>();
  HandTable table;
  table.UsePointRowsOf(&spherical);
  table.Add(primitives::Dot1(R_PJ * Vec3::UnitZ(), R_CJ * Vec3::UnitX()));
  table.Add(primitives::Dot1(R_PJ * Vec3::UnitZ(), R_CJ * Vec3::UnitY()));
  table.Add(primitives::Dot1(R_PJ * Vec3::UnitX(), R_CJ * Vec3::UnitY()));
  ExpectSameRows(*weld, table);
}

TEST(BuiltinJointCrossCheck, EveryJointEqualsItsDocumentedTable) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  for (const std::string type : {"prismatic", "universal", "cylindrical", "planar", "distance",
                                 "point_on_line", "point_in_plane"}) {
    SCOPED_TRACE(type);
    JointSpec spec = GeneralSpec(type);
    spec.attributes["length"] = "0.8";
    const std::unique_ptr<Joint> joint = registry.Create(spec);
    const Mat3 R_PJ = spec.X_PJ.leftCols<3>(), R_CJ = spec.X_CJ.leftCols<3>();
    const Vec3 p_PJ = spec.X_PJ.col(3), p_CJ = spec.X_CJ.col(3);
    const Vec3 u = UnitAxis(spec);
    Vec3 e1, e2;
    TableBasis(u, &e1, &e2);
    using primitives::Dot1;
    using primitives::PointInPlane;
    HandTable table;
    if (type == "prismatic") {
      table.Add(Dot1(R_PJ * u, R_CJ * e1));
      table.Add(Dot1(R_PJ * u, R_CJ * e2));
      table.Add(Dot1(R_PJ * e1, R_CJ * e2));
      table.Add(PointInPlane(R_PJ * e1, p_PJ, p_CJ));
      table.Add(PointInPlane(R_PJ * e2, p_PJ, p_CJ));
    } else if (type == "universal") {
      table.AddPoint(p_PJ, p_CJ);
      table.Add(Dot1(R_PJ * Vec3::UnitX(), R_CJ * Vec3::UnitY()));
    } else if (type == "cylindrical") {
      table.Add(Dot1(R_PJ * u, R_CJ * e1));
      table.Add(Dot1(R_PJ * u, R_CJ * e2));
      table.Add(PointInPlane(R_PJ * e1, p_PJ, p_CJ));
      table.Add(PointInPlane(R_PJ * e2, p_PJ, p_CJ));
    } else if (type == "planar") {
      table.Add(Dot1(R_PJ * u, R_CJ * e1));
      table.Add(Dot1(R_PJ * u, R_CJ * e2));
      table.Add(PointInPlane(R_PJ * u, p_PJ, p_CJ));
    } else if (type == "distance") {
      table.Add(primitives::Distance(p_PJ, p_CJ, 0.8));
    } else if (type == "point_on_line") {
      table.Add(PointInPlane(R_PJ * e1, p_PJ, p_CJ));
      table.Add(PointInPlane(R_PJ * e2, p_PJ, p_CJ));
    } else if (type == "point_in_plane") {
      table.Add(PointInPlane(R_PJ * u, p_PJ, p_CJ));
    }
    ExpectSameRows(*joint, table);
  }
}

}  // namespace
}  // namespace orthodyn
