#include "orthodyn/joints/primitives.h"

#include <gtest/gtest.h>
#include <orthodyn/testing/joint_conformance.h>

#include <cmath>
#include <limits>
#include <random>

namespace orthodyn::primitives {
namespace {

namespace ci = testing::conformance_internal;
using Vec24 = Eigen::Matrix<double, 24, 1>;

// A general 3 × 4 matrix (not a rigid pose): the primitives are polynomials and must be exact
// everywhere, not only where R is a rotation.
Mat34 RandomX(std::mt19937& rng) {
  Mat34 X;
  X.leftCols<3>() = ci::RandomRotation(rng) + 0.2 * Mat3(ci::RandomUniform(rng, 9, 1.0).data());
  X.col(3) = ci::RandomVec3(rng, 1.0);
  return X;
}

struct Pair {
  Mat34 X_i, X_j, Xdot_i, Xdot_j;
  Vec24 x() const {
    Vec24 v;
    v << Eigen::Map<const Vec12>(X_i.data()), Eigen::Map<const Vec12>(X_j.data());
    return v;
  }
  Vec24 xdot() const {
    Vec24 v;
    v << Eigen::Map<const Vec12>(Xdot_i.data()), Eigen::Map<const Vec12>(Xdot_j.data());
    return v;
  }
};

Pair RandomPair(std::mt19937& rng) {
  return {RandomX(rng), RandomX(rng), RandomX(rng), RandomX(rng)};
}

double Eval(const BilinearRow& row, const Vec24& x) {
  return row.Residual(Eigen::Map<const Mat34>(x.data()), Eigen::Map<const Mat34>(x.data() + 12));
}

Eigen::Matrix<double, 1, 24> Gradient(const BilinearRow& row, const Vec24& x) {
  Eigen::MatrixXd G(1, 24);
  row.CalcJacobian(Eigen::Map<const Mat34>(x.data()), Eigen::Map<const Mat34>(x.data() + 12),
                   G.leftCols(12), G.rightCols(12));
  return G;
}

Eigen::MatrixXd Hessian(const BilinearRow& row, double mu) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(24, 24);
  row.AddHessianContraction(mu, H.topLeftCorner(12, 12), H.topRightCorner(12, 12),
                            H.bottomLeftCorner(12, 12), H.bottomRightCorner(12, 12));
  return H;
}

// Rounding bounds for these O(1) polynomials (see the model in
// orthodyn/testing/joint_conformance.h): δ = K u s² per evaluation; a central difference of a
// quadratic is exact up to δ/h.
constexpr double kU = std::numeric_limits<double>::epsilon();
constexpr double kDelta = 64.0 * kU * 9.0;  // s ≤ 3 for these samples

TEST(JointPrimitives, ResidualsAreTheFormulasOfDesign) {
  std::mt19937 rng(1);
  for (int sample = 0; sample < 10; ++sample) {
    const Pair p = RandomPair(rng);
    const Vec3 u = ci::RandomVec3(rng, 1.0), v = ci::RandomVec3(rng, 1.0);
    const Vec3 w = ci::RandomVec3(rng, 1.0), p_i = ci::RandomVec3(rng, 1.0);
    const Vec3 p_j = ci::RandomVec3(rng, 1.0);
    const Mat3 R_i = p.X_i.leftCols<3>(), R_j = p.X_j.leftCols<3>();
    const Vec3 P_i = R_i * p_i + p.X_i.col(3), P_j = R_j * p_j + p.X_j.col(3);
    EXPECT_NEAR(Dot1(u, v).Residual(p.X_i, p.X_j), (R_i * u).dot(R_j * v), kDelta);
    EXPECT_NEAR(PointInPlane(w, p_i, p_j).Residual(p.X_i, p.X_j), (R_i * w).dot(P_j - P_i), kDelta);
    EXPECT_NEAR(Distance(p_i, p_j, 0.7).Residual(p.X_i, p.X_j), (P_i - P_j).squaredNorm() - 0.49,
                kDelta);
    const PointCoincidence point{p_i, p_j};
    EXPECT_LE((point.Residual(p.X_i, p.X_j) - (P_i - P_j)).cwiseAbs().maxCoeff(), kDelta);
  }
}

TEST(JointPrimitives, JacobianGammaAndHessianAreExactDerivatives) {
  std::mt19937 rng(2);
  constexpr double h = 1e-5;
  for (int sample = 0; sample < 10; ++sample) {
    const Pair p = RandomPair(rng);
    const Vec3 a = ci::RandomVec3(rng, 1.0), b = ci::RandomVec3(rng, 1.0);
    const Vec3 c = ci::RandomVec3(rng, 1.0);
    for (const BilinearRow& row : {Dot1(a, b), PointInPlane(a, b, c), Distance(b, c, 0.3)}) {
      const Vec24 x = p.x(), xdot = p.xdot();
      const Eigen::Matrix<double, 1, 24> G = Gradient(row, x);
      const Eigen::MatrixXd H = Hessian(row, 1.0);
      for (int col = 0; col < 24; ++col) {
        Vec24 xa = x, xb = x;
        xa(col) += h;
        xb(col) -= h;
        // Φ quadratic: the central difference has no truncation error, only δ/h rounding.
        EXPECT_NEAR(G(col), (Eval(row, xa) - Eval(row, xb)) / (2 * h), kDelta / h);
        // G linear: its difference is exact up to rounding of G (entries ≤ s).
        const Eigen::Matrix<double, 1, 24> dG = (Gradient(row, xa) - Gradient(row, xb)) / (2 * h);
        EXPECT_LE((dG.transpose() - H.col(col)).cwiseAbs().maxCoeff(), kDelta / h);
      }
      // γ = −ẋᵀ∇²Φẋ, and ∇²Φ from the 4 × 4 coefficients: block (k, l) = S_kl ⊗ I₃.
      const double gamma = row.CalcGamma(Eigen::Map<const Mat34>(xdot.data()),
                                         Eigen::Map<const Mat34>(xdot.data() + 12));
      EXPECT_NEAR(gamma, -xdot.dot(H * xdot), 64 * kDelta);
      for (int k = 0; k < 2; ++k) {
        for (int l = 0; l < 2; ++l) {
          const Mat4 S = row.HessianCoefficients(k, l);
          Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(12, 12);
          for (int m = 0; m < 4; ++m) {
            for (int n = 0; n < 4; ++n) kron.block(3 * m, 3 * n, 3, 3) = S(m, n) * Mat3::Identity();
          }
          EXPECT_EQ(H.block(12 * k, 12 * l, 12, 12), kron);
        }
      }
      // The contraction scales with μ and adds.
      EXPECT_LE((Hessian(row, -2.5) + 2.5 * H).cwiseAbs().maxCoeff(), kDelta);
    }
  }
}

TEST(JointPrimitives, PointCoincidenceJacobianIsConstant) {
  const PointCoincidence point{Vec3(0.1, -0.2, 0.3), Vec3(-0.4, 0.5, 0.6)};
  Eigen::MatrixXd G(3, 24);
  point.CalcJacobian(G.leftCols(12), G.rightCols(12));
  std::mt19937 rng(3);
  const Pair p = RandomPair(rng);
  // Linear: Φ(x) = G x exactly.
  EXPECT_LE((G * p.x() - point.Residual(p.X_i, p.X_j)).cwiseAbs().maxCoeff(), kDelta);
}

TEST(JointPrimitives, WorldIsAnOrdinaryBody) {
  // Body i = the world [I | 0]: the row is the same polynomial evaluated there.
  const Mat34 world = Mat34::Identity();
  std::mt19937 rng(4);
  const Mat34 X_j = RandomX(rng);
  const Vec3 u(0.3, 0.4, -0.5), v(0.1, -0.7, 0.2);
  EXPECT_NEAR(Dot1(u, v).Residual(world, X_j), u.dot(X_j.leftCols<3>() * v), kDelta);
}

}  // namespace
}  // namespace orthodyn::primitives
