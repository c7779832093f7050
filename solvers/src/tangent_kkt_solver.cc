#include "orthodyn/solvers/tangent_kkt_solver.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/joint_inputs.h"

namespace orthodyn {
namespace {

constexpr int kRefinementSteps = 3;

// (k, l) of the orthonormality rows, in the order of CalcOrthonormalityResiduals.
constexpr int kOrthK[kOrthonormalityRows] = {0, 0, 0, 1, 1, 2};
constexpr int kOrthL[kOrthonormalityRows] = {0, 1, 2, 1, 2, 2};

// A = G T for one body block: T ν = vec([Q j(ω) | R v]), so the ω columns are −Σ_k (G_{r_k} Q)
// j(e_k) and the v columns G_a R.
void TangentJacobian(const Eigen::Ref<const Eigen::MatrixXd>& G, const Mat3& Q, const Mat3& R,
                     Eigen::Ref<Eigen::MatrixXd> A) {
  A.leftCols<3>().setZero();
  for (int k = 0; k < 3; ++k) {
    A.leftCols<3>().noalias() -= (G.middleCols<3>(3 * k) * Q) * Skew(Vec3::Unit(k));
  }
  A.rightCols<3>().noalias() = G.middleCols<3>(9) * R;
}

// ⟨Z, T e_i⟩ for the six tangent directions: (vee(B − Bᵀ), Rᵀ z_a) with B = Qᵀ Z_R.
Vec6 ProjectOnTangent(const Mat34& Z, const Mat3& Q, const Mat3& R) {
  Vec6 out;
  const Mat3 B = Q.transpose() * Z.leftCols<3>();
  out.head<3>() = 2.0 * Vee(B);
  out.tail<3>() = R.transpose() * Z.col(3);
  return out;
}

// M₆ = Tᵀ (N ⊗ I₃) T for T ν = vec([Q j(ω) | R v]) at a configuration where R is orthonormal only
// to round-off: ½ νᵀ M₆ ν = ½ tr(Ẋ N Ẋᵀ) = ½ tr(j(ω) K0 j(ω)ᵀ QᵀQ) + m vᵀ j(ω) c + ½ m vᵀ RᵀR v
// (RᵀQ = I exactly). At RᵀR = I this is Body::tangent_inertia(); using that constant instead makes
// the energy of a free body drift by about 1e-15 per step, a bias of the mass of order |RᵀR − I|.
Mat6 TangentInertiaAt(const Body& body, const Mat3& Q, const Mat3& R) {
  Mat6 M6 = body.tangent_inertia();
  const Mat3 D = Q.transpose() * Q;
  const Mat3& K0 = body.K0();
  for (int i = 0; i < 3; ++i) {
    const Mat3 left = Skew(Vec3::Unit(i)) * K0;
    for (int k = i; k < 3; ++k) {
      const double value = (left * Skew(Vec3::Unit(k)).transpose() * D).trace();
      M6(i, k) = value;
      M6(k, i) = value;
    }
  }
  M6.bottomRightCorner<3, 3>() = body.mass() * (R.transpose() * R);
  return M6;
}

}  // namespace

TangentKktSolver::TangentKktSolver(const Model& model,
                                   std::shared_ptr<const KktStructure> structure)
    : model_(&model),
      structure_(std::move(structure)),
      cholmod_(structure_->use_augmented ? CholmodSolver::Factorization::kQuasiDefiniteLdlt
                                         : CholmodSolver::Factorization::kCholesky) {
  const int nb = model.num_bodies();
  R_.assign(static_cast<size_t>(nb), Mat3::Identity());
  Q_.assign(static_cast<size_t>(nb), Mat3::Identity());
  M6_.assign(static_cast<size_t>(nb), Mat6::Identity());
  for (int b = 0; b < nb; ++b) {
    M6_[static_cast<size_t>(b)] = model.body(BodyIndex(b)).tangent_inertia();
    M6_llt_.emplace_back(M6_[static_cast<size_t>(b)]);
  }
  normal_.assign(static_cast<size_t>(nb), Mat34::Zero());
  nu_.assign(static_cast<size_t>(nb), Vec6::Zero());
  residual_.assign(static_cast<size_t>(nb), Mat34::Zero());
  int max_rows = 0;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const int m = joint.num_rows();
    const int k = joint.num_bodies();
    max_rows = std::max(max_rows, m);
    G_.emplace_back(Eigen::MatrixXd::Zero(m, kBodyCoords * k));
    A_.emplace_back(Eigen::MatrixXd::Zero(m, kTangentDim * k));
    Y_.emplace_back(Eigen::MatrixXd::Zero(kTangentDim * k, m));
  }
  block_.setZero(max_rows, max_rows);
  sigma_.setZero(structure_->num_rows);
  mu_rhs_.setZero(structure_->num_rows);

  if (structure_->use_augmented) {
    const auto& p = structure_->augmented;
    z_.setZero(p.size);
    z_rhs_.setZero(p.size);
    z_residual_.setZero(p.size);
    z_correction_.setZero(p.size);
    // Any w > 0 makes M₆ + w AᵀA positive definite when M₆ is positive semi-definite and
    // definite on the admissible motions; w of the order of the inertias keeps it well scaled.
    double scale = 0.0;
    for (const Mat6& M6 : M6_) scale += M6.diagonal().sum() / kTangentDim;
    augmentation_ = scale / nb;
    // δ trades the pivot growth of an ordering that eliminates a joint row first (|A|²/δ) against
    // the perturbation removed by refinement (relative δ w per step).
    regularization_ = 1e-8 / augmentation_;
    cholmod_.Analyze(p.size, p.col_ptr, p.row_index);
  } else if (structure_->num_rows > 0) {
    cholmod_.Analyze(structure_->num_rows, structure_->col_ptr, structure_->row_index);
  }
  for (int b = 0; b < nb && !structure_->use_augmented; ++b) {
    ORTHODYN_DEMAND(model.body(BodyIndex(b)).has_definite_tangent_inertia());
  }
}

std::string TangentKktSolver::method() const {
  if (structure_->use_augmented) return "augmented quasi-definite LDLT (" + cholmod_.method() + ")";
  if (structure_->num_rows == 0) return "block-diagonal (no joint rows)";
  return "Schur complement Cholesky (" + cholmod_.method() + ")";
}

void TangentKktSolver::Factorize(const Eigen::VectorXd& x, const JointInputs& inputs, double t) {
  const Model& model = *model_;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Mat3 R = Eigen::Map<const Mat34>(x.data() + kBodyCoords * b).leftCols<3>();
    const Mat3 Q = R.inverse().transpose();
    const auto ib = static_cast<size_t>(b);
    R_[ib] = R;
    Q_[ib] = Q;
    M6_[ib] = TangentInertiaAt(model.body(BodyIndex(b)), Q, R);
    if (model.body(BodyIndex(b)).has_definite_tangent_inertia()) M6_llt_[ib].compute(M6_[ib]);
  }
  if (structure_->num_rows == 0 && !structure_->use_augmented) return;  // nothing couples bodies

  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    Eigen::MatrixXd& G = G_[static_cast<size_t>(j)];
    joint.CalcJacobian(inputs.input(j), G);
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      auto A = A_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k);
      auto Y = Y_[static_cast<size_t>(j)].middleRows<kTangentDim>(kTangentDim * k);
      if (b == kWorld) {
        A.setZero();
        Y.setZero();
        continue;
      }
      const auto ib = static_cast<size_t>(b.value());
      TangentJacobian(G.middleCols<kBodyCoords>(kBodyCoords * k), Q_[ib], R_[ib], A);
      if (!structure_->use_augmented) {
        Y = A.transpose();
        M6_llt_[ib].solveInPlace(Y);
      }
    }
  }
  if (structure_->use_augmented) {
    FillAugmented();
  } else {
    FillSchur();
  }

  FactorStatus status = cholmod_.Factorize();
  if (status.ok) CheckPivots(&status);
  if (!status.ok) ThrowSingular(status, t);
}

// CHOLMOD fails only on a pivot ≤ 0; a matrix that is singular in exact arithmetic (redundant
// joints, a free axis without inertia) usually gives a pivot of round-off size instead. Catch
// those.
void TangentKktSolver::CheckPivots(FactorStatus* status) {
  if (!structure_->use_augmented) {
    // (min/max diagonal of L)²: a pivot ratio of 1e-7 or less is singular at double precision.
    const double rcond = cholmod_.rcond();
    if (!(rcond > 1e-14)) {
      status->ok = false;
      status->message = fmt::format("numerically singular, rcond {:.1e}", rcond);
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
    if (d <= 1e-12 * std::abs(diagonal)) {
      status->ok = false;
      status->failed_row = i;
      status->message = fmt::format("pivot {:.1e}", z_correction_(i));
      return;
    }
  }
}

// Names what makes the matrix singular: the elements with weight in the eigenvector of the
// smallest eigenvalue (dense, only on this failure path, for matrices of moderate size).
void TangentKktSolver::ThrowSingular(const FactorStatus& status, double t) const {
  const Model& model = *model_;
  const bool augmented = structure_->use_augmented;
  const int body_rows = augmented ? kTangentDim * model.num_bodies() : 0;
  const int n = augmented ? structure_->augmented.size : structure_->num_rows;
  const std::vector<int>& col_ptr = augmented ? structure_->augmented.col_ptr : structure_->col_ptr;
  const std::vector<int>& row_index =
      augmented ? structure_->augmented.row_index : structure_->row_index;
  std::vector<std::string> elements;
  auto element_of = [&](int row) {
    if (row < body_rows)
      return fmt::format("body '{}'", model.body(BodyIndex(row / kTangentDim)).name());
    const int j = structure_->row_joint[static_cast<size_t>(row - body_rows)];
    return fmt::format("joint '{}'", model.joint(JointIndex(j)).name());
  };
  auto add = [&](const std::string& e) {
    if (std::find(elements.begin(), elements.end(), e) == elements.end()) elements.push_back(e);
  };
  if (n <= 3000) {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    const double* values = cholmod_.values();
    for (int c = 0; c < n; ++c) {
      for (int k = col_ptr[static_cast<size_t>(c)]; k < col_ptr[static_cast<size_t>(c) + 1]; ++k) {
        const int r = row_index[static_cast<size_t>(k)];
        K(r, c) = K(c, r) = values[k];
      }
    }
    if (augmented) {
      for (int r = body_rows; r < n; ++r) K(r, r) = 0.0;  // the exact matrix, without δ
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
    Eigen::Index smallest = 0;
    eig.eigenvalues().cwiseAbs().minCoeff(&smallest);
    const Eigen::VectorXd v = eig.eigenvectors().col(smallest);
    const double largest = v.cwiseAbs().maxCoeff();
    for (int r = 0; r < n; ++r) {
      if (std::abs(v(r)) > 0.05 * largest) add(element_of(r));
    }
  } else if (status.failed_row >= 0) {
    add(element_of(status.failed_row));
  }
  std::string list;
  for (const std::string& e : elements) list += (list.empty() ? "" : ", ") + e;
  const bool body_at_fault =
      !elements.empty() && elements.front().rfind("body", 0) == 0 && elements.size() == 1;
  const std::string why =
      body_at_fault
          ? "the body has no inertia about an axis its joints leave free (zero principal moment)"
          : "these constraint rows are redundant (linearly dependent), or the mechanism is "
            "singular in this configuration";
  throw NumericalError(
      fmt::format("t = {:.6g}: factorization of the constraint matrix failed ({}): "
                  "{}: {}",
                  t, status.message, list.empty() ? "unknown rows" : list, why),
      t, list);
}

void TangentKktSolver::FillSchur() {
  double* values = cholmod_.values();
  std::fill_n(values, structure_->row_index.size(), 0.0);
  for (const KktStructure::Coupling& c : structure_->couplings) {
    const auto& A_r = A_[static_cast<size_t>(c.row_joint)];
    const auto& Y_c = Y_[static_cast<size_t>(c.col_joint)];
    const auto m_r = A_r.rows();
    const auto m_c = Y_c.cols();
    auto block = block_.topLeftCorner(m_r, m_c);
    block.noalias() = A_r.middleCols<kTangentDim>(kTangentDim * c.row_slot) *
                      Y_c.middleRows<kTangentDim>(kTangentDim * c.col_slot);
    for (Eigen::Index ci = 0; ci < m_c; ++ci) {
      const int start = c.col_start[static_cast<size_t>(ci)];
      for (Eigen::Index ri = c.diagonal() ? ci : 0; ri < m_r; ++ri) {
        values[start + ri] += block(ri, ci);
      }
    }
  }
}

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
  for (int b = 0; b < model.num_bodies(); ++b) add_body_block(b, b, M6_[static_cast<size_t>(b)]);
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const Eigen::MatrixXd& A = A_[static_cast<size_t>(j)];
    for (int k1 = 0; k1 < joint.num_bodies(); ++k1) {
      const BodyIndex b1 = joint.bodies()[static_cast<size_t>(k1)];
      if (b1 == kWorld) continue;
      const auto A1 = A.middleCols<kTangentDim>(kTangentDim * k1);
      for (int k2 = 0; k2 < joint.num_bodies(); ++k2) {
        const BodyIndex b2 = joint.bodies()[static_cast<size_t>(k2)];
        if (b2 == kWorld || b1.value() < b2.value()) continue;
        const Mat6 block =
            augmentation_ * A1.transpose() * A.middleCols<kTangentDim>(kTangentDim * k2);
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
  for (const int slot : p.diagonal_slot) values[slot] = -regularization_;
}

// y = K₀ z for the augmented matrix with the exact (2,2) block 0: the matrix that iterative
// refinement converges to.
void TangentKktSolver::MultiplyAugmented(const Eigen::VectorXd& z, Eigen::VectorXd* y) {
  const Model& model = *model_;
  const int body_rows = kTangentDim * model.num_bodies();
  for (int b = 0; b < model.num_bodies(); ++b) {
    y->segment<kTangentDim>(kTangentDim * b).noalias() =
        M6_[static_cast<size_t>(b)] * z.segment<kTangentDim>(kTangentDim * b);
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const int off = body_rows + model.joint_row_offset(JointIndex(j));
    const Eigen::MatrixXd& A = A_[static_cast<size_t>(j)];
    auto Az = mu_rhs_.head(joint.num_rows());
    Az.setZero();
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      Az.noalias() += A.middleCols<kTangentDim>(kTangentDim * k) *
                      z.segment<kTangentDim>(kTangentDim * b.value());
    }
    y->segment(off, joint.num_rows()) = Az;
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      const auto A_k = A.middleCols<kTangentDim>(kTangentDim * k);
      y->segment<kTangentDim>(kTangentDim * b.value()).noalias() +=
          A_k.transpose() * (augmentation_ * Az + z.segment(off, joint.num_rows()));
    }
  }
}

void TangentKktSolver::Solve(const Eigen::VectorXd& r, const Eigen::VectorXd& s_orth,
                             const Eigen::VectorXd& s_joint, Eigen::VectorXd* u,
                             Eigen::VectorXd* mu) {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  // Per body: the orthonormality rows fix the normal part, G_orth [Q S | 0] = 2 S (entries k ≤ l);
  // ρ = Tᵀ (r − M · normal part) is what is left for the tangent equations.
  for (int b = 0; b < nb; ++b) {
    const Body& body = model.body(BodyIndex(b));
    const Mat3& R = R_[static_cast<size_t>(b)];
    const Mat3& Q = Q_[static_cast<size_t>(b)];
    Mat3 S;
    for (int row = 0; row < kOrthonormalityRows; ++row) {
      const double value = 0.5 * s_orth(kOrthonormalityRows * b + row);
      S(kOrthK[row], kOrthL[row]) = value;
      S(kOrthL[row], kOrthK[row]) = value;
    }
    Mat34& normal = normal_[static_cast<size_t>(b)];
    normal.leftCols<3>().noalias() = Q * S;
    normal.col(3).setZero();
    const Mat34 Z = Eigen::Map<const Mat34>(r.data() + kBodyCoords * b) - normal * body.N();
    nu_[static_cast<size_t>(b)] = ProjectOnTangent(Z, Q, R);
  }

  // Joint rows: A ν = σ = s − G · (normal part).
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const int off = model.joint_row_offset(JointIndex(j));
    auto sigma = sigma_.segment(off, joint.num_rows());
    sigma = s_joint.segment(off, joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      const Eigen::Map<const Vec12> normal(normal_[static_cast<size_t>(b.value())].data());
      sigma.noalias() -=
          G_[static_cast<size_t>(j)].middleCols<kBodyCoords>(kBodyCoords * k) * normal;
    }
  }

  if (structure_->use_augmented) {
    SolveAugmented(mu);
  } else {
    SolveSchur(mu);
  }

  for (int b = 0; b < nb; ++b) {
    const Mat3& R = R_[static_cast<size_t>(b)];
    const Vec6& nu = nu_[static_cast<size_t>(b)];
    Eigen::Map<Mat34> U(u->data() + kBodyCoords * b);
    U = normal_[static_cast<size_t>(b)];
    U.leftCols<3>().noalias() += Q_[static_cast<size_t>(b)] * Skew(nu.head<3>());
    U.col(3).noalias() += R * nu.tail<3>();
  }
}

// ν = M₆⁻¹ (ρ + Aᵀ μ) with S μ = σ − A M₆⁻¹ ρ. On entry nu_ holds ρ; on exit ν.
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
      rhs.noalias() -= A_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k) *
                       nu_[static_cast<size_t>(b.value())];
    }
  }
  cholmod_.Solve(mu_rhs_.data(), mu->data());
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const auto mu_j = mu->segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      nu_[static_cast<size_t>(b.value())].noalias() +=
          Y_[static_cast<size_t>(j)].middleRows<kTangentDim>(kTangentDim * k) * mu_j;
    }
  }
}

// [M₆ + w AᵀA, Aᵀ; A, 0] (ν, −μ) = (ρ + w Aᵀσ, σ): the same solution as the plain system, since
// A ν = σ. Factored with −δ in place of the 0 block, then refined against the exact matrix.
void TangentKktSolver::SolveAugmented(Eigen::VectorXd* mu) {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  const int body_rows = kTangentDim * nb;
  for (int b = 0; b < nb; ++b) {
    z_rhs_.segment<kTangentDim>(kTangentDim * b) = nu_[static_cast<size_t>(b)];
  }
  z_rhs_.tail(structure_->num_rows) = sigma_;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const auto sigma_j = sigma_.segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      z_rhs_.segment<kTangentDim>(kTangentDim * b.value()).noalias() +=
          augmentation_ *
          A_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k).transpose() * sigma_j;
    }
  }
  cholmod_.Solve(z_rhs_.data(), z_.data());
  // The regularization δ perturbs the solution by O(δ w); each refinement step against the exact
  // matrix multiplies the error by about that (the probe in STYLE.md: 1e-6 → 1e-12 → 5e-16).
  for (int step = 0; step < kRefinementSteps; ++step) {
    MultiplyAugmented(z_, &z_residual_);
    z_residual_ = z_rhs_ - z_residual_;
    cholmod_.Solve(z_residual_.data(), z_correction_.data());
    z_ += z_correction_;
  }
  for (int b = 0; b < nb; ++b) {
    nu_[static_cast<size_t>(b)] = z_.segment<kTangentDim>(kTangentDim * b);
  }
  *mu = -z_.segment(body_rows, structure_->num_rows);
}

void TangentKktSolver::RecoverLambda(const Eigen::VectorXd& u, const Eigen::VectorXd& r,
                                     const Eigen::VectorXd& mu, std::vector<Mat3>* Lambda) const {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  Lambda->resize(static_cast<size_t>(nb));
  std::vector<Mat34>& residual = residual_;
  for (int b = 0; b < nb; ++b) {
    residual[static_cast<size_t>(b)] =
        Eigen::Map<const Mat34>(u.data() + kBodyCoords * b) * model.body(BodyIndex(b)).N() -
        Eigen::Map<const Mat34>(r.data() + kBodyCoords * b);
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    const auto mu_j = mu.segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      const Vec12 force =
          G_[static_cast<size_t>(j)].middleCols<kBodyCoords>(kBodyCoords * k).transpose() * mu_j;
      residual[static_cast<size_t>(b.value())] -= Eigen::Map<const Mat34>(force.data());
    }
  }
  for (int b = 0; b < nb; ++b) {
    // The orthonormality forces are exactly vec([R̄ Λ | 0]), and R̄⁻¹ = Qᵀ.
    (*Lambda)[static_cast<size_t>(b)] =
        Q_[static_cast<size_t>(b)].transpose() * residual[static_cast<size_t>(b)].leftCols<3>();
  }
}

void TangentKktSolver::MultiplyJointJacobian(const Eigen::VectorXd& v,
                                             Eigen::Ref<Eigen::VectorXd> out) const {
  const Model& model = *model_;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joint(JointIndex(j));
    auto out_j = out.segment(model.joint_row_offset(JointIndex(j)), joint.num_rows());
    out_j.setZero();
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      out_j.noalias() += G_[static_cast<size_t>(j)].middleCols<kBodyCoords>(kBodyCoords * k) *
                         v.segment<kBodyCoords>(kBodyCoords * b.value());
    }
  }
}

}  // namespace orthodyn
