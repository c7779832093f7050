// Self-tests of the independent joint-space reference (tests/testing/joint_space_reference.h).
//
// The chain of trust: forward kinematics is checked against the convention table, evaluated here
// with Eigen::AngleAxisd (not the reference's Rodrigues formula); velocities against finite
// differences of the poses; the mass matrix against the Hessian of a kinetic energy computed here
// from the world velocities; the bias forces against Lagrange's equations built from that energy
// and the potential energy by finite differences; and the whole against closed forms (pendulum,
// two-link arm, Euler's equations of a free body, a gear pair), coordinate changes (spherical =
// three revolutes) and conservation/power balance along RK4 trajectories.
//
// Finite differences use the 4-point central stencil D_h f = (f(−2h) − 8 f(−h) + 8 f(h) − f(2h)) /
// (12 h), whose error is ≈ h⁴/30·|f⁽⁵⁾| (truncation) + 1.5 ε |f| / h (round-off, ε = 2.2e-16).
// Geometry, masses and coordinates are O(1), so with h = 1e-3 the round-off term is ≈ 3e-13 |f|;
// the truncation term is ≈ 3e-14 |f⁽⁵⁾|, where along a direction q̇ the fifth derivative of a
// pose of the ninth body of a chain grows like (Σ |q̇|)⁵ ≲ 10³–10⁴. The tolerances below (1e-9 with
// unit-scale results) sit above those estimates, times any amplification named at the test; every
// model error the tests target (a wrong sign, frame or term) shows at 1e-3 or more.

#include "testing/joint_space_reference.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace orthodyn::testing {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Type = ReferenceJoint::Type;

constexpr double kFdStep = 1e-3;
constexpr double kPi = 3.14159265358979323846;

const std::vector<Type>& AllTypes() {
  static const std::vector<Type> types = {Type::kRevolute,  Type::kPrismatic,   Type::kUniversal,
                                          Type::kSpherical, Type::kCylindrical, Type::kPlanar,
                                          Type::kWeld,      Type::kFree};
  return types;
}

Mat3 Rot(const Vec3& u, double angle) {
  return Eigen::AngleAxisd(angle, u.normalized()).toRotationMatrix();
}

// exp(j(φ)) through Eigen's angle-axis, independent of the reference's Rodrigues formula.
Mat3 ExpOfRotationVector(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Rot(phi / angle, angle);
}

Vec3 Vee(const Mat3& W) {
  return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

Vec3 RandomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

Mat3 RandomRotation(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Vec3 axis = RandomVector(rng, 1.0);
  while (axis.norm() < 0.1) axis = RandomVector(rng, 1.0);
  return Rot(axis, angle(rng));
}

// A physically valid rigid body: a box of random size, rotated, with a random centre of mass.
ReferenceBody RandomBody(std::mt19937& rng) {
  std::uniform_real_distribution<double> mass(0.5, 2.0), side(0.2, 1.0);
  ReferenceBody b;
  b.mass = mass(rng);
  const double x = side(rng), y = side(rng), z = side(rng);
  const Vec3 moments = b.mass / 12.0 * Vec3(y * y + z * z, x * x + z * z, x * x + y * y);
  const Mat3 Q = RandomRotation(rng);
  b.inertia_G = Q * moments.asDiagonal() * Q.transpose();
  b.com = RandomVector(rng, 0.3);
  return b;
}

ReferenceJoint RandomJoint(std::mt19937& rng, Type type, int parent, double damping) {
  ReferenceJoint j;
  j.type = type;
  j.parent = parent;
  j.R_PJ = RandomRotation(rng);
  j.p_PJ = RandomVector(rng, 0.5);
  j.R_CJ = RandomRotation(rng);
  j.p_CJ = RandomVector(rng, 0.5);
  j.axis = 2.3 * RandomVector(rng, 1.0);  // not unit: the tree normalizes it
  j.damping = damping;
  return j;
}

struct JointSpec {
  Type type;
  int parent;
};

ReferenceTree RandomTree(const std::vector<JointSpec>& spec, unsigned seed, const Vec3& gravity,
                         double damping = 0.0) {
  std::mt19937 rng(seed);
  std::vector<ReferenceJoint> joints;
  std::vector<ReferenceBody> bodies;
  for (const JointSpec& s : spec) {
    joints.push_back(RandomJoint(rng, s.type, s.parent, damping));
    bodies.push_back(RandomBody(rng));
  }
  return ReferenceTree(joints, bodies, gravity);
}

// A branching tree with one joint of every type (the free joint at the root).
std::vector<JointSpec> AllTypesTree() {
  return {{Type::kFree, -1},    {Type::kSpherical, 0},   {Type::kUniversal, 1},
          {Type::kPlanar, 0},   {Type::kCylindrical, 3}, {Type::kPrismatic, 1},
          {Type::kRevolute, 5}, {Type::kWeld, 4},        {Type::kRevolute, -1}};
}

// Joints whose velocities are q̇ (no rotation vectors), as a branching tree.
std::vector<JointSpec> HolonomicVelocityTree() {
  return {{Type::kPlanar, -1},     {Type::kRevolute, 0}, {Type::kUniversal, 1},
          {Type::kCylindrical, 0}, {Type::kWeld, 3},     {Type::kPrismatic, 4},
          {Type::kRevolute, 2}};
}

// Entries in [−1, 1]: rotation vectors then have |φ| ≤ √3 < π.
VectorXd RandomCoordinates(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

// 4-point central difference of f at t = 0.
MatrixXd Derivative(const std::function<MatrixXd(double)>& f, double h = kFdStep) {
  return (f(-2 * h) - 8 * f(-h) + 8 * f(h) - f(2 * h)) / (12 * h);
}

// Kinetic and potential energies computed here from the world poses and velocities.
double WorldKineticEnergy(const ReferenceTree& tree, const VectorXd& q, const VectorXd& v) {
  double T = 0.0;
  for (int i = 0; i < tree.num_bodies(); ++i) {
    Mat3 R;
    Vec3 a, w, adot;
    tree.BodyPose(q, i, &R, &a);
    tree.BodyVelocity(q, v, i, &w, &adot);
    const ReferenceBody& b = tree.bodies()[i];
    const Vec3 vcom = adot + w.cross(R * b.com);
    T += 0.5 * b.mass * vcom.squaredNorm() + 0.5 * w.dot(R * b.inertia_G * R.transpose() * w);
  }
  return T;
}

double WorldPotentialEnergy(const ReferenceTree& tree, const VectorXd& q) {
  double V = 0.0;
  for (int i = 0; i < tree.num_bodies(); ++i) {
    Mat3 R;
    Vec3 a;
    tree.BodyPose(q, i, &R, &a);
    V -= tree.bodies()[i].mass * tree.gravity().dot(a + R * tree.bodies()[i].com);
  }
  return V;
}

// A(q) with v = A(q) q̇: the inverse of the linear map v ↦ PositionDerivative(q, v).
MatrixXd VelocityMap(const ReferenceTree& tree, const VectorXd& q) {
  MatrixXd B(tree.nq(), tree.nv());
  for (int k = 0; k < tree.nv(); ++k) {
    B.col(k) = tree.PositionDerivative(q, VectorXd::Unit(tree.nv(), k));
  }
  return B.inverse();
}

VectorXd DampingVector(const ReferenceTree& tree) {
  VectorXd d(tree.nv());
  for (int i = 0; i < tree.num_bodies(); ++i) {
    const int n = ReferenceJointNv(tree.joints()[i].type);
    d.segment(tree.velocity_offset(i), n).setConstant(tree.joints()[i].damping);
  }
  return d;
}

MatrixXd Scalar(double x) { return MatrixXd::Constant(1, 1, x); }

double Scale(const MatrixXd& x) { return std::max(1.0, x.norm()); }

// ---------------------------------------------------------------------------------------------
TEST(ReferenceTree, SizesOffsetsAndValidation) {
  const ReferenceTree tree = RandomTree(AllTypesTree(), 1, Vec3::Zero());
  const std::vector<int> sizes = {6, 3, 2, 3, 2, 1, 1, 0, 1};
  int offset = 0;
  for (int i = 0; i < tree.num_bodies(); ++i) {
    EXPECT_EQ(ReferenceJointNq(tree.joints()[i].type), sizes[i]);
    EXPECT_EQ(ReferenceJointNv(tree.joints()[i].type), sizes[i]);
    EXPECT_EQ(tree.position_offset(i), offset);
    EXPECT_EQ(tree.velocity_offset(i), offset);
    offset += sizes[i];
  }
  EXPECT_EQ(tree.nq(), offset);
  EXPECT_EQ(tree.nv(), offset);
  for (const ReferenceJoint& j : tree.joints()) {
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-14);
  }

  std::mt19937 rng(2);
  ReferenceJoint bad = RandomJoint(rng, Type::kRevolute, 0, 0.0);  // parent 0 for body 0
  EXPECT_THROW(ReferenceTree({bad}, {RandomBody(rng)}, Vec3::Zero()), std::invalid_argument);
  bad.parent = -1;
  bad.axis.setZero();
  EXPECT_THROW(ReferenceTree({bad}, {RandomBody(rng)}, Vec3::Zero()), std::invalid_argument);
  bad.type = Type::kSpherical;  // a spherical joint ignores its axis
  EXPECT_NO_THROW(ReferenceTree({bad}, {RandomBody(rng)}, Vec3::Zero()));
  EXPECT_THROW(ReferenceTree({bad}, {}, Vec3::Zero()), std::invalid_argument);
}

// The planar basis rule, on hand cases: ties go to the first index.
TEST(ReferenceTree, PlanarBasisHandCases) {
  ReferenceJoint j;
  j.type = Type::kPlanar;
  j.axis = Vec3(0, 0, 2);  // k = 0 (|n_0| = |n_1| = 0): e1 = x, e2 = z × x = y
  ReferenceBody b{1.0, Vec3::Zero(), Mat3::Identity()};
  const ReferenceTree z_tree({j}, {b}, Vec3::Zero());
  Mat3 R;
  Vec3 a;
  z_tree.BodyPose(Vec3(0.3, -0.7, 0.0), 0, &R, &a);
  EXPECT_LE((a - Vec3(0.3, -0.7, 0.0)).norm(), 1e-15);
  j.axis = Vec3(1, 0, 0);  // k = 1: e1 = y, e2 = x × y = z
  const ReferenceTree x_tree({j}, {b}, Vec3::Zero());
  x_tree.BodyPose(Vec3(0.3, -0.7, 0.0), 0, &R, &a);
  EXPECT_LE((a - Vec3(0.0, 0.3, -0.7)).norm(), 1e-15);
}

// Relative pose and velocity of Jc in Jp, as the convention table defines them.
struct Relative {
  Mat3 R;
  Vec3 p, w, pdot;
};

Relative TableRelative(const ReferenceJoint& j, const VectorXd& q, const VectorXd& v) {
  const Vec3 u = j.axis.normalized();
  Relative r{Mat3::Identity(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  switch (j.type) {
    case Type::kRevolute:
      r.R = Rot(u, q[0]);
      r.w = u * v[0];
      break;
    case Type::kPrismatic:
      r.p = q[0] * u;
      r.pdot = u * v[0];
      break;
    case Type::kUniversal:
      r.R = Rot(Vec3::UnitX(), q[0]) * Rot(Vec3::UnitY(), q[1]);
      r.w = Vec3::UnitX() * v[0] + Rot(Vec3::UnitX(), q[0]) * Vec3::UnitY() * v[1];
      break;
    case Type::kCylindrical:
      r.R = Rot(u, q[0]);
      r.p = q[1] * u;
      r.w = u * v[0];
      r.pdot = u * v[1];
      break;
    case Type::kPlanar: {
      int k = 0;
      for (int i = 1; i < 3; ++i) {
        if (std::abs(u[i]) < std::abs(u[k])) k = i;
      }
      const Vec3 e1 = (Vec3::Unit(k) - u[k] * u).normalized(), e2 = u.cross(e1);
      r.R = Rot(u, q[2]);
      r.p = q[0] * e1 + q[1] * e2;
      r.w = u * v[2];
      r.pdot = e1 * v[0] + e2 * v[1];
      break;
    }
    case Type::kSpherical:
      r.R = ExpOfRotationVector(q.head<3>());
      r.w = r.R * v.head<3>();
      break;
    case Type::kWeld:
      break;
    case Type::kFree:
      r.p = q.head<3>();
      r.R = ExpOfRotationVector(q.tail<3>());
      r.w = r.R * v.head<3>();
      r.pdot = r.R * v.tail<3>();
      break;
  }
  return r;
}

// The same, measured from the tree's world poses and velocities with the contract's frame formulas.
Relative MeasuredRelative(const ReferenceTree& tree, const VectorXd& q, const VectorXd& v,
                          int child) {
  const ReferenceJoint& j = tree.joints()[child];
  Mat3 R_P = Mat3::Identity(), R_C;
  Vec3 a_P = Vec3::Zero(), w_P = Vec3::Zero(), adot_P = Vec3::Zero(), a_C, w_C, adot_C;
  if (j.parent >= 0) {
    tree.BodyPose(q, j.parent, &R_P, &a_P);
    tree.BodyVelocity(q, v, j.parent, &w_P, &adot_P);
  }
  tree.BodyPose(q, child, &R_C, &a_C);
  tree.BodyVelocity(q, v, child, &w_C, &adot_C);
  const Mat3 R_Jp = R_P * j.R_PJ, R_Jc = R_C * j.R_CJ;
  const Vec3 o_Jp = R_P * j.p_PJ + a_P, o_Jc = R_C * j.p_CJ + a_C;
  const Vec3 odot_Jp = adot_P + w_P.cross(R_P * j.p_PJ), odot_Jc = adot_C + w_C.cross(R_C * j.p_CJ);
  Relative r;
  r.R = R_Jp.transpose() * R_Jc;
  r.p = R_Jp.transpose() * (o_Jc - o_Jp);
  r.w = R_Jp.transpose() * (w_C - w_P);
  // d/dt (R_Jpᵀ x) = R_Jpᵀ (ẋ − ω_P × x).
  r.pdot = R_Jp.transpose() * (odot_Jc - odot_Jp - w_P.cross(o_Jc - o_Jp));
  return r;
}

// Forward kinematics and velocities against the convention table, for every type, below the world
// and below a moving parent. Exact formulas on both sides: the tolerance is round-off.
TEST(ReferenceTree, FollowsTheConventionTable) {
  std::mt19937 rng(3);
  for (Type type : AllTypes()) {
    for (int parent : {-1, 0}) {
      const std::vector<JointSpec> spec =
          parent < 0 ? std::vector<JointSpec>{{type, -1}}
                     : std::vector<JointSpec>{{Type::kFree, -1}, {type, 0}};
      const ReferenceTree tree = RandomTree(spec, rng(), Vec3(0.0, 0.0, -9.81));
      const int child = tree.num_bodies() - 1;
      for (int trial = 0; trial < 5; ++trial) {
        const VectorXd q = RandomCoordinates(rng, tree.nq());
        const VectorXd v = 2.0 * RandomCoordinates(rng, tree.nv());
        const int qo = tree.position_offset(child);
        const int n = ReferenceJointNq(type);
        const Relative expected =
            TableRelative(tree.joints()[child], q.segment(qo, n), v.segment(qo, n));
        const Relative measured = MeasuredRelative(tree, q, v, child);
        SCOPED_TRACE(::testing::Message() << "type " << static_cast<int>(type) << " parent "
                                          << parent << " trial " << trial);
        EXPECT_LE((measured.R - expected.R).norm(), 1e-13);
        EXPECT_LE((measured.p - expected.p).norm(), 1e-13);
        EXPECT_LE((measured.w - expected.w).norm(), 1e-12);
        EXPECT_LE((measured.pdot - expected.pdot).norm(), 1e-12);
      }
    }
  }
}

// BodyVelocity = d/dt BodyPose along q̇ = PositionDerivative(q, v) (this also checks J_r⁻¹ of the
// rotation vectors). Finite-difference tolerance: see the file comment.
TEST(ReferenceTree, VelocitiesAreDerivativesOfPoses) {
  std::mt19937 rng(4);
  const ReferenceTree tree = RandomTree(AllTypesTree(), 40, Vec3::Zero());
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = RandomCoordinates(rng, tree.nq());
    const VectorXd v = RandomCoordinates(rng, tree.nv());
    const VectorXd qdot = tree.PositionDerivative(q, v);
    for (int i = 0; i < tree.num_bodies(); ++i) {
      auto pose = [&](double t) {
        Mat3 R;
        Vec3 a;
        tree.BodyPose(q + t * qdot, i, &R, &a);
        MatrixXd X(3, 4);
        X << R, a;
        return X;
      };
      const MatrixXd Xdot = Derivative(pose);
      Mat3 R;
      Vec3 a, w, adot;
      tree.BodyPose(q, i, &R, &a);
      tree.BodyVelocity(q, v, i, &w, &adot);
      const Mat3 W = Xdot.leftCols<3>() * R.transpose();  // = j(ω)
      EXPECT_LE((W + W.transpose()).norm(), 1e-9) << "body " << i;
      EXPECT_LE((Vee(W) - w).norm(), 1e-9) << "body " << i;
      EXPECT_LE((Xdot.col(3) - adot).norm(), 1e-9) << "body " << i;
    }
  }
}

// M is symmetric positive definite, ½ vᵀ M v is the kinetic energy, and M is the Hessian in v of
// the kinetic energy computed here from world velocities. That energy is exactly quadratic in v, so
// the second central difference with step 1 is exact: the tolerance is the round-off of ~4 energy
// sums, ε·(9 bodies)·|T|, with |T| ≲ ‖M‖ (|v| + 2)² — 1e-11 ‖M‖ is ample.
TEST(ReferenceTree, MassMatrixIsTheKineticEnergyHessian) {
  std::mt19937 rng(5);
  const ReferenceTree tree = RandomTree(AllTypesTree(), 50, Vec3(0.0, 0.0, -9.81));
  const int n = tree.nv();
  for (int trial = 0; trial < 3; ++trial) {
    const VectorXd q = RandomCoordinates(rng, tree.nq());
    const VectorXd v = RandomCoordinates(rng, n);
    const MatrixXd M = tree.MassMatrix(q);
    ASSERT_EQ(M.rows(), n);
    ASSERT_EQ(M.cols(), n);
    EXPECT_EQ((M - M.transpose()).norm(), 0.0);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6 * eig.eigenvalues().maxCoeff());
    const double T = WorldKineticEnergy(tree, q, v);
    EXPECT_NEAR(tree.KineticEnergy(q, v), T, 1e-13 * Scale(M));
    EXPECT_NEAR(0.5 * v.dot(M * v), T, 1e-12 * Scale(M));
    MatrixXd H(n, n);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        const VectorXd ea = VectorXd::Unit(n, a), eb = VectorXd::Unit(n, b);
        H(a, b) =
            (WorldKineticEnergy(tree, q, v + ea + eb) - WorldKineticEnergy(tree, q, v + ea - eb) -
             WorldKineticEnergy(tree, q, v - ea + eb) + WorldKineticEnergy(tree, q, v - ea - eb)) /
            4.0;
      }
    }
    EXPECT_LE((H - M).norm(), 1e-11 * Scale(M));
  }
}

// Bias(q, 0) is the generalized gravity force: A(q)⁻ᵀ ∂V/∂q (v = A q̇), V computed here.
TEST(ReferenceTree, GravityBiasIsThePotentialGradient) {
  std::mt19937 rng(6);
  const ReferenceTree tree = RandomTree(AllTypesTree(), 60, Vec3(0.3, -1.2, -9.81), 0.7);
  for (int trial = 0; trial < 3; ++trial) {
    const VectorXd q = RandomCoordinates(rng, tree.nq());
    VectorXd dV(tree.nq());
    for (int k = 0; k < tree.nq(); ++k) {
      dV[k] = Derivative([&](double t) {
        return Scalar(WorldPotentialEnergy(tree, q + t * VectorXd::Unit(tree.nq(), k)));
      })(0, 0);
    }
    const VectorXd expected = VelocityMap(tree, q).transpose().partialPivLu().solve(dV);
    EXPECT_NEAR(tree.PotentialEnergy(q), WorldPotentialEnergy(tree, q), 1e-12);
    EXPECT_LE((tree.Bias(q, VectorXd::Zero(tree.nv())) - expected).norm(), 1e-9 * Scale(expected));
  }
}

// Joints with v = q̇: Bias(q, v) − Bias(q, 0) − damping·v = Ṁ v − ½ ∂/∂q (vᵀ M v), the Christoffel
// form of the Coriolis/centrifugal forces, with both derivatives of M by finite differences.
TEST(ReferenceTree, CoriolisTermsAreChristoffelSymbols) {
  std::mt19937 rng(7);
  const ReferenceTree tree = RandomTree(HolonomicVelocityTree(), 70, Vec3(0.0, 0.0, -9.81), 0.4);
  const int n = tree.nv();
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = RandomCoordinates(rng, n);
    const VectorXd v = 2.0 * RandomCoordinates(rng, n);
    ASSERT_EQ(tree.PositionDerivative(q, v), v);
    const VectorXd Mdot_v =
        Derivative([&](double t) { return MatrixXd(tree.MassMatrix(q + t * v) * v); });
    VectorXd dT(n);
    for (int k = 0; k < n; ++k) {
      dT[k] = Derivative([&](double t) {
        return Scalar(v.dot(tree.MassMatrix(q + t * VectorXd::Unit(n, k)) * v));
      })(0, 0);
    }
    const VectorXd expected = Mdot_v - 0.5 * dT;
    const VectorXd got =
        tree.Bias(q, v) - tree.Bias(q, VectorXd::Zero(n)) - DampingVector(tree).cwiseProduct(v);
    EXPECT_LE((got - expected).norm(), 1e-9 * Scale(expected)) << "trial " << trial;
  }
}

// Lagrange's equations in the true coordinates q (rotation vectors included), with v = A(q) q̇:
// T = ½ q̇ᵀ M̃ q̇, M̃ = Aᵀ M A, generalized forces Q = Aᵀ (τ − damping·v), and
// M̃ q̈ = Q − (d/dt M̃) q̇ + ½ ∂/∂q (q̇ᵀ M̃ q̇) − ∂V/∂q; then v̇ = A q̈ + Ȧ q̇. Every derivative is a
// finite difference; the solve with M̃ amplifies their error by cond(M̃) (≲ 1e3 here), hence 1e-8.
TEST(ReferenceTree, AccelerationSatisfiesLagrangesEquations) {
  std::mt19937 rng(8);
  const ReferenceTree tree = RandomTree(AllTypesTree(), 80, Vec3(0.5, 0.2, -9.81), 0.3);
  const int n = tree.nv();
  for (int trial = 0; trial < 3; ++trial) {
    const VectorXd q = RandomCoordinates(rng, n);
    const VectorXd v = RandomCoordinates(rng, n);
    const VectorXd tau = 3.0 * RandomCoordinates(rng, n);
    const VectorXd qdot = tree.PositionDerivative(q, v);
    auto Mq = [&](const VectorXd& x) {
      const MatrixXd A = VelocityMap(tree, x);
      return MatrixXd(A.transpose() * tree.MassMatrix(x) * A);
    };
    const MatrixXd A = VelocityMap(tree, q);
    const MatrixXd Mt = Mq(q);
    const VectorXd Mtdot_qdot =
        Derivative([&](double t) { return MatrixXd(Mq(q + t * qdot) * qdot); });
    const VectorXd Adot_qdot =
        Derivative([&](double t) { return MatrixXd(VelocityMap(tree, q + t * qdot) * qdot); });
    VectorXd dT(n), dV(n);
    for (int k = 0; k < n; ++k) {
      const VectorXd ek = VectorXd::Unit(n, k);
      dT[k] =
          0.5 * Derivative([&](double t) { return Scalar(qdot.dot(Mq(q + t * ek) * qdot)); })(0, 0);
      dV[k] = Derivative([&](double t) { return Scalar(WorldPotentialEnergy(tree, q + t * ek)); })(
          0, 0);
    }
    const VectorXd Q = A.transpose() * (tau - DampingVector(tree).cwiseProduct(v));
    const VectorXd qddot = Mt.ldlt().solve(Q - Mtdot_qdot + dT - dV);
    const VectorXd expected = A * qddot + Adot_qdot;
    const VectorXd vdot = tree.Acceleration(q, v, tau);
    EXPECT_LE((vdot - expected).norm(), 1e-8 * Scale(expected)) << "trial " << trial;
    // And the defining identity M v̇ + Bias = τ.
    EXPECT_LE((tree.MassMatrix(q) * vdot + tree.Bias(q, v) - tau).norm(), 1e-11 * Scale(tau));
  }
}

// A body on one revolute joint: θ̈ = (τ − m g l sin θ − d θ̇) / (I + m l²), θ from the downward
// vertical. Exact closed form: round-off tolerance.
TEST(ReferenceTree, PendulumClosedForm) {
  const double m = 1.7, l = 0.8, I = 0.05, g = 9.81, d = 0.3;
  ReferenceJoint j;
  j.type = Type::kRevolute;
  j.parent = -1;
  j.p_PJ = Vec3(0.4, -1.0, 2.0);  // where the pivot is does not matter
  j.axis = Vec3::UnitY();
  j.damping = d;
  ReferenceBody b{m, Vec3(0.0, 0.0, -l), Vec3(0.07, I, 0.02).asDiagonal()};
  const ReferenceTree tree({j}, {b}, Vec3(0.0, 0.0, -g));
  for (double theta : {0.0, 0.3, -1.1, 2.5}) {
    for (double omega : {0.0, 1.3, -2.0}) {
      const double tau = 0.9;
      const VectorXd q = VectorXd::Constant(1, theta), v = VectorXd::Constant(1, omega);
      const double expected = (tau - m * g * l * std::sin(theta) - d * omega) / (I + m * l * l);
      EXPECT_NEAR(tree.Acceleration(q, v, VectorXd::Constant(1, tau))[0], expected, 1e-13);
      EXPECT_NEAR(tree.MassMatrix(q)(0, 0), I + m * l * l, 1e-14);
      EXPECT_NEAR(tree.PotentialEnergy(q), m * g * (2.0 - l * std::cos(theta)), 1e-12);
    }
  }
}

// The same with random frames, inertia and gravity: θ̈ = (τ + w·(r × m g) − d θ̇) / I_w, with w the
// world axis, r the pivot-to-COM vector and I_w the moment of inertia about the axis line, all by
// hand.
TEST(ReferenceTree, RandomPendulumClosedForm) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const ReferenceJoint j = RandomJoint(rng, Type::kRevolute, -1, 0.25);
    const ReferenceBody b = RandomBody(rng);
    const Vec3 gravity = RandomVector(rng, 10.0);
    const ReferenceTree tree({j}, {b}, gravity);
    const double theta = RandomCoordinates(rng, 1)[0] * 3.0, omega = RandomCoordinates(rng, 1)[0],
                 tau = 0.4;
    const Vec3 u = j.axis.normalized(), w = j.R_PJ * u;
    const Mat3 R_C = j.R_PJ * Rot(u, theta) * j.R_CJ.transpose();
    const Vec3 a_C = j.p_PJ - R_C * j.p_CJ;
    const Vec3 r = a_C + R_C * b.com - j.p_PJ;
    const Vec3 r_perp = r - r.dot(w) * w;
    const double I_w =
        w.dot(R_C * b.inertia_G * R_C.transpose() * w) + b.mass * r_perp.squaredNorm();
    const double expected = (tau + w.dot(r.cross(b.mass * gravity)) - 0.25 * omega) / I_w;
    const VectorXd q = VectorXd::Constant(1, theta), v = VectorXd::Constant(1, omega);
    EXPECT_NEAR(tree.Acceleration(q, v, VectorXd::Constant(1, tau))[0], expected,
                1e-12 * std::max(1.0, std::abs(expected)));
  }
}

// Two-link planar arm (axes z, links along x, gravity −y): forward kinematics, M and Bias against
// the textbook formulas. The bodies' inertias have products Ixz, Iyz, which must not matter.
TEST(ReferenceTree, TwoLinkPlanarArm) {
  const double m1 = 1.3, m2 = 0.9, l1 = 0.7, lc1 = 0.35, lc2 = 0.4, I1 = 0.06, I2 = 0.04, g = 9.81;
  ReferenceJoint j1, j2;
  j1.type = j2.type = Type::kRevolute;
  j1.parent = -1;
  j2.parent = 0;
  j2.p_PJ = Vec3(l1, 0.0, 0.0);
  j1.axis = j2.axis = Vec3::UnitZ();
  Mat3 J1, J2;
  J1 << 0.05, 0.001, 0.01, 0.001, 0.07, -0.02, 0.01, -0.02, I1;
  J2 << 0.03, -0.002, -0.01, -0.002, 0.02, 0.005, -0.01, 0.005, I2;
  const ReferenceTree tree({j1, j2}, {{m1, Vec3(lc1, 0, 0), J1}, {m2, Vec3(lc2, 0, 0), J2}},
                           Vec3(0.0, -g, 0.0));
  std::mt19937 rng(10);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = 3.0 * RandomCoordinates(rng, 2), v = 2.0 * RandomCoordinates(rng, 2);
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c12 = std::cos(q[0] + q[1]),
                 c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Mat3 R;
    Vec3 a, w, adot;
    tree.BodyPose(q, 1, &R, &a);
    tree.BodyVelocity(q, v, 1, &w, &adot);
    EXPECT_LE((R - Rot(Vec3::UnitZ(), q[0] + q[1])).norm(), 1e-14);
    EXPECT_LE((a - Vec3(l1 * c1, l1 * s1, 0.0)).norm(), 1e-14);
    EXPECT_LE((w - Vec3(0.0, 0.0, v[0] + v[1])).norm(), 1e-14);
    EXPECT_LE((adot - l1 * v[0] * Vec3(-s1, c1, 0.0)).norm(), 1e-14);
    tree.BodyPose(q, 0, &R, &a);
    EXPECT_LE((R - Rot(Vec3::UnitZ(), q[0])).norm(), 1e-14);
    EXPECT_LE(a.norm(), 1e-14);

    Eigen::Matrix2d M;
    M(0, 0) = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    M(0, 1) = M(1, 0) = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    M(1, 1) = I2 + m2 * lc2 * lc2;
    const double h = m2 * l1 * lc2 * s2;
    const Eigen::Vector2d coriolis(-h * (2 * v[0] * v[1] + v[1] * v[1]), h * v[0] * v[0]);
    const Eigen::Vector2d gravity((m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12,
                                  m2 * lc2 * g * c12);
    EXPECT_LE((tree.MassMatrix(q) - M).norm(), 1e-14);
    EXPECT_LE((tree.Bias(q, v) - (coriolis + gravity)).norm(), 1e-13);
  }
}

// One free body, body frame = Jc at its centre of mass: Euler's and Newton's equations in body
// axes, ω̇ = J⁻¹ (n − ω × J ω), ν̇ = f/m + R_Cᵀ g − ω × ν, τ = (n, f).
TEST(ReferenceTree, FreeBodyEulerEquations) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    ReferenceJoint j = RandomJoint(rng, Type::kFree, -1, 0.0);
    j.R_CJ.setIdentity();
    j.p_CJ.setZero();
    ReferenceBody b = RandomBody(rng);
    b.com.setZero();
    const Vec3 g = RandomVector(rng, 10.0);
    const ReferenceTree tree({j}, {b}, g);
    const VectorXd q = RandomCoordinates(rng, 6), v = 2.0 * RandomCoordinates(rng, 6),
                   tau = RandomCoordinates(rng, 6);
    const Vec3 w = v.head<3>(), nu = v.tail<3>();
    const Mat3 R_C = j.R_PJ * ExpOfRotationVector(q.tail<3>());
    const Vec3 wdot = b.inertia_G.inverse() * (tau.head<3>() - w.cross(b.inertia_G * w));
    const Vec3 nudot = tau.tail<3>() / b.mass + R_C.transpose() * g - w.cross(nu);
    const VectorXd vdot = tree.Acceleration(q, v, tau);
    EXPECT_LE((vdot.head<3>() - wdot).norm(), 1e-12 * Scale(wdot));
    EXPECT_LE((vdot.tail<3>() - nudot).norm(), 1e-12 * Scale(nudot));
    Mat3 R;
    Vec3 a;
    tree.BodyPose(q, 0, &R, &a);
    EXPECT_LE((R - R_C).norm(), 1e-13);
    EXPECT_LE((a - (j.p_PJ + j.R_PJ * q.head<3>())).norm(), 1e-13);
  }
}

// A spherical joint equals revolutes about x, y, z (two massless links between) after the change of
// coordinates R = Rx(α) Ry(β) Rz(γ) = exp(j(φ)), ω_b = E(θ) θ̇ with ω_b = Rᵀ ω (Jc axes):
// M_rev = Eᵀ M_sph E, and under τ_rev = Eᵀ τ_sph the accelerations agree, v̇ = E θ̈ + Ė θ̇.
TEST(ReferenceTree, SphericalEqualsThreeRevolutes) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const ReferenceJoint s = RandomJoint(rng, Type::kSpherical, -1, 0.0);
    const ReferenceBody body = RandomBody(rng);
    const Vec3 g = RandomVector(rng, 10.0);
    const ReferenceTree sph({s}, {body}, g);
    ReferenceJoint rx = s, ry, rz;
    rx.type = ry.type = rz.type = Type::kRevolute;
    rx.R_CJ.setIdentity();
    rx.p_CJ.setZero();
    rx.axis = Vec3::UnitX();
    ry.parent = 0;
    ry.axis = Vec3::UnitY();
    rz.parent = 1;
    rz.axis = Vec3::UnitZ();
    rz.R_CJ = s.R_CJ;
    rz.p_CJ = s.p_CJ;
    const ReferenceBody massless{0.0, Vec3::Zero(), Mat3::Zero()};
    const ReferenceTree rev({rx, ry, rz}, {massless, massless, body}, g);

    const VectorXd theta = RandomCoordinates(rng, 3), thetadot = 2.0 * RandomCoordinates(rng, 3);
    auto E = [](const VectorXd& t) {
      const Mat3 Ry = Rot(Vec3::UnitY(), t[1]), Rz = Rot(Vec3::UnitZ(), t[2]);
      Mat3 e;
      e << (Ry * Rz).transpose() * Vec3::UnitX(), Rz.transpose() * Vec3::UnitY(), Vec3::UnitZ();
      return e;
    };
    const Mat3 R =
        Rot(Vec3::UnitX(), theta[0]) * Rot(Vec3::UnitY(), theta[1]) * Rot(Vec3::UnitZ(), theta[2]);
    const Eigen::AngleAxisd aa(R);
    const VectorXd phi = aa.angle() * aa.axis();
    const MatrixXd E0 = E(theta);
    const VectorXd w = E0 * thetadot;
    // The rotation vector's rate, and the pose of the body, agree.
    const VectorXd phidot = Derivative([&](double t) {
      const Eigen::AngleAxisd x(Mat3(Rot(Vec3::UnitX(), theta[0] + t * thetadot[0]) *
                                     Rot(Vec3::UnitY(), theta[1] + t * thetadot[1]) *
                                     Rot(Vec3::UnitZ(), theta[2] + t * thetadot[2])));
      return MatrixXd(x.angle() * x.axis());
    });
    EXPECT_LE((sph.PositionDerivative(phi, w) - phidot).norm(), 1e-9 * Scale(phidot));
    Mat3 Ra, Rb;
    Vec3 a_sph, a_rev;
    sph.BodyPose(phi, 0, &Ra, &a_sph);
    rev.BodyPose(theta, 2, &Rb, &a_rev);
    EXPECT_LE((Ra - Rb).norm(), 1e-13);
    EXPECT_LE((a_sph - a_rev).norm(), 1e-13);

    const MatrixXd Ms = sph.MassMatrix(phi), Mr = rev.MassMatrix(theta);
    EXPECT_LE((Mr - E0.transpose() * Ms * E0).norm(), 1e-12 * Scale(Ms));
    const VectorXd tau = RandomCoordinates(rng, 3);
    const VectorXd Edot_thetadot =
        Derivative([&](double t) { return MatrixXd(E(theta + t * thetadot) * thetadot); });
    const VectorXd expected =
        E0 * rev.Acceleration(theta, thetadot, E0.transpose() * tau) + Edot_thetadot;
    const VectorXd got = sph.Acceleration(phi, w, tau);
    EXPECT_LE((got - expected).norm(), 1e-9 * Scale(expected));
  }
}

// Classical RK4 on (q, v) with q̇ = PositionDerivative(q, v), plus the work W of the joint efforts
// and dampers, Ẇ = τᵀ v − damping·|v|². Returns the largest |E(t) − E(0) − W(t)| on the way.
struct Trajectory {
  double max_error = 0.0;
  double energy_scale = 0.0;
  double max_rotation_vector = 0.0;
};

Trajectory IntegrateRk4(const ReferenceTree& tree, VectorXd q, VectorXd v, const VectorXd& tau,
                        double dt, int steps) {
  const VectorXd d = DampingVector(tree);
  const int nq = tree.nq(), nv = tree.nv();
  auto f = [&](const VectorXd& x) {
    VectorXd dx(nq + nv + 1);
    const VectorXd qq = x.head(nq), vv = x.segment(nq, nv);
    dx.head(nq) = tree.PositionDerivative(qq, vv);
    dx.segment(nq, nv) = tree.Acceleration(qq, vv, tau);
    dx[nq + nv] = tau.dot(vv) - vv.dot(d.cwiseProduct(vv));
    return dx;
  };
  auto energy = [&](const VectorXd& x) {
    return tree.KineticEnergy(x.head(nq), x.segment(nq, nv)) + tree.PotentialEnergy(x.head(nq));
  };
  VectorXd x(nq + nv + 1);
  x << q, v, 0.0;
  const double E0 = energy(x);
  Trajectory out;
  for (int s = 0; s < steps; ++s) {
    const VectorXd k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2),
                   k4 = f(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    out.max_error = std::max(out.max_error, std::abs(energy(x) - E0 - x[nq + nv]));
    out.energy_scale =
        std::max(out.energy_scale, tree.KineticEnergy(x.head(nq), x.segment(nq, nv)));
    for (int i = 0; i < tree.num_bodies(); ++i) {
      const Type t = tree.joints()[i].type;
      if (t == Type::kSpherical || t == Type::kFree) {
        const int o = tree.position_offset(i) + (t == Type::kFree ? 3 : 0);
        out.max_rotation_vector = std::max(out.max_rotation_vector, x.segment<3>(o).norm());
      }
    }
  }
  return out;
}

void ExpectFourthOrderBalance(const ReferenceTree& tree, unsigned seed, double tau_scale, double dt,
                              double T) {
  std::mt19937 rng(seed);
  const VectorXd q = RandomCoordinates(rng, tree.nq()), v = RandomCoordinates(rng, tree.nv());
  const VectorXd tau = tau_scale * RandomCoordinates(rng, tree.nv());
  const int steps = static_cast<int>(std::lround(T / dt));
  const Trajectory coarse = IntegrateRk4(tree, q, v, tau, dt, steps);
  const Trajectory fine = IntegrateRk4(tree, q, v, tau, dt / 2, 2 * steps);
  // A rotation vector may pass |φ| = π (J_r⁻¹ is finite there) but must stay away from 2π, where
  // J_r⁻¹ is singular.
  EXPECT_LT(coarse.max_rotation_vector, 5.0);
  // RK4's error is O(dt⁴): halving dt divides it by ≈ 16 when the model conserves energy (a model
  // error would leave an imbalance independent of dt). 10 allows for pre-asymptotic behaviour.
  EXPECT_GT(coarse.max_error, 10.0 * fine.max_error)
      << "coarse " << coarse.max_error << " fine " << fine.max_error;
  EXPECT_LE(fine.max_error, 1e-8 * coarse.energy_scale)
      << "coarse " << coarse.max_error << " fine " << fine.max_error;
}

// No efforts, no dampers: E = T + V is conserved, for a chain of five bodies and the all-types
// tree.
TEST(ReferenceTree, EnergyIsConservedAlongRk4Trajectories) {
  const Vec3 g(0.0, 0.0, -9.81);
  ExpectFourthOrderBalance(RandomTree({{Type::kRevolute, -1},
                                       {Type::kUniversal, 0},
                                       {Type::kSpherical, 1},
                                       {Type::kPlanar, 2},
                                       {Type::kCylindrical, 3}},
                                      120, g),
                           121, 0.0, 5e-4, 1.0);
  ExpectFourthOrderBalance(RandomTree(AllTypesTree(), 122, g), 123, 0.0, 4e-3, 1.0);
}

// Efforts and dampers: E(t) − E(0) = ∫ (τᵀ v − damping·|v|²) dt.
TEST(ReferenceTree, PowerBalanceWithEffortsAndDampers) {
  ExpectFourthOrderBalance(RandomTree(AllTypesTree(), 130, Vec3(1.0, 0.5, -9.81), 0.5), 131, 2.0,
                           4e-3, 1.0);
}

// ConstrainedAcceleration: C = I gives Acceleration; for a random C it equals the KKT solution of
// M v̇ + Gᵀ λ = τ − Bias, G v̇ = 0 (G C = 0, rows spanning the complement); and a gear pair on
// vertical axes has ẇ = (τ1 + r τ2 − (d1 + r² d2) w) / (I1 + r² I2).
TEST(ReferenceTree, ConstrainedAcceleration) {
  std::mt19937 rng(14);
  const ReferenceTree tree = RandomTree(AllTypesTree(), 140, Vec3(0.0, 0.0, -9.81), 0.2);
  const int n = tree.nv();
  const VectorXd q = RandomCoordinates(rng, n), tau = RandomCoordinates(rng, n);
  const VectorXd v = RandomCoordinates(rng, n);
  EXPECT_LE((tree.ConstrainedAcceleration(q, v, MatrixXd::Identity(n, n), tau) -
             tree.Acceleration(q, v, tau))
                .norm(),
            1e-12 * Scale(tree.Acceleration(q, v, tau)));

  const int nw = n - 5;
  MatrixXd C(n, nw);
  for (int k = 0; k < nw; ++k) C.col(k) = RandomCoordinates(rng, n);
  const VectorXd w = RandomCoordinates(rng, nw);
  const VectorXd v_full = C * w;
  const Eigen::HouseholderQR<MatrixXd> qr(C);
  const MatrixXd G = (qr.householderQ() * MatrixXd::Identity(n, n)).rightCols(n - nw).transpose();
  ASSERT_LE((G * C).norm(), 1e-12 * C.norm());
  MatrixXd K = MatrixXd::Zero(n + n - nw, n + n - nw);
  K.topLeftCorner(n, n) = tree.MassMatrix(q);
  K.topRightCorner(n, n - nw) = G.transpose();
  K.bottomLeftCorner(n - nw, n) = G;
  VectorXd rhs = VectorXd::Zero(K.rows());
  rhs.head(n) = tau - tree.Bias(q, v_full);
  const VectorXd kkt = K.partialPivLu().solve(rhs).head(n);
  const VectorXd wdot = tree.ConstrainedAcceleration(q, v_full, C, tau);
  ASSERT_EQ(wdot.size(), nw);
  EXPECT_LE((C * wdot - kkt).norm(), 1e-10 * Scale(kkt));

  // Gear pair.
  const double r = -2.5, d1 = 0.1, d2 = 0.3;
  ReferenceJoint j1 = RandomJoint(rng, Type::kRevolute, -1, d1),
                 j2 = RandomJoint(rng, Type::kRevolute, -1, d2);
  ReferenceBody b1 = RandomBody(rng), b2 = RandomBody(rng);
  for (auto [j, b] : {std::pair{&j1, &b1}, std::pair{&j2, &b2}}) {
    j->R_PJ.setIdentity();
    j->axis = Vec3::UnitZ();                           // the gravity direction: no gravity torque
    b->com = j->p_CJ + j->R_CJ * Vec3(0.0, 0.0, 0.3);  // on the axis
  }
  const ReferenceTree gears({j1, j2}, {b1, b2}, Vec3(0.0, 0.0, -9.81));
  auto axial = [](const ReferenceJoint& j, const ReferenceBody& b) {
    const Vec3 u = j.R_CJ * Vec3::UnitZ();  // the axis in body coordinates
    return u.dot(b.inertia_G * u);
  };
  const double I1 = axial(j1, b1), I2 = axial(j2, b2);
  const Eigen::Vector2d Cg(1.0, r), tg(0.7, -0.2);
  const double wg = 1.4;
  const double expected = (tg[0] + r * tg[1] - (d1 + r * r * d2) * wg) / (I1 + r * r * I2);
  const VectorXd qg = RandomCoordinates(rng, 2);
  EXPECT_NEAR(gears.ConstrainedAcceleration(qg, Cg * wg, Cg, tg)[0], expected,
              1e-13 * std::max(1.0, std::abs(expected)));
}

}  // namespace
}  // namespace orthodyn::testing
