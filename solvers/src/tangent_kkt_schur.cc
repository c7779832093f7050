// The Schur path of TangentKktSolver: every body's tangent inertia is definite, so the joint rows
// are solved through S = A M₆⁻¹ Aᵀ, factored by Cholesky.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "orthodyn/core/model.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "small_blocks.h"

namespace orthodyn {

// Fills Ŝ = D S D with D = diag(S)^{-1/2}, the equilibrated S: the rows of S carry the units of
// their joint rows (metres, or none) and the inverse masses of the bodies, and only Ŝ (unit
// diagonal) gives a pivot size that means the same in every unit system. A row whose diagonal is
// not positive has no weight at all (its Jacobian row vanishes) and fails here.
double* TangentKktSolver::SchurValues() {
  return use_simplicial_ ? simplicial_.values() : cholmod_.values();
}
const double* TangentKktSolver::SchurValues() const {
  return use_simplicial_ ? simplicial_.values() : cholmod_.values();
}

FactorStatus TangentKktSolver::FillSchur() {
  double* values = SchurValues();
  std::fill_n(values, structure_->row_index.size(), 0.0);
  for (const KktStructure::Coupling& c : structure_->couplings) {
    const Eigen::MatrixXd& A_r = A_[static_cast<size_t>(c.row_joint)];
    const Eigen::MatrixXd& Y_c = Y_[static_cast<size_t>(c.col_joint)];
    const auto m_r = A_r.rows();
    const auto m_c = Y_c.cols();
    // S_rc += A_r,b Y_c,b straight into the factor's values: blocks of a few rows by 6 are far
    // below where any blocked product pays, and the scatter needs no temporary.
    const double* a = A_r.data() + m_r * kTangentDim * c.row_slot;  // column-major, m_r × 6
    const Eigen::Index y_stride = Y_c.rows();
    const double* y = Y_c.data() + kTangentDim * c.col_slot;  // column-major, 6 × m_c
    for (Eigen::Index ci = 0; ci < m_c; ++ci) {
      const double* y_col = y + y_stride * ci;
      double* out = values + c.col_start[static_cast<size_t>(ci)];
      for (Eigen::Index ri = c.diagonal() ? ci : 0; ri < m_r; ++ri) {
        double sum = 0.0;
        for (int k = 0; k < kTangentDim; ++k) sum += a[ri + m_r * k] * y_col[k];
        out[ri] += sum;
      }
    }
  }
  FactorStatus status;
  const int n = structure_->num_rows;
  const std::vector<int>& col_ptr = structure_->col_ptr;
  double largest = 0.0;
  for (int c = 0; c < n; ++c) largest = std::max(largest, values[col_ptr[static_cast<size_t>(c)]]);
  for (int c = 0; c < n; ++c) {
    const double diagonal = values[col_ptr[static_cast<size_t>(c)]];
    // A diagonal below round-off of the largest is a Jacobian row of round-off size.
    if (!(diagonal > 1e-30 * largest) || !std::isfinite(diagonal)) {
      status.ok = false;
      status.singular = true;
      status.failed_row = c;
      status.message =
          fmt::format("row {} has diagonal {:.3g}: its Jacobian row vanishes", c, diagonal);
      return status;
    }
    scale_(c) = 1.0 / std::sqrt(diagonal);
  }
  const std::vector<int>& row_index = structure_->row_index;
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
      values[k] *= scale_(row_index[static_cast<size_t>(k)]) * scale_(c);
    }
  }
  return status;
}

// ν = M₆⁻¹ (ρ + Aᵀ μ) with S μ = σ − A M₆⁻¹ ρ, i.e. μ = D Ŝ⁻¹ D (σ − A M₆⁻¹ ρ). On entry nu_
// holds ρ; on exit ν.
void TangentKktSolver::SolveSchur(Eigen::VectorXd* mu) {
  const Model& model = *model_;
  for (int b = 0; b < model.num_bodies(); ++b) {
    M6_llt_[static_cast<size_t>(b)].solveInPlace(nu_[static_cast<size_t>(b)]);
  }
  if (structure_->num_rows == 0) return;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const int off = model.joint_row_offset(JointIndex(j));
    auto rhs = mu_rhs_.segment(off, joint.num_rows());
    rhs = sigma_.segment(off, joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      internal::SubtractColumnBlockTimes<kTangentDim>(A_[static_cast<size_t>(j)], kTangentDim * k,
                                                      nu_[static_cast<size_t>(b.value())].data(),
                                                      rhs.data());
    }
  }
  mu_rhs_.array() *= scale_.array();
  CheckSolve(use_simplicial_ ? simplicial_.Solve(mu_rhs_.data(), mu->data())
                             : cholmod_.Solve(mu_rhs_.data(), mu->data()));
  mu->array() *= scale_.array();
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const auto mu_j = mu->segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      internal::AddRowBlockTimes<kTangentDim>(Y_[static_cast<size_t>(j)], kTangentDim * k,
                                              mu_j.data(),
                                              nu_[static_cast<size_t>(b.value())].data());
    }
  }
}

}  // namespace orthodyn
