// CholmodSolver factors the caller's matrix in CHOLMOD's fill-reducing order and solves with the
// factor itself (simplicial LLᵀ or LDLᵀ, or supernodal): every kind against a dense solve.
#include "orthodyn/solvers/cholmod_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <vector>

namespace orthodyn {
namespace {

struct LowerPattern {
  int n = 0;
  std::vector<int> col_ptr, row_index;
  std::vector<double> values;
};

// The lower triangle of a dense symmetric matrix, entries with |a| > 0 (rows sorted).
LowerPattern Lower(const Eigen::MatrixXd& K) {
  LowerPattern p;
  p.n = static_cast<int>(K.rows());
  p.col_ptr.push_back(0);
  for (int c = 0; c < p.n; ++c) {
    for (int r = c; r < p.n; ++r) {
      if (K(r, c) == 0.0 && r != c) continue;
      p.row_index.push_back(r);
      p.values.push_back(K(r, c));
    }
    p.col_ptr.push_back(static_cast<int>(p.row_index.size()));
  }
  return p;
}

// The 5-point Laplacian of an m × m grid plus the identity: AMD's fill on it is dense enough that
// CHOLMOD goes supernodal.
Eigen::MatrixXd GridLaplacian(int m) {
  const int n = m * m;
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const int k = i * m + j;
      K(k, k) += 4.0;
      if (i + 1 < m) K(k, k + m) = K(k + m, k) = -1.0;
      if (j + 1 < m) K(k, k + 1) = K(k + 1, k) = -1.0;
    }
  }
  return K;
}

// ‖x − K⁻¹b‖ / ‖K⁻¹b‖ ≤ n ε κ(K): κ ≤ (1 + 8) / 1 = 9 for the grid, small for the others.
double SolveError(CholmodSolver* solver, const Eigen::MatrixXd& K) {
  const LowerPattern p = Lower(K);
  solver->Analyze(p.n, p.col_ptr, p.row_index);
  std::copy(p.values.begin(), p.values.end(), solver->values());
  EXPECT_TRUE(solver->Factorize().ok);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(p.n, -1.0, 2.0);
  Eigen::VectorXd x(p.n);
  EXPECT_TRUE(solver->Solve(b.data(), x.data()).ok);
  const Eigen::VectorXd exact = K.lu().solve(b);
  // Solving in place gives the same.
  Eigen::VectorXd y = b;
  EXPECT_TRUE(solver->Solve(y.data(), y.data()).ok);
  EXPECT_EQ(x, y);
  return (x - exact).norm() / exact.norm();
}

// A dense block makes CHOLMOD's flops per factor entry (about n / 3) pass its supernodal switch
// (40); the grid around it gives the supernodes rows below their columns.
TEST(CholmodSolver, SupernodalFactorSolvesADenseBlockInAGrid) {
  Eigen::MatrixXd K = GridLaplacian(16);
  const int dense = 160;
  for (int r = 0; r < dense; ++r) {
    for (int c = 0; c < dense; ++c) K(r, c) += (r == c ? dense : 0.0) + 1.0 / (1.0 + r + c);
  }
  CholmodSolver solver;
  const double error = SolveError(&solver, K);
  EXPECT_EQ(solver.method(), "supernodal");
  // κ(K) ≤ (max row sum) / (min Gershgorin margin), about 2 here.
  EXPECT_LE(error, K.rows() * 1e-16 * 10);
}

TEST(CholmodSolver, SimplicialFactorSolvesATridiagonalMatrix) {
  const int n = 50;
  Eigen::MatrixXd K = 3.0 * Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k + 1 < n; ++k) K(k, k + 1) = K(k + 1, k) = -1.0;
  CholmodSolver solver;
  const double error = SolveError(&solver, K);
  EXPECT_EQ(solver.method(), "simplicial");
  EXPECT_LE(error, n * 1e-16 * 5);  // κ ≤ (3 + 2) / (3 − 2)
}

// [A Bᵀ; B −C] with A, C positive definite: negative pivots, any ordering.
TEST(CholmodSolver, QuasiDefiniteLdltSolvesASaddlePointMatrix) {
  const int na = 12, nc = 5;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(na + nc, na + nc);
  K.topLeftCorner(na, na) = 4.0 * Eigen::MatrixXd::Identity(na, na);
  for (int k = 0; k + 1 < na; ++k) K(k, k + 1) = K(k + 1, k) = 1.0;
  for (int r = 0; r < nc; ++r) {
    K(na + r, 2 * r) = K(2 * r, na + r) = 1.0;
    K(na + r, 2 * r + 1) = K(2 * r + 1, na + r) = -0.5;
    K(na + r, na + r) = -0.1;
  }
  CholmodSolver solver(CholmodSolver::Factorization::kQuasiDefiniteLdlt);
  const double error = SolveError(&solver, K);
  EXPECT_EQ(solver.method(), "simplicial");
  const double kappa =
      1.0 / K.jacobiSvd().singularValues().tail<1>()(0) * K.jacobiSvd().singularValues()(0);
  EXPECT_LE(error, (na + nc) * 1e-16 * kappa * 10);
}

}  // namespace
}  // namespace orthodyn
