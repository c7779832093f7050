#pragma once

#include <string>
#include <vector>

#include "orthodyn/export.h"
#include "orthodyn/solvers/cholmod_solver.h"

namespace orthodyn {

/// A left-looking sparse LLᵀ in a pattern fixed at Analyze(), for systems whose fronts are too
/// narrow for supernodes (trees: a robot's S has a few hundred entries), where CHOLMOD's general
/// drivers cost more than the arithmetic. The ordering is given (CHOLMOD's fill-reducing one), so
/// both factorizations eliminate in the same order and make the same fill; only the bookkeeping
/// differs. The calls are CholmodSolver's for kCholesky (values, Factorize, Solve, PivotsByRow).
/// Allocates nothing after Analyze(). Not thread-safe: one per Workspace.
class ORTHODYN_EXPORT SimplicialCholesky {
 public:
  /// Symbolic factorization of the n × n lower-triangular pattern (CSC, rows sorted) under the
  /// ordering `permutation` (entry k is the row eliminated k-th).
  void Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index,
               const std::vector<int>& permutation);
  /// The value array of the analysed pattern, in the order of row_index.
  double* values() { return a_values_.data(); }
  const double* values() const { return a_values_.data(); }
  FactorStatus Factorize();
  /// x = A⁻¹ b with the current factor; b and x have n entries and may alias.
  [[nodiscard]] FactorStatus Solve(const double* b, double* x);
  /// L_kk² for each row of the original matrix, mapped through the permutation.
  void PivotsByRow(double* d) const;
  int size() const { return n_; }
  int num_analyses() const { return num_analyses_; }
  int num_factorizations() const { return num_factorizations_; }

 private:
  int n_ = 0;
  std::vector<int> permutation_;        // position k → original row
  std::vector<int> inverse_;            // original row → position
  std::vector<double> a_values_;        // the matrix, in the caller's pattern
  std::vector<int> a_to_l_;             // each entry of a_values_ → its place in l_values_
  std::vector<int> l_col_ptr_, l_row_;  // L, permuted, rows sorted, diagonal first
  std::vector<double> l_values_;
  // Row structure of L: for row j, the entries L(j, k), k < j, as (column, place in l_values_).
  std::vector<int> row_ptr_, row_col_, row_place_;
  std::vector<double> work_;  // n, dense
  int num_analyses_ = 0;
  int num_factorizations_ = 0;
};

}  // namespace orthodyn
