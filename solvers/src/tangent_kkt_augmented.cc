// The augmented path of TangentKktSolver: some body has a zero principal moment, so M₆ is
// singular and S = A M₆⁻¹ Aᵀ does not exist. The reduced system K₀ = [M₆, Aᵀ; A, 0] is
// equilibrated, augmented and regularized into a quasi-definite matrix for CHOLMOD's LDLᵀ, and the
// solution refined against the exact K₀ (DESIGN §3, augmented mass).
#include <algorithm>
#include <cmath>

#include "orthodyn/core/model.h"
#include "orthodyn/solvers/tangent_kkt_solver.h"

namespace orthodyn {
namespace {

// Ruiz sweeps until every row's largest entry is within this factor of 1 (or the cap is hit).
constexpr double kRuizTolerance = 0.25;
constexpr int kMaxRuizSweeps = 20;
// Refinement stops earlier when the residual stops falling; the cap only bounds the work.
constexpr int kMaxRefinementSteps = 10;

double MaxAbs(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

}  // namespace

// Symmetric Ruiz scaling of K₀: e_i ← e_i / √(max_j |e_i K₀_ij e_j|) until every row of E K₀ E
// has largest entry about 1. K₀ mixes rows in metres with dimensionless ones and inertias in kg
// with kg m²; its fixed point does not depend on those units, so the pivot test and the choice of
// w and δ below mean the same for a mechanism in millimetres and grams as in metres and kilograms.
// Warm-started from the last factorization's scaling, one sweep usually suffices.
void TangentKktSolver::EquilibrateAugmented() {
  const Model& model = *model_;
  const int body_rows = kTangentDim * model.num_bodies();
  Eigen::VectorXd& row_max = z_residual_;  // free until the next Solve
  for (int sweep = 0; sweep < kMaxRuizSweeps; ++sweep) {
    row_max.setZero();
    for (int b = 0; b < model.num_bodies(); ++b) {
      const Mat6& M6 = M6_[static_cast<size_t>(b)];
      for (int c = 0; c < kTangentDim; ++c) {
        for (int r = 0; r < kTangentDim; ++r) {
          const int i = kTangentDim * b + r, k = kTangentDim * b + c;
          row_max(i) = std::max(row_max(i), std::abs(M6(r, c)) * scale_(i) * scale_(k));
        }
      }
    }
    for (int j = 0; j < structure_->num_groups; ++j) {
      const Joint& joint = model.row_group(j);
      const int off = body_rows + model.row_group_offset(j);
      const auto A = A_[static_cast<size_t>(j)];
      for (int k = 0; k < joint.num_bodies(); ++k) {
        const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
        if (b == kWorld) continue;
        for (int c = 0; c < kTangentDim; ++c) {
          const int col = kTangentDim * b.value() + c;
          for (Eigen::Index r = 0; r < A.rows(); ++r) {
            const int row = off + static_cast<int>(r);
            const double v = std::abs(A(r, kTangentDim * k + c)) * scale_(row) * scale_(col);
            row_max(row) = std::max(row_max(row), v);
            row_max(col) = std::max(row_max(col), v);
          }
        }
      }
    }
    bool converged = true;
    for (Eigen::Index i = 0; i < row_max.size(); ++i) {
      // An empty row (no inertia, no joint) keeps its scale: the pivot test reports it.
      if (!(row_max(i) > 0.0) || !std::isfinite(row_max(i))) continue;
      const double factor = 1.0 / std::sqrt(row_max(i));
      converged = converged && std::abs(factor - 1.0) <= kRuizTolerance;
      scale_(i) *= factor;
    }
    if (converged) break;
  }
  for (int b = 0; b < model.num_bodies(); ++b) {
    const auto e = scale_.segment<kTangentDim>(kTangentDim * b);
    M6_hat_[static_cast<size_t>(b)] = e.asDiagonal() * M6_[static_cast<size_t>(b)] * e.asDiagonal();
  }
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const auto f = scale_.segment(body_rows + model.row_group_offset(j), joint.num_rows());
    auto A_hat = A_hat_[static_cast<size_t>(j)];
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      auto block = A_hat.middleCols<kTangentDim>(kTangentDim * k);
      if (b == kWorld) {
        block.setZero();
        continue;
      }
      block.noalias() = f.asDiagonal() *
                        A_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k) *
                        scale_.segment<kTangentDim>(kTangentDim * b.value()).asDiagonal();
    }
  }
}

// K = [M̂₆ + ÂᵀÂ, Âᵀ; Â, −δI] on the equilibrated blocks. Any w > 0 in M̂₆ + w ÂᵀÂ makes the (1,1)
// block definite when M̂₆ is semi-definite and definite on the admissible motions; after
// equilibration both terms have entries of order 1, so w = 1.
void TangentKktSolver::FillAugmented() {
  const Model& model = *model_;
  const auto& p = structure_->augmented;
  double* values = cholmod_.values();
  std::fill_n(values, p.row_index.size(), 0.0);
  auto add_body_block = [&](int row_body, int col_body, const Mat6& block) {
    const auto& slots = p.body_blocks[static_cast<size_t>(p.FindBodyBlock(row_body, col_body))];
    for (int c = 0; c < kTangentDim; ++c) {
      for (int r = (row_body == col_body) ? c : 0; r < kTangentDim; ++r) {
        values[slots.col_start[static_cast<size_t>(c)] + r] += block(r, c);
      }
    }
  };
  for (int b = 0; b < model.num_bodies(); ++b) {
    add_body_block(b, b, M6_hat_[static_cast<size_t>(b)]);
  }
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const auto A = A_hat_[static_cast<size_t>(j)];
    for (int k1 = 0; k1 < joint.num_bodies(); ++k1) {
      const BodyIndex b1 = joint.bodies()[static_cast<size_t>(k1)];
      if (b1 == kWorld) continue;
      const auto A1 = A.middleCols<kTangentDim>(kTangentDim * k1);
      for (int k2 = 0; k2 < joint.num_bodies(); ++k2) {
        const BodyIndex b2 = joint.bodies()[static_cast<size_t>(k2)];
        if (b2 == kWorld || b1.value() < b2.value()) continue;
        const Mat6 block = A1.transpose() * A.middleCols<kTangentDim>(kTangentDim * k2);
        add_body_block(b1.value(), b2.value(), block);
      }
      const auto& starts = p.a_col_start[static_cast<size_t>(j)][static_cast<size_t>(k1)];
      for (int c = 0; c < kTangentDim; ++c) {
        for (Eigen::Index r = 0; r < A1.rows(); ++r) {
          values[starts[static_cast<size_t>(c)] + r] += A1(r, c);
        }
      }
    }
  }
  // ‖K₀‖∞ of the exact (δ = 0) matrix, for the relative residual of the refined solves.
  Eigen::VectorXd& row_sum = z_residual_;
  row_sum.setZero();
  for (int c = 0; c < p.size; ++c) {
    for (int k = p.col_ptr[static_cast<size_t>(c)]; k < p.col_ptr[static_cast<size_t>(c) + 1];
         ++k) {
      const int r = p.row_index[static_cast<size_t>(k)];
      row_sum(r) += std::abs(values[k]);
      if (r != c) row_sum(c) += std::abs(values[k]);
    }
  }
  norm_K0_ = MaxAbs(row_sum);
  for (const int slot : p.diagonal_slot) values[slot] = -regularization_;
  // A redundant row's compliance is part of the exact matrix K₀ too (MultiplyAugmented).
  for (const RedundantRows::Entry& e : treated_.rows) {
    values[p.diagonal_slot[static_cast<size_t>(e.row)]] = -redundant_row_(e.row);
  }
}

// y = K₀ z for the equilibrated augmented matrix with the exact (2,2) block, 0 but for the
// redundant rows' compliance: the matrix that iterative refinement converges to.
void TangentKktSolver::MultiplyAugmented(const Eigen::VectorXd& z, Eigen::VectorXd* y) {
  const Model& model = *model_;
  const int body_rows = kTangentDim * model.num_bodies();
  for (int b = 0; b < model.num_bodies(); ++b) {
    y->segment<kTangentDim>(kTangentDim * b).noalias() =
        M6_hat_[static_cast<size_t>(b)] * z.segment<kTangentDim>(kTangentDim * b);
  }
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const int off = body_rows + model.row_group_offset(j);
    const auto A = A_hat_[static_cast<size_t>(j)];
    auto Az = mu_rhs_.head(joint.num_rows());
    Az.setZero();
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      Az.noalias() += A.middleCols<kTangentDim>(kTangentDim * k) *
                      z.segment<kTangentDim>(kTangentDim * b.value());
    }
    y->segment(off, joint.num_rows()) = Az;
    if (!treated_.empty()) {
      y->segment(off, joint.num_rows()) -=
          redundant_row_.segment(model.row_group_offset(j), joint.num_rows())
              .cwiseProduct(z.segment(off, joint.num_rows()));
    }
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      const auto A_k = A.middleCols<kTangentDim>(kTangentDim * k);
      y->segment<kTangentDim>(kTangentDim * b.value()).noalias() +=
          A_k.transpose() * (Az + z.segment(off, joint.num_rows()));
    }
  }
}

// With ν = E ν̂, μ = F μ̂ the plain system becomes [M̂₆, Âᵀ; Â, 0] (ν̂, −μ̂) = (E ρ, F σ); adding Âᵀ
// times its second row to the first gives [M̂₆ + ÂᵀÂ, Âᵀ; Â, 0] (ν̂, −μ̂) = (E ρ + Âᵀ F σ, F σ), the
// same solution. Factored with −δ in place of the 0 block, then refined against the exact matrix
// until the residual stops falling: δ perturbs the solution by O(δ), and each step multiplies the
// error by about δ (the probe in STYLE.md: 1e-6 → 1e-12 → 5e-16), so two or three steps reach
// round-off, and more would only stir it.
void TangentKktSolver::SolveAugmented(Eigen::VectorXd* mu) {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  const int body_rows = kTangentDim * nb;
  for (int b = 0; b < nb; ++b) {
    z_rhs_.segment<kTangentDim>(kTangentDim * b) =
        scale_.segment<kTangentDim>(kTangentDim * b).cwiseProduct(nu_[static_cast<size_t>(b)]);
  }
  z_rhs_.tail(structure_->num_rows) = scale_.tail(structure_->num_rows).cwiseProduct(sigma_);
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const auto sigma_hat = z_rhs_.segment(body_rows + model.row_group_offset(j), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      z_rhs_.segment<kTangentDim>(kTangentDim * b.value()).noalias() +=
          A_hat_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k).transpose() *
          sigma_hat;
    }
  }
  CheckSolve(cholmod_.Solve(z_rhs_.data(), z_.data()));
  MultiplyAugmented(z_, &z_residual_);
  z_residual_ = z_rhs_ - z_residual_;
  double residual = MaxAbs(z_residual_);
  int steps = 0;
  while (steps < kMaxRefinementSteps && residual > 0.0) {
    CheckSolve(cholmod_.Solve(z_residual_.data(), z_correction_.data()));
    z_ += z_correction_;
    MultiplyAugmented(z_, &z_residual_);
    z_residual_ = z_rhs_ - z_residual_;
    const double next = MaxAbs(z_residual_);
    ++steps;
    if (!(next < residual)) {  // round-off reached: keep the better iterate
      z_ -= z_correction_;
      break;
    }
    const double fell_by = next / residual;
    residual = next;
    if (fell_by > 0.5) break;  // no longer falling by a useful factor
  }
  last_refinement_steps_ = steps;
  const double size = norm_K0_ * MaxAbs(z_) + MaxAbs(z_rhs_);
  last_relative_residual_ = size > 0.0 ? residual / size : 0.0;
  for (int b = 0; b < nb; ++b) {
    nu_[static_cast<size_t>(b)] = scale_.segment<kTangentDim>(kTangentDim * b)
                                      .cwiseProduct(z_.segment<kTangentDim>(kTangentDim * b));
  }
  *mu =
      -scale_.tail(structure_->num_rows).cwiseProduct(z_.segment(body_rows, structure_->num_rows));
}

}  // namespace orthodyn
