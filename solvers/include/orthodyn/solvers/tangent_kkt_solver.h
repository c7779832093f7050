#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/solvers/block_tree_cholesky.h"
#include "orthodyn/solvers/cholmod_solver.h"
#include "orthodyn/solvers/joint_blocks.h"
#include "orthodyn/solvers/kkt_structure.h"
#include "orthodyn/solvers/redundant_rows.h"
#include "orthodyn/solvers/simplicial_cholesky.h"

namespace orthodyn {

class Model;
class JointInputs;

/// Which factorization serves S on the Schur path. CHOLMOD and SimplicialCholesky eliminate in
/// CHOLMOD's fill-reducing order, BlockTreeCholesky joint by joint in an order without fill; they
/// differ in per-call overhead, which dominates on the small, sparse fronts of articulated robots.
enum class SchurFactorization {
  /// BlockTreeCholesky where the joint graph has an elimination order without fill (trees: every
  /// robot and chain); else SimplicialCholesky where CHOLMOD's own analysis would factor
  /// simplicially, or S has at most kSimplicialMaxRows rows; CHOLMOD (supernodal) otherwise.
  kAuto,
  kCholmod,
  kSimplicial,
  /// BlockTreeCholesky; where the joint graph has no elimination order without fill (a closed
  /// loop), SimplicialCholesky, which Workspace::schur_factorization() then reports.
  kBlockTree,
};

/// Up to this size kAuto takes SimplicialCholesky even where CHOLMOD would go supernodal.
/// Measured with orthodyn-bench --benchmark_filter='Chain/ForwardDynamics/(cholmod|simplicial)':
/// the simplicial factor is 5–15% faster per call from 50 to 500 000 rows on chains; the bound
/// keeps scenes with wide fronts (many loops) on CHOLMOD's supernodes, which pay there.
inline constexpr int kSimplicialMaxRows = 1000;

/// Singular configurations. Where the rank of the joint rows drops at an instant (a four-bar's
/// collinear passage, all 40 of A02's at once), Ŝ is singular there and the Schur path cannot
/// factor it, while the augmented path can: it regularizes every row by δ and refines against
/// δ = 0. So a Schur-path solver of a model with loops (and no compliant rows) keeps a second,
/// augmented solver of the same model (analysed at set-up, with the redundant rows the first
/// factorization found). It takes the configuration, until the next Factorize(), when Ŝ is
/// numerically singular there, or when the Schur solve is ill-conditioned along its solution:
/// the Schur path refines its solution against the unformed system where Ŝ's pivots are small
/// (tangent_kkt_schur.cc), and a first correction above kPassageCorrection of the solution in
/// the first solve after a factorization means the nearly dependent rows are excited, where the
/// exact solve amplifies a stage's distance from the manifold by about 1/σ and the augmented
/// solve, regularized by δ, does not. Both paths then treat a passage alike. The step's error
/// control judges the result as any other. A row whose Jacobian vanishes is refused as before.
///
/// Solves the saddle-point system of the paper's equations at a configuration x̄,
///
///     [ M   Gᵀ ] [  u ]   [ r ]        M = blockdiag(N_b ⊗ I₃),
///     [ G   0  ] [ −λ ] = [ s ],       G = [orthonormality rows; joint rows](x̄),
///
/// without ever inverting N (DESIGN §3, tangent-space elimination). Per body, u splits into a
/// tangent part T ν (Ẋ = [R j(ω) | R v]) and a normal part [R S | 0] (S symmetric) that the body's
/// own orthonormality rows fix; what remains is S = A M₆⁻¹ Aᵀ over the joint rows, A = G T, with
/// M₆ the body's 6×6 tangent inertia (positive definite whenever J_G ≻ 0 and m > 0, also when N is
/// indefinite). S is factored (SchurFactorization): analysed once at construction, factored once
/// per Factorize(), and the factor serves every Solve() until the next Factorize().
///
/// R̄ is orthonormal only to Newton tolerance, so the split uses Q = R̄⁻ᵀ for the rotational
/// directions: δR = Q j(ω) is exactly in the null space of the orthonormality rows at R̄, and
/// δR = Q S is fixed by them exactly (G_orth vec([Q S | 0]) = 2 S), and M₆ = Tᵀ M T is formed at
/// R̄ itself. The solve is then exact for any R̄ near the rotations; with the split taken at
/// R̄ᵀR̄ = I instead, the energy of a free body drifts by about 1e-15 per step.
/// Singularity is decided on the equilibrated matrix (D^{-1/2} S D^{-1/2}, D = diag S; the
/// augmented matrix by symmetric Ruiz scaling), so that the verdict does not depend on units or
/// mass ratios: rows in metres and dimensionless rows sit side by side in S.
class ORTHODYN_EXPORT TangentKktSolver {
 public:
  /// When every body's tangent inertia is positive definite, the joint rows are solved through
  /// S = A M₆⁻¹ Aᵀ (Cholesky). When some body has a zero principal moment, M₆ is singular and the
  /// reduced system is solved instead as [M₆ + w AᵀA, Aᵀ; A, −δI] with CHOLMOD's LDLᵀ and two steps
  /// of iterative refinement against δ = 0 (DESIGN §3, augmented mass); method() says which.
  TangentKktSolver(const Model& model, std::shared_ptr<const KktStructure> structure,
                   SchurFactorization factorization = SchurFactorization::kAuto);

  /// The compliant rows' stiffness k and damping d (structure().num_rows − num_joint_rows entries)
  /// for steps of size h, from the next Factorize() on. Factorize then forms, per row, the
  /// damper's implicit weight a = z / (1 + z), z = h d S_ii (S_ii the row's diagonal of
  /// G M⁻¹ Gᵀ: h d over the row's effective mass; a = O(h) keeps a soft damper second order,
  /// a → 1 makes a stiff one implicit), α = k/2 + a d/h and the diagonal D = 2 / (h² α) of the
  /// rows G u + D λ = s, and factors S + diag(0, D) (rattle.h, DESIGN §4).
  void SetCompliantRows(double h, const Eigen::VectorXd& stiffness, const Eigen::VectorXd& damping);
  /// The compliant rows' diagonal D itself (each > 0), from the next Factorize() on, for an
  /// integrator that forms it (generalized-α: D = 1 / (k β' + d γ')); replaces
  /// SetCompliantRows until that is called again.
  void SetCompliance(const Eigen::VectorXd& D);
  /// a and D of the compliant rows at the last Factorize().
  const Eigen::VectorXd& compliant_weight() const { return compliant_weight_; }
  const Eigen::VectorXd& compliance() const { return compliance_; }

  /// Evaluates the joint Jacobians at x (`inputs` bound to x) and factors S. The first call finds
  /// the redundant joint rows (redundant_rows.h) and gives them their compliance from then on.
  /// @throws NumericalError at time t naming the joints or the body whose rows are dependent,
  ///   a body whose 6×6 tangent inertia cannot be factored, or CHOLMOD's failure status.
  void Factorize(const Eigen::VectorXd& x, const JointInputs& inputs, double t);

  /// u and the joint multipliers μ for right-hand sides r (12 per body), s_orth (6 per body, in
  /// the order of CalcOrthonormalityResiduals) and s_joint (one per joint row). Allocates nothing.
  void Solve(const Eigen::VectorXd& r, const Eigen::VectorXd& s_orth,
             const Eigen::VectorXd& s_joint, Eigen::VectorXd* u, Eigen::VectorXd* mu);

  /// The orthonormality multipliers as Λ_b = R̄_bᵀ [M u − r − G_jointᵀ μ]_R for every body, for a
  /// (u, μ) that Solve() returned for the same r.
  void RecoverLambda(const Eigen::VectorXd& u, const Eigen::VectorXd& r, const Eigen::VectorXd& mu,
                     std::vector<Mat3>* Lambda) const;

  /// out = G_joint v at the factored configuration (one entry per joint row).
  void MultiplyJointJacobian(const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> out) const;
  /// The compliant rows' part of G v only (structure().num_rows − num_joint_rows entries).
  void MultiplyCompliantJacobian(const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> out) const;
  /// out = |G_joint| |v| entrywise at the factored configuration: with v = x, the size of the
  /// terms that make up each joint row of Φ, which bounds its round-off.
  void MultiplyAbsJointJacobian(const Eigen::VectorXd& v, Eigen::Ref<Eigen::VectorXd> out) const;
  /// From now on every Factorize(x, …) also forms |G| |x| (abs_jacobian_x()), joint by joint
  /// while G is in cache: RATTLE needs it at every configuration it factors, and a separate pass
  /// (MultiplyAbsJointJacobian) reads all of G again, from memory in a large scene.
  void KeepAbsJacobianTimesAbsX();
  /// From now on, where a body's R̄ is a rotation to round-off (‖R̄ᵀR̄ − I‖max ≤
  /// kRotationRoundOff), Factorize() takes Q = R̄ and the body's constant tangent inertia with
  /// its whitening, formed here once, instead of R̄⁻ᵀ and M₆ at R̄: the split and the product then
  /// differ from the exact ones by O(‖R̄ᵀR̄ − I‖), inside the solve's own round-off, and a 3×3
  /// inverse, M₆ and its factor per body are saved (7–13 % of Robot::ForwardDynamics). For
  /// states built from joint coordinates (WorkspaceOptions::rotations_from_joint_coordinates);
  /// an integrator that carries X keeps the exact form, since the difference is a bias there
  /// (dopri5 on the symmetric top at h = 0.005: error 2.2e-11 → 5.3e-11; workspace.h for RATTLE).
  /// Schur path only.
  void UseConstantTangentInertiaAtRotations();
  /// 16 ε: a product of a few rotations is orthonormal to a few ε (2 ε on simple_humanoid's 29
  /// levels), and the solve's own backward error is some tens of ε.
  static constexpr double kRotationRoundOff = 16 * std::numeric_limits<double>::epsilon();
  /// The bodies the last Factorize() took at their constant tangent inertia.
  int num_constant_tangent_inertias() const { return constant_tangent_inertias_; }
  /// |G| |x| at the factored configuration, for every row group; after KeepAbsJacobianTimesAbsX.
  const Eigen::VectorXd& abs_jacobian_x() const { return abs_jacobian_x_; }

  /// G of joint j (rows × 12 per joint body) at the factored configuration.
  Eigen::Map<const Eigen::MatrixXd> joint_jacobian(int j) const {
    return G_[static_cast<size_t>(j)];
  }
  /// The redundant joint rows found at the first Factorize() (empty before it), or where the
  /// rank changed since (num_redundancy_detections()).
  const RedundantRows& redundant_rows() const { return redundant_; }
  /// How often the redundant rows were found: once at the first Factorize(), and again at each
  /// configuration where the Schur path finds a row treated as redundant independent of the
  /// others (a mechanism set up at a singular configuration, where rows are dependent only at
  /// that instant).
  int num_redundancy_detections() const { return redundancy_detections_; }
  /// False for a forest of two-body joints, whose rows keep their rank everywhere; true where
  /// loops or couplings may make rows dependent (everywhere, or at an instant).
  bool may_lose_rank() const { return may_have_redundant_rows_; }
  /// How the reduced system is solved, for reports.
  std::string method() const;
  int num_analyses() const {
    return cholmod_.num_analyses() + simplicial_.num_analyses() + block_tree_.num_analyses() +
           (passage_ != nullptr ? passage_->num_analyses() : 0);
  }
  int num_factorizations() const {
    return cholmod_.num_factorizations() + simplicial_.num_factorizations() +
           block_tree_.num_factorizations() +
           (passage_ != nullptr ? passage_->num_factorizations() : 0);
  }
  /// Which factorization serves S (kCholmod also on the augmented path and without joint rows).
  SchurFactorization schur_factorization() const { return schur_factorization_; }
  const KktStructure& structure() const { return *structure_; }
  /// Augmented path: the last Solve's ‖K₀z − b‖∞ / (‖K₀‖∞ ‖z‖∞ + ‖b‖∞) on the equilibrated
  /// system when refinement stopped; 0 on the Schur path.
  double last_relative_residual() const {
    return at_singular_configuration() ? passage_->last_relative_residual_
                                       : last_relative_residual_;
  }
  /// Refinement steps of the last Solve (the Schur path refines where Ŝ is ill-conditioned; see
  /// tangent_kkt_schur.cc).
  int last_refinement_steps() const {
    return at_singular_configuration() ? passage_->last_refinement_steps_ : last_refinement_steps_;
  }
  /// True when the last Factorize() found Ŝ singular and the augmented solver took it (see the
  /// class comment); it then serves Solve() until the next Factorize().
  bool at_singular_configuration() const { return on_passage_; }

 private:
  const Model* model_;
  std::shared_ptr<const KktStructure> structure_;
  CholmodSolver cholmod_;
  SimplicialCholesky simplicial_;  // the Schur path's factor, by schur_factorization_
  BlockTreeCholesky block_tree_;
  SchurFactorization schur_factorization_ = SchurFactorization::kCholmod;
  // Per row group, what the per-step passes need, read once from the joints (their num_rows()
  // and bodies() are virtual or indirect): first row, rows, and its bodies' slots in slot_body_
  // (the body index, or −1 for the world).
  struct GroupLayout {
    int offset, rows, first_slot, num_slots;
  };
  std::vector<GroupLayout> groups_;
  std::vector<int> slot_body_;
  // Where FillSchur writes S: into the block tree's storage, or into the value array of
  // the pattern (SimplicialCholesky, CHOLMOD). Per coupling of the structure, for each of its
  // columns the index of the entry in row 0 (coupling after coupling), and the step between
  // rows; per row, the index of its diagonal.
  struct SchurPlacement {
    bool block_storage = false;
    std::vector<int> col_start, row_step, diagonal;
  };
  SchurPlacement schur_placement_;  // Schur path
  bool keep_abs_jacobian_x_ = false;
  Eigen::VectorXd abs_jacobian_x_;  // |G| |x| per row, when kept
  std::vector<Mat3> R_;             // R̄ per body
  std::vector<Mat3> Q_;             // R̄⁻ᵀ per body
  std::vector<Mat6> M6_;            // per body: Tᵀ M T at R̄, augmented path only
  // Schur path, per body: W = L⁻¹ for M₆ = L Lᵀ (tangent_inertia_whitening.h).
  std::vector<Mat6> whitening_;
  // UseConstantTangentInertiaAtRotations: W of each body's constant tangent inertia, and per body
  // whether whitening_ holds it now (a copy only where the last factorization formed W at R̄).
  std::vector<Mat6> constant_whitening_;
  std::vector<char> whitening_is_constant_;
  int constant_tangent_inertias_ = 0;
  JointBlocks G_;  // per joint: m × 12 nb
  // Per joint, m × 6 nb: G T on the augmented path; on the Schur path G T Wᵀ per body block
  // (S = A Aᵀ then), A itself formed again where needed (TangentJacobianOfSlot).
  JointBlocks A_;
  std::vector<double> tangent_block_;  // one body block of G T, the largest group's
  std::vector<Mat34> normal_;          // per body: the normal part [R S | 0]
  std::vector<Vec6> nu_;               // per body: tangent velocity
  Eigen::VectorXd sigma_, mu_rhs_;     // joint rows
  double compliant_h_ = 0.0;  // compliant rows: the step they are formed for (0: D set directly),
  Eigen::VectorXd compliant_k_, compliant_d_;      // their k and d,
  Eigen::VectorXd compliant_weight_, compliance_;  // and a and D at the last Factorize
  Eigen::VectorXd scale_;  // equilibration: S rows (Schur) or K rows (augmented)
  double t_ = 0.0;         // time of the factored configuration, for messages
  // augmented path: (6 nb + joint rows)
  Eigen::VectorXd z_, z_rhs_, z_residual_, z_correction_;
  JointBlocks A_hat_;            // per joint: the equilibrated A, F A E
  std::vector<Mat6> M6_hat_;     // per body: E M₆ E
  double norm_K0_ = 0.0;         // ‖K₀‖∞ of the equilibrated exact matrix
  double regularization_ = 0.0;  // δ
  double last_relative_residual_ = 0.0;
  int last_refinement_steps_ = 0;

  // Redundant rows: found at the first Factorize (redundant_), and the rows given the compliance
  // (treated_), with the compliance of each row of the structure (0 for the others).
  // Singular configurations: the augmented solver (null on the augmented path, for trees and
  // with compliant rows) and whether it holds the current factor.
  std::unique_ptr<TangentKktSolver> passage_;
  bool on_passage_ = false;
  double smallest_schur_pivot_ = 1.0;  // of the last factorization on the Schur path
  // Refinement of the Schur solve (tangent_kkt_schur.cc) where that pivot is below
  // kRefinedSchurPivot (fewer than 10 digits kept): ρ, the solution, the residual and the
  // correction. In the first Solve after a Factorize, a first correction above kPassageCorrection
  // of the solution (fewer than 10 digits) hands the configuration to the passage solver. On A02
  // at rtol 1e-10 the Schur path then meets the published points to 1.4e-6 at t = 20, where it
  // was 2e-3 off without the handover; Bricard's first corrections stay near 1e-12.
  static constexpr double kRefinedSchurPivot = 1e-6;
  static constexpr double kPassageCorrection = 1e-10;
  static constexpr int kMaxSchurRefinementSteps = 4;
  bool refine_schur_ = false;
  bool probed_ = false;  // the first Solve since Factorize has decided on the passage solver
  std::vector<Vec6> rho_, nu_solution_, nu_residual_;
  Eigen::VectorXd sigma_residual_, mu_correction_;
  bool schur_filled_ = false;  // its Ŝ had no vanishing row
  // Rank changes on the Schur path. Each dependent row gives one pivot of Ŝ of about the
  // compliance, 1e-8, or less (on whichever row of its set is eliminated last); a rank that drops
  // at an instant gives pivots that fall towards 0. So fewer pivots below kRedundantPivot than
  // rows treated means some treated rows have become independent: they were dependent only at the
  // configuration where they were found (a set-up at a singular configuration).
  static constexpr double kRedundantPivot = 1e-6;
  int small_pivots_ = 0;                     // below kRedundantPivot, at the last factorization
  int small_pivots_at_last_detection_ = -1;  // and at the last detection
  int redundancy_detections_ = 0;
  bool may_have_redundant_rows_ = false;
  bool redundancy_checked_ = false;
  RedundantRows redundant_, treated_;
  Eigen::VectorXd redundant_row_;

  // tangent_kkt_redundancy.cc
  bool MayHaveRedundantRows() const;
  RedundantRows DetectRedundantRows(double tolerance) const;
  // tangent_kkt_solver.cc
  void TreatAsRedundant(const RedundantRows& rows);
  /// Finds the redundant rows at the factored configuration and treats them (and the passage
  /// solver's) as such.
  void DetectAndTreatRedundantRows();
  /// Takes `rows` as the redundant rows instead of detecting them (the passage solver).
  void AdoptRedundantRows(const RedundantRows& rows);
  /// Factors the primary solver's configuration (its Jacobians, splits and tangent inertias).
  void FactorizeAsPassage(const TangentKktSolver& primary);
  FactorStatus FillAndFactor();
  /// Per row group, one class per set of bodies: a joint and the compliant rows on its two
  /// bodies are one block of the block-tree factor.
  std::vector<int> GroupsByBodies() const;
  /// G T of slot k of group j at the factored configuration (m × 6, column-major), from G: on the
  /// Schur path A_ holds it whitened.
  void TangentJacobianOfSlot(int j, int k, double* a) const;
  /// Body b's M₆ at the factored configuration (Tᵀ M T at R̄).
  Mat6 TangentInertia(int b) const;
  void MultiplyAbsJointJacobianOfGroup(int j, const Eigen::VectorXd& x);
  // tangent_kkt_solver.cc
  void CheckSolve(const FactorStatus& status) const;
  // tangent_kkt_diagnosis.cc: singularity and failures, named by element
  void CheckPivots(FactorStatus* status);
  [[noreturn]] void ThrowSingular(const FactorStatus& status, double t);
  std::string ElementOfRow(int row) const;
  // tangent_kkt_schur.cc
  /// f(factor) for the factorization that serves S (CHOLMOD also on the augmented path): the three
  /// share their calls (Factorize, Solve, PivotsByRow, size); S goes in through FillSchur.
  template <typename F>
  decltype(auto) WithSchurFactor(F&& f) {
    return WithSchurFactorOf(*this, f);
  }
  template <typename F>
  decltype(auto) WithSchurFactor(F&& f) const {
    return WithSchurFactorOf(*this, f);
  }
  template <typename Self, typename F>
  static decltype(auto) WithSchurFactorOf(Self& self, F& f) {
    switch (self.schur_factorization_) {
      case SchurFactorization::kBlockTree:
        return f(self.block_tree_);
      case SchurFactorization::kSimplicial:
        return f(self.simplicial_);
      default:
        return f(self.cholmod_);
    }
  }
  int SchurSize() const {
    return WithSchurFactor([](const auto& factor) { return factor.size(); });
  }
  /// storage_index: the block tree's (BlockTreeCholesky::Analyze), or null for a value array.
  SchurPlacement MakeSchurPlacement(const std::vector<int>* storage_index) const;
  int SchurNonzeros() const { return static_cast<int>(structure_->row_index.size()); }
  /// Ŝ into the factor in use.
  FactorStatus FillSchur();
  FactorStatus FillSchur(const SchurPlacement& placement, double* values, int num_values);
  /// False when the first refinement step finds the solve ill-conditioned along its solution
  /// (a correction above kPassageCorrection of it) and a passage solver exists to take it.
  bool SolveSchur(Eigen::VectorXd* mu);
  void SolveSchurOnce(const Eigen::VectorXd& sigma, Eigen::VectorXd* mu);
  /// The part of SolveSchurOnce after its right-hand side mu_rhs_ = σ − B W ρ is formed.
  void SolveWhitenedSchur(Eigen::VectorXd* mu);
  void SchurResidual(const Eigen::VectorXd& mu);
  // tangent_kkt_augmented.cc
  void EquilibrateAugmented();
  void FillAugmented();
  void SolveAugmented(Eigen::VectorXd* mu);
  void MultiplyAugmented(const Eigen::VectorXd& z, Eigen::VectorXd* y);
};

}  // namespace orthodyn
