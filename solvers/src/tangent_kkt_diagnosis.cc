// Failure diagnosis of TangentKktSolver: which pivots mean "singular", and which elements (joints,
// bodies) own the rows that make the matrix singular.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn {
namespace {

// On an equilibrated matrix (unit diagonal, or unit largest entry per row) a pivot below this
// fraction of the row's diagonal is round-off of a zero: the matrix is singular at double
// precision. Schur: S's condition number is about 1/(smallest pivot), and 1e14 leaves two digits.
constexpr double kSingularSchurPivot = 1e-14;
// Augmented: pivots of M̂₆ + ÂᵀÂ rows; a body direction without inertia and without a joint row
// has a pivot of round-off size, about 1e-16 relative.
constexpr double kSingularAugmentedPivot = 1e-12;
// Matrices up to this size are diagnosed densely, by the null vector.
constexpr int kMaxDenseDiagnosis = 3000;

}  // namespace

// CHOLMOD fails only on a pivot ≤ 0; a matrix that is singular in exact arithmetic (redundant
// joints, a free axis without inertia) usually gives a pivot of round-off size instead. Catch
// those, on the equilibrated matrix, so that the verdict does not depend on units.
void TangentKktSolver::CheckPivots(FactorStatus* status) {
  if (!structure_->use_augmented) {
    if (structure_->num_rows == 0) return;
    // The pivots of Ŝ = L Lᵀ are L_kk² (each ≤ 1, since diag Ŝ = 1).
    Eigen::VectorXd& pivots = mu_rhs_;  // free until the next Solve
    WithSchurFactor([&](const auto& factor) { factor.PivotsByRow(pivots.data()); });
    Eigen::Index row = 0;
    const double smallest = pivots.minCoeff(&row);
    smallest_schur_pivot_ = smallest;
    small_pivots_ = static_cast<int>((pivots.array() < kRedundantPivot).count());
    if (!(smallest > kSingularSchurPivot)) {
      status->ok = false;
      status->singular = true;
      status->failed_row = static_cast<int>(row);
      status->message = fmt::format(
          "numerically singular: pivot {:.1e} of the equilibrated matrix (1 is ideal)", smallest);
    }
    return;
  }
  const auto& p = structure_->augmented;
  const int body_rows = kTangentDim * model_->num_bodies();
  cholmod_.PivotsByRow(z_correction_.data());
  const double* values = cholmod_.values();
  // Only body rows are checked: the ordering is free, so a joint row eliminated before its bodies
  // has the pivot −δ whether or not it is redundant. A body direction that no joint touches keeps
  // a round-off pivot in any ordering. Redundant joint rows are regularized by δ on this path.
  for (int i = 0; i < body_rows; ++i) {
    const double d = std::abs(z_correction_(i));
    const double diagonal = values[p.body_blocks[static_cast<size_t>(i / kTangentDim)]
                                       .col_start[static_cast<size_t>(i % kTangentDim)] +
                                   i % kTangentDim];
    if (d <= kSingularAugmentedPivot * std::abs(diagonal)) {
      status->ok = false;
      status->singular = true;
      status->failed_row = i;
      status->message = fmt::format("pivot {:.1e} of the equilibrated matrix", z_correction_(i));
      return;
    }
  }
}

// The element owning a row of the factored matrix: a body's tangent row (augmented path) or a
// joint row.
std::string TangentKktSolver::ElementOfRow(int row) const {
  const Model& model = *model_;
  const int body_rows = structure_->use_augmented ? kTangentDim * model.num_bodies() : 0;
  if (row < body_rows) {
    return fmt::format("body '{}'", model.body(BodyIndex(row / kTangentDim)).name());
  }
  return model.RowGroupLabel(structure_->row_joint[static_cast<size_t>(row - body_rows)]);
}

// Names what makes the matrix singular: the owner of the row whose pivot failed (mapped back
// through CHOLMOD's permutation), and, for matrices of moderate size, every element with weight in
// the eigenvector of the smallest eigenvalue (dense, only on this failure path), which names all
// the rows of a dependent set, not just the one eliminated last.
void TangentKktSolver::ThrowSingular(const FactorStatus& status, double t) {
  const int n = structure_->use_augmented ? cholmod_.size() : SchurSize();
  if (!status.singular) {
    throw NumericalError(
        fmt::format("t = {:.6g}: CHOLMOD could not factor the {} × {} constraint matrix: {}", t, n,
                    n, status.message),
        t, "the constraint matrix");
  }
  const Model& model = *model_;
  const bool augmented = structure_->use_augmented;
  const int body_rows = augmented ? kTangentDim * model.num_bodies() : 0;
  const std::vector<int>& col_ptr = augmented ? structure_->augmented.col_ptr : structure_->col_ptr;
  const std::vector<int>& row_index =
      augmented ? structure_->augmented.row_index : structure_->row_index;
  std::vector<std::string> elements;
  auto add = [&](const std::string& e) {
    if (std::find(elements.begin(), elements.end(), e) == elements.end()) elements.push_back(e);
  };
  if (n <= kMaxDenseDiagnosis) {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    // Ŝ formed again in the pattern's order: the block tree keeps it only in its blocks, which
    // the factorization has overwritten.
    std::vector<double> schur_values;
    const double* values = cholmod_.values();
    if (!augmented) {
      schur_values.resize(static_cast<size_t>(SchurNonzeros()));
      FillSchur(MakeSchurPlacement(nullptr), schur_values.data(), SchurNonzeros());
      values = schur_values.data();
    }
    for (int c = 0; c < n; ++c) {
      for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
        const int r = row_index[static_cast<size_t>(k)];
        K(r, c) = K(c, r) = values[k];
      }
    }
    if (augmented) {
      // the exact matrix, without δ (the redundant rows keep their compliance)
      for (int r = body_rows; r < n; ++r) {
        K(r, r) = -redundant_row_(r - body_rows);
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
    if (eig.info() == Eigen::Success) {
      Eigen::Index smallest = 0;
      eig.eigenvalues().cwiseAbs().minCoeff(&smallest);
      const Eigen::VectorXd v = eig.eigenvectors().col(smallest);
      const double largest = v.cwiseAbs().maxCoeff();
      for (int r = 0; r < n; ++r) {
        if (std::abs(v(r)) > 0.05 * largest) add(ElementOfRow(r));
      }
    }
  }
  if (status.failed_row >= 0) add(ElementOfRow(status.failed_row));
  ORTHODYN_DEMAND(!elements.empty());  // a singular verdict always comes with its row
  std::string list;
  for (const std::string& e : elements) list += (list.empty() ? "" : ", ") + e;
  const bool body_at_fault = elements.size() == 1 && elements.front().rfind("body", 0) == 0;
  const std::string why =
      body_at_fault
          ? "the body has no inertia about an axis its joints leave free (zero principal moment)"
          : "these constraint rows are redundant (linearly dependent), or the mechanism is "
            "singular in this configuration";
  throw NumericalError(
      fmt::format("t = {:.6g}: factorization of the constraint matrix failed ({}): {}: {}", t,
                  status.message, list, why),
      t, list);
}

}  // namespace orthodyn
