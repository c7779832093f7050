#pragma once

#include <memory>
#include <string>
#include <vector>

#include "orthodyn/export.h"

namespace orthodyn {

/// The outcome of a CHOLMOD call. On a failed factorization, `singular` says whether the matrix
/// broke down numerically (then `failed_row` is the row of the original matrix at which it did,
/// and the owner of that row is the element to report) or CHOLMOD itself failed (memory, invalid
/// input; `message` says which).
struct FactorStatus {
  bool ok = true;
  bool singular = false;
  int failed_row = -1;
  std::string message;
};

/// CHOLMOD's sparse Cholesky of a symmetric positive definite matrix given by its lower triangle:
/// the pattern is analysed once (fill-reducing ordering, symbolic factor), then every Factorize()
/// reuses it with new values and every Solve() reuses the factor and CHOLMOD's workspaces.
/// CHOLMOD never prints; every status becomes a message. Not thread-safe: one per Workspace.
class ORTHODYN_EXPORT CholmodSolver {
 public:
  enum class Factorization {
    /// LLᵀ of a symmetric positive definite matrix; CHOLMOD picks supernodal or simplicial.
    kCholesky,
    /// Simplicial LDLᵀ, for quasi-definite matrices [A Bᵀ; B −C] (A, C positive definite), which
    /// have an LDLᵀ factorization for every ordering.
    kQuasiDefiniteLdlt,
  };
  explicit CholmodSolver(Factorization factorization = Factorization::kCholesky);
  ~CholmodSolver();
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  /// CHOLMOD's fill-reducing ordering of a pattern, and whether it would factor supernodally.
  struct Ordering {
    std::vector<int> permutation;  ///< entry k is the row eliminated k-th
    bool supernodal = false;
  };
  /// The ordering of the n × n lower-triangular pattern (CSC, rows sorted), without keeping a
  /// factor: for a factorization that is not CHOLMOD's (SimplicialCholesky).
  static Ordering Order(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index,
                        Factorization factorization = Factorization::kCholesky);

  /// Symbolic analysis of the n × n lower-triangular pattern (CSC, rows sorted).
  void Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index);
  /// The same with its ordering already computed by Order().
  void Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index,
               const Ordering& ordering);
  /// The value array of the analysed pattern, in the order of row_index; fill it, then Factorize().
  double* values();
  const double* values() const;
  FactorStatus Factorize();
  /// x = A⁻¹ b with the current factor. b and x have n entries and may alias. A failure
  /// (CHOLMOD's status) comes back in the status, never as a silent garbage x.
  [[nodiscard]] FactorStatus Solve(const double* b, double* x);

  /// CHOLMOD's cheap estimate of the reciprocal condition number, (min/max diagonal of L)², of
  /// the current factor; near round-off it means the matrix is numerically singular even when
  /// every pivot came out positive.
  /// @throws std::runtime_error with CHOLMOD's status if it cannot compute it.
  double rcond();
  /// The pivot belonging to each row of the original matrix (n entries written to d): D's
  /// diagonal for LDLᵀ, L_kk² for LLᵀ (simplicial or supernodal), mapped through the permutation.
  void PivotsByRow(double* d) const;
  /// n, the order of the analysed matrix (0 before Analyze).
  int size() const;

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
