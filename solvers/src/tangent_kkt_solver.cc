#include "orthodyn/solvers/tangent_kkt_solver.h"

// The common part of TangentKktSolver: per-body tangent splits, joint Jacobians, the normal and
// tangent parts of a solve. The Schur path, the augmented path and failure diagnosis are in
// tangent_kkt_schur.cc, tangent_kkt_augmented.cc and tangent_kkt_diagnosis.cc.
#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/solvers/joint_inputs.h"
#include "small_blocks.h"
#include "tangent_inertia_whitening.h"

namespace orthodyn {
namespace {

// (k, l) of the orthonormality rows, in the order of CalcOrthonormalityResiduals.
constexpr int kOrthK[kOrthonormalityRows] = {0, 0, 0, 1, 1, 2};
constexpr int kOrthL[kOrthonormalityRows] = {0, 1, 2, 1, 2, 2};

// A = G T for one body block: T ν = vec([Q j(ω) | R v]), so the ω columns are −Σ_k (G_{r_k} Q)
// j(e_k) and the v columns G_a R. With H_k = G_{r_k} Q, column i of Σ_k H_k j(e_k) has two terms
// (row k of j(e_k) is zero). G's block is m × 12 and A's m × 6, both contiguous; with m fixed
// (the built-in joints) the products unroll, where a dynamic-size one costs more in dispatch than
// in flops.
template <int M>
void TangentJacobianFixed(const double* g, int m, const Mat3& Q, const Mat3& R, double* a) {
  const int rows = M == Eigen::Dynamic ? m : M;
  using Block3 = Eigen::Matrix<double, M, 3>;
  const Eigen::Map<const Eigen::Matrix<double, M, kBodyCoords>> G(g, rows, kBodyCoords);
  Eigen::Map<Eigen::Matrix<double, M, kTangentDim>> A(a, rows, kTangentDim);
  const Block3 H0 = G.template middleCols<3>(0).lazyProduct(Q);
  const Block3 H1 = G.template middleCols<3>(3).lazyProduct(Q);
  const Block3 H2 = G.template middleCols<3>(6).lazyProduct(Q);
  A.col(0) = H1.col(2) - H2.col(1);
  A.col(1) = H2.col(0) - H0.col(2);
  A.col(2) = H0.col(1) - H1.col(0);
  A.template rightCols<3>() = G.template rightCols<3>().lazyProduct(R);
}

void TangentJacobian(const double* g, int m, const Mat3& Q, const Mat3& R, double* a) {
  internal::WithRowCount(m, [&](auto fixed_rows) {
    TangentJacobianFixed<decltype(fixed_rows)::value>(g, m, Q, R, a);
  });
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
  // Read from N alone (m, m c, K0; body.h keeps it at the object's start): at 10⁵ bodies each
  // further line of the body read is a cache miss.
  const Mat4& N = body.N();
  const auto K0 = N.topLeftCorner<3, 3>();
  const double m = N(3, 3);
  const Mat3 m_j_c = Skew(N.topRightCorner<3, 1>());
  Mat6 M6;
  const Mat3 D = Q.transpose() * Q;
  // tr(j(e_i) K0 j(e_k)ᵀ D) = Σ ε_iab ε_kdc D_ad K0_bc: with (i1, i2) and (k1, k2) the cyclic
  // successors of i and k, four products per entry (at D = I, δ_ik tr K0 − K0_ik).
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int k = i; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double value = D(i1, k1) * K0(i2, k2) - D(i1, k2) * K0(i2, k1) -
                           D(i2, k1) * K0(i1, k2) + D(i2, k2) * K0(i1, k1);
      M6(i, k) = value;
      M6(k, i) = value;
    }
  }
  M6.topRightCorner<3, 3>() = m_j_c;
  M6.bottomLeftCorner<3, 3>() = -m_j_c;
  M6.bottomRightCorner<3, 3>() = m * (R.transpose() * R);
  if (body.turns_freely()) M6.topLeftCorner<3, 3>() = body.tangent_inertia().topLeftCorner<3, 3>();
  return M6;
}

// out = (block product of each group's Jacobian blocks with its bodies' entries of v), group by
// group, as Σ term(G_rc, v_c): G v, or |G| |v| for round-off bounds. Column by column over the
// contiguous blocks: a joint has a handful of rows. Groups [first_group, end_group); out is
// indexed from the first group's first row.
template <typename Layout, typename Term>
void MultiplyJointBlocks(const std::vector<Layout>& groups, const std::vector<int>& slot_body,
                         int first_group, int end_group, const JointBlocks& G,
                         const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> out, Term term) {
  const int first_row =
      first_group < end_group ? groups[static_cast<size_t>(first_group)].offset : 0;
  for (int j = first_group; j < end_group; ++j) {
    const Layout& group = groups[static_cast<size_t>(j)];
    double* out_j = out.data() + (group.offset - first_row);
    const double* G_j = G[static_cast<size_t>(j)].data();
    std::fill_n(out_j, group.rows, 0.0);
    internal::ForEachBodySlot(
        group.rows, slot_body.data() + group.first_slot, group.num_slots,
        [&](auto fixed_rows, int k, int b) {
          constexpr int kRows = decltype(fixed_rows)::value;
          const int m = kRows == Eigen::Dynamic ? group.rows : kRows;
          const double* block = G_j + static_cast<std::ptrdiff_t>(m) * kBodyCoords * k;
          const double* v_b = v.data() + kBodyCoords * b;
          if constexpr (kRows == Eigen::Dynamic) {
            for (int c = 0; c < kBodyCoords; ++c) {
              const double* column = block + static_cast<std::ptrdiff_t>(m) * c;
              for (int r = 0; r < m; ++r) out_j[r] += term(column[r], v_b[c]);
            }
          } else {
            // Even and odd columns summed apart: a row of one or a few entries is otherwise one
            // chain of twelve dependent adds.
            double even[kRows], odd[kRows];
            for (int r = 0; r < kRows; ++r) {
              even[r] = out_j[r];
              odd[r] = 0.0;
            }
            for (int c = 0; c < kBodyCoords; c += 2) {
              const double* column = block + kRows * c;
              for (int r = 0; r < kRows; ++r) {
                even[r] += term(column[r], v_b[c]);
                odd[r] += term(column[kRows + r], v_b[c + 1]);
              }
            }
            for (int r = 0; r < kRows; ++r) out_j[r] = even[r] + odd[r];
          }
        });
  }
}

// The terms of |G| |x|, the size of what makes up each row of Φ (its round-off bound).
constexpr auto kAbsTerm = [](double g, double x) { return std::abs(g) * std::abs(x); };

}  // namespace

TangentKktSolver::TangentKktSolver(const Model& model,
                                   std::shared_ptr<const KktStructure> structure,
                                   SchurFactorization factorization)
    : model_(&model),
      structure_(std::move(structure)),
      cholmod_(structure_->use_augmented ? CholmodSolver::Factorization::kQuasiDefiniteLdlt
                                         : CholmodSolver::Factorization::kCholesky) {
  const int nb = model.num_bodies();
  R_.assign(static_cast<size_t>(nb), Mat3::Identity());
  Q_.assign(static_cast<size_t>(nb), Mat3::Identity());
  // Only the augmented path keeps M₆ itself: the Schur path needs its whitening W, and M₆ again
  // only to refine (TangentInertia), which at 10⁵ bodies saves a 288-byte store per body per
  // factorization.
  if (structure_->use_augmented) {
    M6_.reserve(static_cast<size_t>(nb));
    for (int b = 0; b < nb; ++b) M6_.push_back(model.body(BodyIndex(b)).tangent_inertia());
  } else {
    whitening_.assign(static_cast<size_t>(nb), Mat6::Identity());
  }
  normal_.assign(static_cast<size_t>(nb), Mat34::Zero());
  nu_.assign(static_cast<size_t>(nb), Vec6::Zero());
  size_t entries = 0, slots = 0;  // of G (m × 12 k per joint; A is half of it)
  int largest_group = 0;
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    entries += static_cast<size_t>(joint.num_rows()) * kBodyCoords * joint.bodies().size();
    slots += joint.bodies().size();
    largest_group = std::max(largest_group, joint.num_rows());
  }
  const auto num_groups = static_cast<size_t>(structure_->num_groups);
  groups_.reserve(num_groups);
  slot_body_.reserve(slots);
  G_.Reserve(num_groups, entries);
  A_.Reserve(num_groups, entries / 2);
  tangent_block_.assign(static_cast<size_t>(largest_group) * kTangentDim, 0.0);
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const int m = joint.num_rows();
    const int k = joint.num_bodies();
    groups_.push_back({model.row_group_offset(j), m, static_cast<int>(slot_body_.size()), k});
    for (const BodyIndex b : joint.bodies()) slot_body_.push_back(b == kWorld ? -1 : b.value());
    G_.Add(m, kBodyCoords * k);
    A_.Add(m, kTangentDim * k);
  }
  sigma_.setZero(structure_->num_rows);
  mu_rhs_.setZero(structure_->num_rows);
  redundant_row_.setZero(structure_->num_rows);
  may_have_redundant_rows_ = MayHaveRedundantRows();
  for (Eigen::VectorXd* v : {&compliant_k_, &compliant_d_, &compliant_weight_, &compliance_}) {
    v->setZero(structure_->num_rows - structure_->num_joint_rows);
  }

  if (structure_->use_augmented) {
    const auto& p = structure_->augmented;
    z_.setZero(p.size);
    z_rhs_.setZero(p.size);
    z_residual_.setZero(p.size);
    z_correction_.setZero(p.size);
    scale_.setOnes(p.size);
    A_hat_ = A_;
    M6_hat_ = M6_;
    // On the equilibrated matrix (entries ≤ 1, unit rows) the augmentation is w = 1; δ trades the
    // pivot growth of an ordering that eliminates a joint row first (1/δ) against the
    // perturbation that refinement removes (a factor of about δ per step).
    regularization_ = 1e-8;
    cholmod_.Analyze(p.size, p.col_ptr, p.row_index);
  } else if (structure_->num_rows > 0) {
    scale_.setOnes(structure_->num_rows);
    std::vector<int> storage_index;  // the block tree's, for the placement alone
    if ((factorization == SchurFactorization::kAuto ||
         factorization == SchurFactorization::kBlockTree) &&
        block_tree_.Analyze(structure_->num_rows, structure_->col_ptr, structure_->row_index,
                            structure_->row_joint, GroupsByBodies(), &storage_index)) {
      schur_factorization_ = SchurFactorization::kBlockTree;
    } else {
      const CholmodSolver::Ordering ordering =
          CholmodSolver::Order(structure_->num_rows, structure_->col_ptr, structure_->row_index);
      // CHOLMOD's analysis goes supernodal only when its flops per factor entry say dense kernels
      // pay; when it does not, ours does the same elimination with less bookkeeping. Only the
      // factorization in use keeps its symbolic factor and matrix.
      const bool simplicial =
          factorization == SchurFactorization::kSimplicial ||
          factorization == SchurFactorization::kBlockTree ||
          (factorization == SchurFactorization::kAuto &&
           (!ordering.supernodal || structure_->num_rows <= kSimplicialMaxRows));
      if (simplicial) {
        schur_factorization_ = SchurFactorization::kSimplicial;
        simplicial_.Analyze(structure_->num_rows, structure_->col_ptr, structure_->row_index,
                            ordering.permutation);
      } else {
        cholmod_.Analyze(structure_->num_rows, structure_->col_ptr, structure_->row_index,
                         ordering);
      }
    }
    schur_placement_ = MakeSchurPlacement(
        schur_factorization_ == SchurFactorization::kBlockTree ? &storage_index : nullptr);
    rho_.assign(static_cast<size_t>(nb), Vec6::Zero());
    nu_solution_ = rho_;
    nu_residual_ = rho_;
    sigma_residual_.setZero(structure_->num_rows);
    mu_correction_.setZero(structure_->num_rows);
    // Equilibration reads S's diagonal at the first entry of each column (rows sorted, lower).
    for (int c = 0; c < structure_->num_rows; ++c) {
      ORTHODYN_DEMAND(
          structure_->row_index[static_cast<size_t>(structure_->col_ptr[static_cast<size_t>(c)])] ==
          c);
    }
  }
  for (int b = 0; b < nb && !structure_->use_augmented; ++b) {
    ORTHODYN_DEMAND(model.body(BodyIndex(b)).has_definite_tangent_inertia());
  }
  // only loops (and couplings) can lose rank at an instant: a forest of two-body joints cannot
  if (!structure_->use_augmented && structure_->num_rows > 0 &&
      structure_->num_rows == structure_->num_joint_rows && may_have_redundant_rows_) {
    passage_ = std::make_unique<TangentKktSolver>(
        model, MakeKktStructure(model, ReducedSolve::kAugmented));
  }
}

namespace {
// Ŝ's condition is about 1 / (smallest pivot): below this the Schur solve keeps fewer than 8
// digits, where the augmented solve, refined against the unregularized matrix, keeps them.
constexpr double kIllConditionedSchurPivot = 1e-12;
}  // namespace

void TangentKktSolver::DetectAndTreatRedundantRows() {
  redundant_ = DetectRedundantRows(kRedundantRowTolerance);
  redundancy_checked_ = true;
  ++redundancy_detections_;
  TreatAsRedundant(redundant_);
  // now, not at the first passage: the stepping loop allocates nothing
  if (passage_ != nullptr) passage_->AdoptRedundantRows(redundant_);
}

void TangentKktSolver::AdoptRedundantRows(const RedundantRows& rows) {
  redundant_ = rows;
  redundancy_checked_ = true;
  TreatAsRedundant(rows);
}

void TangentKktSolver::UseConstantTangentInertiaAtRotations() {
  if (structure_->use_augmented || !constant_whitening_.empty()) return;
  const int nb = model_->num_bodies();
  constant_whitening_.resize(static_cast<size_t>(nb));
  whitening_is_constant_.assign(static_cast<size_t>(nb), 0);
  for (int b = 0; b < nb; ++b) {
    // definite: the Schur path demands it of every body at construction
    ORTHODYN_DEMAND(internal::WhitenTangentInertia(model_->body(BodyIndex(b)).tangent_inertia(),
                                                   &constant_whitening_[static_cast<size_t>(b)]));
  }
}

void TangentKktSolver::SetCompliantRows(double h, const Eigen::VectorXd& stiffness,
                                        const Eigen::VectorXd& damping) {
  ORTHODYN_DEMAND(stiffness.size() == compliance_.size() && damping.size() == compliance_.size());
  ORTHODYN_DEMAND(h > 0.0);
  compliant_h_ = h;
  compliant_k_ = stiffness;
  compliant_d_ = damping;
}

void TangentKktSolver::SetCompliance(const Eigen::VectorXd& D) {
  ORTHODYN_DEMAND(D.size() == compliance_.size());
  compliant_h_ = 0.0;
  compliance_ = D;
  compliant_weight_.setOnes();
}

std::string TangentKktSolver::method() const {
  if (structure_->use_augmented) return "augmented quasi-definite LDLT (" + cholmod_.method() + ")";
  if (structure_->num_rows == 0) return "block-diagonal (no joint rows)";
  if (schur_factorization_ == SchurFactorization::kSimplicial) {
    return "Schur complement Cholesky (orthodyn simplicial, CHOLMOD ordering)";
  }
  if (schur_factorization_ == SchurFactorization::kBlockTree) {
    return "Schur complement Cholesky (orthodyn block tree, joint by joint without fill)";
  }
  return "Schur complement Cholesky (" + cholmod_.method() + ")";
}

void TangentKktSolver::Factorize(const Eigen::VectorXd& x, const JointInputs& inputs, double t) {
  const Model& model = *model_;
  constant_tangent_inertias_ = 0;
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Mat3 R = Eigen::Map<const Mat34>(x.data() + kBodyCoords * b).leftCols<3>();
    const auto ib = static_cast<size_t>(b);
    if (!constant_whitening_.empty() &&
        (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() <= kRotationRoundOff) {
      R_[ib] = R;
      Q_[ib] = R;
      if (whitening_is_constant_[ib] == 0) {
        whitening_[ib] = constant_whitening_[ib];
        whitening_is_constant_[ib] = 1;
      }
      ++constant_tangent_inertias_;
      continue;
    }
    const Mat3 Q = R.inverse().transpose();
    const Body& body = model.body(BodyIndex(b));
    if (!Q.allFinite()) {
      throw NumericalError(
          fmt::format("t = {:.6g}: body '{}': R is singular (det R = {:.3g}), not a rotation; the "
                      "step has left the rotations",
                      t, body.name(), R.determinant()),
          t, fmt::format("body '{}'", body.name()));
    }
    R_[ib] = R;
    Q_[ib] = Q;
    if (!whitening_is_constant_.empty()) whitening_is_constant_[ib] = 0;
    const Mat6 M6 = TangentInertiaAt(body, Q, R);
    if (structure_->use_augmented) {
      M6_[ib] = M6;
    } else if (!internal::WhitenTangentInertia(M6, &whitening_[ib])) {
      throw NumericalError(
          fmt::format("t = {:.6g}: body '{}': the 6×6 tangent inertia is not positive definite "
                      "at this configuration; R is far from a rotation",
                      t, body.name()),
          t, fmt::format("body '{}'", body.name()));
    }
  }
  t_ = t;
  if (structure_->num_rows == 0 && !structure_->use_augmented) return;  // nothing couples bodies

  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const Eigen::Map<Eigen::MatrixXd> G = G_[static_cast<size_t>(j)];
    joint.CalcJacobian(inputs.input(j), G);
    if (keep_abs_jacobian_x_) MultiplyAbsJointJacobianOfGroup(j, x);
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      auto A = A_[static_cast<size_t>(j)].middleCols<kTangentDim>(kTangentDim * k);
      if (b == kWorld) {
        A.setZero();
        continue;
      }
      const auto ib = static_cast<size_t>(b.value());
      const int m = static_cast<int>(G.rows());
      TangentJacobian(G.data() + G.rows() * kBodyCoords * k, m, Q_[ib], R_[ib], A.data());
      if (!structure_->use_augmented) {
        internal::WithRowCount(m, [&](auto fixed_rows) {
          internal::WhitenJacobianBlock<decltype(fixed_rows)::value>(whitening_[ib], m, A.data());
        });
      }
    }
  }
  bool detected = false;
  if (!redundancy_checked_) {
    DetectAndTreatRedundantRows();
    detected = true;
  }
  on_passage_ = false;
  FactorStatus status = FillAndFactor();
  if (!detected && status.ok && !structure_->use_augmented &&
      small_pivots_ < static_cast<int>(treated_.rows.size()) &&
      small_pivots_ != small_pivots_at_last_detection_) {
    // The rank has risen since the rows were found (tangent_kkt_solver.h). Rare, so the
    // detection may allocate; it runs again only once the count of small pivots changes.
    DetectAndTreatRedundantRows();
    detected = true;
    status = FillAndFactor();
  }
  if (detected) small_pivots_at_last_detection_ = small_pivots_;
  probed_ = false;
  refine_schur_ =
      !structure_->use_augmented && status.ok && smallest_schur_pivot_ < kRefinedSchurPivot;
  // a rank that drops at an instant, not a row whose Jacobian vanishes (refused as before)
  if (passage_ != nullptr && schur_filled_ &&
      ((!status.ok && status.singular) ||
       (status.ok && smallest_schur_pivot_ < kIllConditionedSchurPivot))) {
    try {
      passage_->FactorizeAsPassage(*this);
      on_passage_ = true;
      return;
    } catch (const NumericalError&) {
      // singular on the augmented path too: not an instant's rank drop; reported as Ŝ's
    }
  }
  if (!status.ok) ThrowSingular(status, t);
}

std::vector<int> TangentKktSolver::GroupsByBodies() const {
  std::map<std::vector<int>, int> class_of_bodies;
  std::vector<int> group_class;
  group_class.reserve(groups_.size());
  for (const GroupLayout& group : groups_) {
    std::vector<int> bodies;
    for (int k = 0; k < group.num_slots; ++k) {
      const int b = slot_body_[static_cast<size_t>(group.first_slot + k)];
      if (b >= 0) bodies.push_back(b);
    }
    std::sort(bodies.begin(), bodies.end());
    bodies.erase(std::unique(bodies.begin(), bodies.end()), bodies.end());
    group_class.push_back(
        class_of_bodies.emplace(std::move(bodies), static_cast<int>(class_of_bodies.size()))
            .first->second);
  }
  return group_class;
}

void TangentKktSolver::TangentJacobianOfSlot(int j, int k, double* a) const {
  const GroupLayout& group = groups_[static_cast<size_t>(j)];
  const auto b = static_cast<size_t>(slot_body_[static_cast<size_t>(group.first_slot + k)]);
  TangentJacobian(
      G_[static_cast<size_t>(j)].data() + static_cast<std::ptrdiff_t>(group.rows) * kBodyCoords * k,
      group.rows, Q_[b], R_[b], a);
}

Mat6 TangentKktSolver::TangentInertia(int b) const {
  const auto ib = static_cast<size_t>(b);
  return TangentInertiaAt(model_->body(BodyIndex(b)), Q_[ib], R_[ib]);
}

void TangentKktSolver::FactorizeAsPassage(const TangentKktSolver& primary) {
  R_ = primary.R_;
  Q_ = primary.Q_;
  for (int b = 0; b < model_->num_bodies(); ++b) M6_[static_cast<size_t>(b)] = TangentInertia(b);
  G_ = primary.G_;
  // The primary's A is whitened by its bodies' factors (Schur path): A itself again, from G.
  for (int j = 0; j < structure_->num_groups; ++j) {
    const GroupLayout& group = groups_[static_cast<size_t>(j)];
    for (int k = 0; k < group.num_slots; ++k) {
      double* a = A_[static_cast<size_t>(j)].data() +
                  static_cast<std::ptrdiff_t>(group.rows) * kTangentDim * k;
      if (slot_body_[static_cast<size_t>(group.first_slot + k)] < 0) {
        std::fill_n(a, group.rows * kTangentDim, 0.0);
      } else {
        TangentJacobianOfSlot(j, k, a);
      }
    }
  }
  t_ = primary.t_;
  const FactorStatus status = FillAndFactor();
  if (!status.ok) ThrowSingular(status, t_);
}

FactorStatus TangentKktSolver::FillAndFactor() {
  FactorStatus status;
  if (structure_->use_augmented) {
    EquilibrateAugmented();
    FillAugmented();
  } else {
    status = FillSchur();  // equilibrated: a row with a zero diagonal fails here already
    schur_filled_ = status.ok;
  }
  if (status.ok) status = WithSchurFactor([](auto& factor) { return factor.Factorize(); });
  if (status.ok) CheckPivots(&status);
  return status;
}

void TangentKktSolver::TreatAsRedundant(const RedundantRows& rows) {
  for (const RedundantRows::Entry& e : treated_.rows) redundant_row_(e.row) = 0.0;
  treated_ = rows;
  for (const RedundantRows::Entry& e : treated_.rows)
    redundant_row_(e.row) = kRedundantRowCompliance;
}

void TangentKktSolver::CheckSolve(const FactorStatus& status) const {
  if (status.ok) return;
  throw NumericalError(
      fmt::format(
          "t = {:.6g}: could not solve with the factor of the {} × {} constraint matrix: {}", t_,
          SchurSize(), SchurSize(), status.message),
      t_, "the constraint matrix");
}

void TangentKktSolver::Solve(const Eigen::VectorXd& r, const Eigen::VectorXd& s_orth,
                             const Eigen::VectorXd& s_joint, Eigen::VectorXd* u,
                             Eigen::VectorXd* mu) {
  if (on_passage_) {
    passage_->Solve(r, s_orth, s_joint, u, mu);
    return;
  }
  const Model& model = *model_;
  const int nb = model.num_bodies();
  // Without refinement (the common case) the Schur solve (SolveSchurOnce) is fused with the passes
  // here: ρ is whitened where it is formed, σ − B W ρ is formed in the same pass over the joints
  // as σ, and ν unwhitened where U is assembled. Two passes over the bodies and one over the
  // joints fewer; at 10⁵ bodies each is a pass over memory.
  const bool fused = !structure_->use_augmented && !refine_schur_ && structure_->num_rows > 0;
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
    const Vec6 rho = ProjectOnTangent(Z, Q, R);
    nu_[static_cast<size_t>(b)] = fused ? Vec6(whitening_[static_cast<size_t>(b)] * rho) : rho;
  }

  // Joint rows: A ν = σ = s − G · (normal part). The normal part moves R alone, so only G's
  // first nine columns (those of vec R) meet it.
  constexpr int kRotationCoords = 9;
  Eigen::VectorXd& sigma_out = fused ? mu_rhs_ : sigma_;
  sigma_out = s_joint.head(structure_->num_rows);
  for (int j = 0; j < structure_->num_groups; ++j) {
    const GroupLayout& group = groups_[static_cast<size_t>(j)];
    double* sigma = sigma_out.data() + group.offset;
    const double* G_j = G_[static_cast<size_t>(j)].data();
    const double* B_j = A_[static_cast<size_t>(j)].data();
    internal::ForEachBodySlot(
        group.rows, slot_body_.data() + group.first_slot, group.num_slots,
        [&](auto fixed_rows, int k, int b) {
          constexpr int kRows = decltype(fixed_rows)::value;
          internal::SubtractBlockTimes<kRows, kRotationCoords>(
              G_j + static_cast<std::ptrdiff_t>(group.rows) * kBodyCoords * k, group.rows,
              normal_[static_cast<size_t>(b)].data(), sigma);
          if (fused) {
            internal::SubtractBlockTimes<kRows, kTangentDim>(
                B_j + static_cast<std::ptrdiff_t>(group.rows) * kTangentDim * k, group.rows,
                nu_[static_cast<size_t>(b)].data(), sigma);
          }
        });
  }

  if (fused) {
    SolveWhitenedSchur(mu);
    last_refinement_steps_ = 0;
  } else if (structure_->use_augmented) {
    SolveAugmented(mu);
  } else if (!SolveSchur(mu)) {
    bool factored = false;
    try {
      passage_->FactorizeAsPassage(*this);
      factored = true;
    } catch (const NumericalError&) {
      // singular on the augmented path too: the Schur solution stands
    }
    if (factored) {
      on_passage_ = true;
      passage_->Solve(r, s_orth, s_joint, u, mu);
      return;
    }
  }

  for (int b = 0; b < nb; ++b) {
    const Mat3& R = R_[static_cast<size_t>(b)];
    Vec6& nu = nu_[static_cast<size_t>(b)];
    if (fused) nu = whitening_[static_cast<size_t>(b)].transpose() * nu;
    Eigen::Map<Mat34> U(u->data() + kBodyCoords * b);
    U = normal_[static_cast<size_t>(b)];
    U.leftCols<3>().noalias() += Q_[static_cast<size_t>(b)] * Skew(nu.head<3>());
    U.col(3).noalias() += R * nu.tail<3>();
  }
}

void TangentKktSolver::RecoverLambda(const Eigen::VectorXd& u, const Eigen::VectorXd& r,
                                     const Eigen::VectorXd& mu, std::vector<Mat3>* Lambda) const {
  const Model& model = *model_;
  const int nb = model.num_bodies();
  Lambda->resize(static_cast<size_t>(nb));
  // The residual M u − r − Gᵀ μ, formed in Lambda itself: only its R columns carry Λ.
  std::vector<Mat3>& residual = *Lambda;
  for (int b = 0; b < nb; ++b) {
    residual[static_cast<size_t>(b)].noalias() =
        Eigen::Map<const Mat34>(u.data() + kBodyCoords * b) *
            model.body(BodyIndex(b)).N().leftCols<3>() -
        Eigen::Map<const Mat34>(r.data() + kBodyCoords * b).leftCols<3>();
  }
  constexpr int kRotationCoords = 9;
  for (int j = 0; j < structure_->num_groups; ++j) {
    const Joint& joint = model.row_group(j);
    const auto mu_j = mu.segment(model.row_group_offset(j), joint.num_rows());
    for (int k = 0; k < joint.num_bodies(); ++k) {
      const BodyIndex b = joint.bodies()[static_cast<size_t>(k)];
      if (b == kWorld) continue;
      const Eigen::Matrix<double, kRotationCoords, 1> force =
          G_[static_cast<size_t>(j)].middleCols<kRotationCoords>(kBodyCoords * k).transpose() *
          mu_j;
      residual[static_cast<size_t>(b.value())] -= Eigen::Map<const Mat3>(force.data());
    }
  }
  for (int b = 0; b < nb; ++b) {
    // The orthonormality forces are exactly vec([R̄ Λ | 0]), and R̄⁻¹ = Qᵀ. In place: without
    // noalias Eigen evaluates the product into a temporary.
    residual[static_cast<size_t>(b)] =
        Q_[static_cast<size_t>(b)].transpose() * residual[static_cast<size_t>(b)];
  }
}

// Out of line: inlined into Factorize's joint loop it slowed forward dynamics, which never
// asks for it, by 4–13 % (measured on the robots).
__attribute__((noinline)) void TangentKktSolver::MultiplyAbsJointJacobianOfGroup(
    int j, const Eigen::VectorXd& x) {
  const GroupLayout& group = groups_[static_cast<size_t>(j)];
  MultiplyJointBlocks(groups_, slot_body_, j, j + 1, G_, x,
                      abs_jacobian_x_.segment(group.offset, group.rows), kAbsTerm);
}

void TangentKktSolver::KeepAbsJacobianTimesAbsX() {
  keep_abs_jacobian_x_ = true;
  abs_jacobian_x_.setZero(structure_->num_rows);
}

void TangentKktSolver::MultiplyAbsJointJacobian(const Eigen::VectorXd& v,
                                                Eigen::Ref<Eigen::VectorXd> out) const {
  MultiplyJointBlocks(groups_, slot_body_, 0, structure_->num_groups, G_, v, out, kAbsTerm);
}

void TangentKktSolver::MultiplyJointJacobian(const Eigen::VectorXd& v,
                                             Eigen::Ref<Eigen::VectorXd> out) const {
  MultiplyJointBlocks(groups_, slot_body_, 0, structure_->num_groups, G_, v, out,
                      [](double g, double x) { return g * x; });
}

void TangentKktSolver::MultiplyCompliantJacobian(const Eigen::VectorXd& v,
                                                 Eigen::Ref<Eigen::VectorXd> out) const {
  MultiplyJointBlocks(groups_, slot_body_, model_->num_joints(), structure_->num_groups, G_, v, out,
                      [](double g, double x) { return g * x; });
}

}  // namespace orthodyn
