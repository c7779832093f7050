#pragma once

#include <memory>
#include <string>
#include <vector>

#include "orthodyn/export.h"

namespace orthodyn {

/// The outcome of a numeric factorization. On failure, `failed_row` is the row of the original
/// matrix at which it broke down (the owner of that row is the element to report).
struct FactorStatus {
  bool ok = true;
  int failed_row = -1;
  std::string message;
};

/// CHOLMOD's sparse Cholesky of a symmetric positive definite matrix given by its lower triangle:
/// the pattern is analysed once (fill-reducing ordering, symbolic factor), then every Factorize()
/// reuses it with new values and every Solve() reuses the factor and CHOLMOD's workspaces.
/// CHOLMOD never prints; every status becomes a message. Not thread-safe: one per Workspace.
class ORTHODYN_EXPORT CholmodSolver {
 public:
  CholmodSolver();
  ~CholmodSolver();
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  /// Symbolic analysis of the n × n lower-triangular pattern (CSC, rows sorted).
  void Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index);
  /// The value array of the analysed pattern, in the order of row_index; fill it, then Factorize().
  double* values();
  FactorStatus Factorize();
  /// x = A⁻¹ b with the current factor. b and x have n entries and may not alias.
  void Solve(const double* b, double* x);

  int num_analyses() const { return num_analyses_; }
  int num_factorizations() const { return num_factorizations_; }
  /// "supernodal" or "simplicial", as CHOLMOD chose.
  std::string method() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int num_analyses_ = 0;
  int num_factorizations_ = 0;
};

}  // namespace orthodyn
