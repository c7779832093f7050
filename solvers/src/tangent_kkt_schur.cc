// The Schur path of TangentKktSolver: every body's tangent inertia is definite, so the joint rows
// are solved through S = A M₆⁻¹ Aᵀ, factored by Cholesky.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "orthodyn/core/error.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"
#include "small_blocks.h"

namespace orthodyn {
namespace {

// values[col_start[c] + row_step r] += (B_r B_cᵀ)(r, c) for one coupling block: B_r and B_c are
// the two joints' whitened m × 6 column blocks of the shared body (column-major, contiguous). A
// diagonal block (one joint with itself, so MR = MC) is formed and stored on its lower part only.
template <int MR, int MC>
void ScatterBlockProduct(const double* b_r, const double* b_c, bool diagonal, const int* col_start,
                         int row_step, double* values) {
  if constexpr (MR == MC) {
    if (diagonal) {  // B_r B_rᵀ: only its lower part, 15 of 25 entries for a revolute
      for (int ci = 0; ci < MC; ++ci) {
        double* out = values + col_start[ci];
        for (int ri = ci; ri < MR; ++ri) {
          double sum = 0.0;
          for (int k = 0; k < kTangentDim; ++k) sum += b_r[ri + MR * k] * b_c[ci + MC * k];
          out[row_step * ri] += sum;
        }
      }
      return;
    }
  }
  const Eigen::Map<const Eigen::Matrix<double, MR, kTangentDim>> B_r(b_r);
  const Eigen::Map<const Eigen::Matrix<double, MC, kTangentDim>> B_c(b_c);
  const Eigen::Matrix<double, MR, MC> product = B_r.lazyProduct(B_c.transpose());
  for (int ci = 0; ci < MC; ++ci) {
    double* out = values + col_start[ci];
    for (int ri = 0; ri < MR; ++ri) out[row_step * ri] += product(ri, ci);
  }
}

// The same for a joint of unusual size (plugins), without a temporary.
void ScatterBlockProductAnySize(const double* b_r, const double* b_c, bool diagonal,
                                const int* col_start, int row_step, double* values, int m_r,
                                int m_c) {
  for (int ci = 0; ci < m_c; ++ci) {
    double* out = values + col_start[ci];
    for (int ri = diagonal ? ci : 0; ri < m_r; ++ri) {
      double sum = 0.0;
      for (int k = 0; k < kTangentDim; ++k) sum += b_r[ri + m_r * k] * b_c[ci + m_c * k];
      out[row_step * ri] += sum;
    }
  }
}

}  // namespace

FactorStatus TangentKktSolver::FillSchur() {
  switch (schur_factorization_) {
    case SchurFactorization::kBlockTree:
      return FillSchur(schur_placement_, block_tree_.storage(), block_tree_.storage_size());
    case SchurFactorization::kSimplicial:
      return FillSchur(schur_placement_, simplicial_.values(), SchurNonzeros());
    default:
      return FillSchur(schur_placement_, cholmod_.values(), SchurNonzeros());
  }
}

TangentKktSolver::SchurPlacement TangentKktSolver::MakeSchurPlacement(
    const std::vector<int>* storage_index) const {
  SchurPlacement p;
  p.block_storage = storage_index != nullptr;
  auto place = [&](int value_index) {
    return storage_index != nullptr ? (*storage_index)[static_cast<size_t>(value_index)]
                                    : value_index;
  };
  p.row_step.reserve(structure_->couplings.size());
  p.col_start.reserve(structure_->col_starts.size());
  p.diagonal.reserve(static_cast<size_t>(structure_->num_rows));
  for (const KktStructure::Coupling& c : structure_->couplings) {
    const int m_r = groups_[static_cast<size_t>(c.row_joint)].rows;
    const int m_c = c.cols;
    const int* col_start = structure_->ColStart(c);
    // Rows one apart in the pattern's column are one apart in storage too, or a block column
    // apart (a block stored as its transpose).
    const int front = col_start[0];
    const int row_step = m_r > 1 ? place(front + 1) - place(front) : 1;
    p.row_step.push_back(row_step);
    for (int ci = 0; ci < m_c; ++ci) {
      // a diagonal block has entries from its diagonal down only
      const int first_row = c.diagonal() ? ci : 0;
      const int start = col_start[ci];
      const int base = place(start + first_row) - row_step * first_row;
      for (int ri = first_row; ri < m_r; ++ri)
        ORTHODYN_DEMAND(place(start + ri) == base + row_step * ri);
      p.col_start.push_back(base);
    }
  }
  for (int r = 0; r < structure_->num_rows; ++r) {
    p.diagonal.push_back(place(structure_->col_ptr[static_cast<size_t>(r)]));
  }
  return p;
}

// Fills Ŝ = D S D with D = diag(S)^{-1/2}, the equilibrated S: the rows of S carry the units of
// their joint rows (metres, or none) and the inverse masses of the bodies, and only Ŝ (unit
// diagonal) gives a pivot size that means the same in every unit system. A row whose diagonal is
// not positive has no weight at all (its Jacobian row vanishes) and fails here.
FactorStatus TangentKktSolver::FillSchur(const SchurPlacement& placement, double* values,
                                         int num_values) {
  std::fill_n(values, num_values, 0.0);
  const int* col_start = placement.col_start.data();
  for (size_t i = 0; i < structure_->couplings.size(); ++i) {
    const KktStructure::Coupling& c = structure_->couplings[i];
    const auto B_r = A_[static_cast<size_t>(c.row_joint)];
    const auto B_c = A_[static_cast<size_t>(c.col_joint)];
    const double* a = B_r.data() + B_r.rows() * kTangentDim * c.row_slot;  // m_r × 6
    const double* y = B_c.data() + B_c.rows() * kTangentDim * c.col_slot;  // m_c × 6
    const bool diagonal = c.diagonal();
    const int row_step = placement.row_step[i];
    const auto m_r = static_cast<int>(B_r.rows());
    const auto m_c = static_cast<int>(B_c.rows());
    // The common joint sizes get fixed-size products (vectorized, unrolled); others the loop.
    if (m_r == 5 && m_c == 5) {
      ScatterBlockProduct<5, 5>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 3 && m_c == 3) {
      ScatterBlockProduct<3, 3>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 5 && m_c == 3) {
      ScatterBlockProduct<5, 3>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 3 && m_c == 5) {
      ScatterBlockProduct<3, 5>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 6 && m_c == 6) {
      ScatterBlockProduct<6, 6>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 1 && m_c == 5) {  // a compliant joint-coordinate row and a revolute
      ScatterBlockProduct<1, 5>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 5 && m_c == 1) {
      ScatterBlockProduct<5, 1>(a, y, diagonal, col_start, row_step, values);
    } else if (m_r == 1 && m_c == 1) {
      ScatterBlockProduct<1, 1>(a, y, diagonal, col_start, row_step, values);
    } else {
      ScatterBlockProductAnySize(a, y, diagonal, col_start, row_step, values, m_r, m_c);
    }
    col_start += m_c;
  }
  FactorStatus status;
  const int n = structure_->num_rows;
  const int* diagonal_of = placement.diagonal.data();
  const int n_joint = structure_->num_joint_rows;
  for (int c = n_joint; c < n; ++c) {
    const int i = c - n_joint;
    double& diagonal = values[diagonal_of[c]];
    const double h = compliant_h_;
    if (h == 0.0) {  // D given directly (SetCompliance)
      diagonal += compliance_(i);
      continue;
    }
    const double z = h * compliant_d_(i) * diagonal;
    const double a = z / (1.0 + z);
    const double alpha = 0.5 * compliant_k_(i) + a * compliant_d_(i) / h;
    compliant_weight_(i) = a;
    // α = 0 only for a row with neither stiffness nor a damper that moves anything: no force.
    compliance_(i) = alpha > 0.0 ? 2.0 / (h * h * alpha) : 1.0 / std::numeric_limits<double>::min();
    diagonal += compliance_(i);
  }
  double largest = 0.0;
  for (int c = 0; c < n; ++c) largest = std::max(largest, values[diagonal_of[c]]);
  for (int c = 0; c < n; ++c) {
    const double diagonal = values[diagonal_of[c]];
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
  if (placement.block_storage) {
    block_tree_.ScaleSymmetric(scale_.data());
  } else {
    const std::vector<int>& col_ptr = structure_->col_ptr;
    const std::vector<int>& row_index = structure_->row_index;
    for (int c = 0; c < n; ++c) {
      for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
        values[k] *= scale_(row_index[static_cast<size_t>(k)]) * scale_(c);
      }
    }
  }
  // The redundant rows' compliance, on the unit diagonal of the equilibrated matrix.
  for (const RedundantRows::Entry& e : treated_.rows)
    values[diagonal_of[e.row]] += redundant_row_(e.row);
  return status;
}

// ν = M₆⁻¹ (ρ + Aᵀ μ) with S μ = σ − A M₆⁻¹ ρ, i.e. μ = D Ŝ⁻¹ D (σ − A M₆⁻¹ ρ), through the
// whitened blocks B = A Wᵀ (M₆⁻¹ = Wᵀ W): ν = Wᵀ (W ρ + Bᵀ μ) and S μ = σ − B (W ρ). On entry nu_
// holds ρ; on exit ν.
void TangentKktSolver::SolveSchurOnce(const Eigen::VectorXd& sigma, Eigen::VectorXd* mu) {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  for (int b = 0; b < nb; ++b) {
    const auto ib = static_cast<size_t>(b);
    nu_[ib] = whitening_[ib] * nu_[ib];  // aliasing: Eigen evaluates into a temporary
  }
  if (structure_->num_rows > 0) {  // without joint rows ν = Wᵀ W ρ = M₆⁻¹ ρ
    mu_rhs_ = sigma;
    for (int j = 0; j < structure_->num_groups; ++j) {
      const GroupLayout& group = groups_[static_cast<size_t>(j)];
      const double* B_j = A_[static_cast<size_t>(j)].data();
      internal::ForEachBodySlot(
          group.rows, slot_body_.data() + group.first_slot, group.num_slots,
          [&](auto fixed_rows, int k, int b) {
            internal::SubtractBlockTimes<decltype(fixed_rows)::value, kTangentDim>(
                B_j + static_cast<std::ptrdiff_t>(group.rows) * kTangentDim * k, group.rows,
                nu_[static_cast<size_t>(b)].data(), mu_rhs_.data() + group.offset);
          });
    }
    SolveWhitenedSchur(mu);
  }
  for (int b = 0; b < nb; ++b) {
    const auto ib = static_cast<size_t>(b);
    nu_[ib] = whitening_[ib].transpose() * nu_[ib];
  }
}

// μ = D Ŝ⁻¹ D mu_rhs_ and ξ += Bᵀ μ per body into nu_ (which holds W ρ on entry), for the
// right-hand side mu_rhs_ = σ − B W ρ that the caller formed.
void TangentKktSolver::SolveWhitenedSchur(Eigen::VectorXd* mu) {
  mu_rhs_.array() *= scale_.array();
  CheckSolve(
      WithSchurFactor([&](auto& factor) { return factor.Solve(mu_rhs_.data(), mu->data()); }));
  mu->array() *= scale_.array();
  for (int j = 0; j < structure_->num_groups; ++j) {
    const GroupLayout& group = groups_[static_cast<size_t>(j)];
    const double* B_j = A_[static_cast<size_t>(j)].data();
    internal::ForEachBodySlot(
        group.rows, slot_body_.data() + group.first_slot, group.num_slots,
        [&](auto fixed_rows, int k, int b) {
          internal::AddTransposedBlockTimes<decltype(fixed_rows)::value, kTangentDim>(
              B_j + static_cast<std::ptrdiff_t>(group.rows) * kTangentDim * k, group.rows,
              mu->data() + group.offset, nu_[static_cast<size_t>(b)].data());
        });
  }
}

// The residual of the unformed tangent system at (ν, μ) = (nu_, mu):
//   ρ − (M₆ ν − Aᵀ μ) per body into nu_residual_, and σ − (A ν + C μ) per row into
//   sigma_residual_, C the compliance each row has on the diagonal of S (compliant and redundant
//   rows).
void TangentKktSolver::SchurResidual(const Eigen::VectorXd& mu) {
  const Model& model = *model_;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const auto ib = static_cast<size_t>(b);
    nu_residual_[ib] = rho_[ib] - TangentInertia(b) * nu_[ib];
  }
  sigma_residual_ = sigma_;
  for (int j = 0; j < structure_->num_groups; ++j) {
    const GroupLayout& group = groups_[static_cast<size_t>(j)];
    const double* mu_j = mu.data() + group.offset;
    internal::ForEachBodySlot(
        group.rows, slot_body_.data() + group.first_slot, group.num_slots,
        [&](auto fixed_rows, int k, int b) {
          constexpr int kRows = decltype(fixed_rows)::value;
          // A itself, not the whitened block: the residual is the unformed system's
          double* block = tangent_block_.data();
          TangentJacobianOfSlot(j, k, block);
          internal::SubtractBlockTimes<kRows, kTangentDim>(block, group.rows,
                                                           nu_[static_cast<size_t>(b)].data(),
                                                           sigma_residual_.data() + group.offset);
          internal::AddTransposedBlockTimes<kRows, kTangentDim>(
              block, group.rows, mu_j, nu_residual_[static_cast<size_t>(b)].data());
        });
  }
  const int n_joint = structure_->num_joint_rows;
  for (int c = n_joint; c < structure_->num_rows; ++c) {
    sigma_residual_(c) -= compliance_(c - n_joint) * mu(c);
  }
  // added to Ŝ = D S D, so D⁻² of it on S
  for (const RedundantRows::Entry& e : treated_.rows) {
    sigma_residual_(e.row) -= redundant_row_(e.row) / (scale_(e.row) * scale_(e.row)) * mu(e.row);
  }
}

// Forming S squares the conditioning of the joint rows: Ŝ's entries carry round-off of order ε,
// so where its smallest pivot p is small the Schur solution keeps only about −log₁₀(ε / p) digits
// along the nearly dependent rows, where the unformed system [M₆, −Aᵀ; A, C] still determines
// them to about ε / √p. Refinement with that system's residual and Ŝ's factor recovers them, each
// step gaining about −log₁₀(ε / p) digits. Near a singular configuration of a model with loops the
// first correction measures how ill-conditioned the solve is along this right-hand side (A02's
// small pivots next to its compliant redundant rows never show in it), and above
// kPassageCorrection of the solution the passage solver takes the configuration
// (tangent_kkt_solver.h).
bool TangentKktSolver::SolveSchur(Eigen::VectorXd* mu) {
  if (!refine_schur_) {
    SolveSchurOnce(sigma_, mu);
    last_refinement_steps_ = 0;
    return true;
  }
  const Model& model = *model_;
  const int nb = model.num_bodies();
  // The first solve after a factorization is the probe: a correction's size only means the
  // solve's accuracy for a right-hand side of the problem's own scale, not for a Newton
  // iteration's round-off-sized one, which may excite the redundant rows' directions.
  const bool probe_passage = passage_ != nullptr && !probed_;
  probed_ = true;
  rho_ = nu_;
  SolveSchurOnce(sigma_, mu);
  double last_correction = std::numeric_limits<double>::infinity();
  int steps = 0;
  for (; steps < kMaxSchurRefinementSteps; ++steps) {
    SchurResidual(*mu);
    nu_solution_.swap(nu_);
    nu_ = nu_residual_;
    SolveSchurOnce(sigma_residual_, &mu_correction_);
    double correction = 0.0, size = 0.0;
    for (int b = 0; b < nb; ++b) {
      const auto ib = static_cast<size_t>(b);
      correction = std::max(correction, nu_[ib].cwiseAbs().maxCoeff());
      size = std::max(size, nu_solution_[ib].cwiseAbs().maxCoeff());
    }
    if (steps == 0 && probe_passage && correction > kPassageCorrection * size) {
      nu_.swap(nu_solution_);  // the unrefined solution, should the passage solver fail
      last_refinement_steps_ = 0;
      return false;
    }
    // a correction that does not shrink is round-off: the solution is as good as it gets
    if (correction > 0.5 * last_correction) {
      nu_.swap(nu_solution_);
      break;
    }
    for (int b = 0; b < nb; ++b) {
      const auto ib = static_cast<size_t>(b);
      nu_solution_[ib] += nu_[ib];
    }
    nu_.swap(nu_solution_);
    mu->head(structure_->num_rows) += mu_correction_;
    last_correction = correction;
    if (correction <= 4.0 * std::numeric_limits<double>::epsilon() * size) {
      ++steps;
      break;
    }
  }
  last_refinement_steps_ = steps;
  return true;
}

}  // namespace orthodyn
