#pragma once

#include <memory>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;

/// The symbolic structure of the joint-row system, built once per Model from joint–body incidence
/// and shared read-only by every Workspace of that Model.
///
/// The solver eliminates each body's orthonormality rows and works on the tangent space (DESIGN
/// §3), so the matrix it factors is S = A M₆⁻¹ Aᵀ over the joint rows only, A = G T the joint
/// Jacobian on the tangent space. Two joints' rows couple in S when the joints share a moving body.
/// S is stored as the lower triangle in compressed columns; `couplings` say where each joint pair's
/// block goes, so that a step only zeroes the values and scatters, never sorts or allocates.
struct ORTHODYN_EXPORT KktStructure {
  /// One contribution A_{row joint, body} M₆⁻¹ A_{col joint, body}ᵀ to a block of S.
  struct Coupling {
    int row_joint, col_joint;  ///< row_joint ≥ col_joint
    int row_slot, col_slot;    ///< position of the shared body in each joint's body list
    int body;                  ///< the shared body
    /// the block's `cols` column starts, from col_starts[first_col_start] (ColStart)
    int first_col_start, cols;
    bool diagonal() const { return row_joint == col_joint; }
  };
  /// The value index of entry (r, k) of a coupling's block is ColStart(coupling)[k] + r (lower
  /// part only if diagonal). One array for all couplings: a vector per coupling cost more than
  /// its entries.
  const int* ColStart(const Coupling& coupling) const {
    return col_starts.data() + coupling.first_col_start;
  }

  /// The quasi-definite reduced system K = [M₆ + w AᵀA, Aᵀ; A, −δ I] over the tangent velocities
  /// (6 per body) and then the joint rows, for scenes in which some body's tangent inertia is
  /// singular (a zero principal moment) so that S = A M₆⁻¹ Aᵀ does not exist (DESIGN §3,
  /// augmented mass). Lower triangle, CSC.
  struct AugmentedPattern {
    int size = 0;
    std::vector<int> col_ptr, row_index;
    /// value index of entry (r, c) of the 6×6 block (row body, col body) is col_start[c] + r
    struct BodyBlock {
      int row_body, col_body;
      std::vector<int> col_start;
    };
    std::vector<BodyBlock> body_blocks;
    /// a_col_start[j][k][c] + r: entry (r, c) of joint j's block for its k-th body
    std::vector<std::vector<std::vector<int>>> a_col_start;
    /// value index of the (2,2) diagonal entry of each joint row
    std::vector<int> diagonal_slot;
    /// index into body_blocks of (row body, col body), row body ≥ col body
    int FindBodyBlock(int row_body, int col_body) const;
  };

  /// True when some body's tangent inertia is singular: then `augmented` is filled and used.
  bool use_augmented = false;
  AugmentedPattern augmented;

  /// True when the compliant rows of the model's compliant force elements follow the joint rows
  /// (MakeKktStructure with compliant rows, on the Schur path).
  bool compliant_rows = false;
  /// Row groups: the model's joints, then (with compliant rows) its compliant groups
  /// (Model::row_group).
  int num_groups = 0;
  int num_joint_rows = 0;    ///< the joints' rows; compliant rows, if any, come after them
  int num_rows = 0;          ///< all rows, the size of S
  std::vector<int> col_ptr;  ///< CSC, lower triangle, rows sorted
  std::vector<int> row_index;
  std::vector<Coupling> couplings;
  std::vector<int> col_starts;  ///< every coupling's column starts, coupling after coupling
  std::vector<int> row_joint;   ///< row group that owns each row
  /// For each body, the (joint, slot) pairs that touch it.
  std::vector<std::vector<std::pair<int, int>>> body_joints;
};

/// How the reduced (tangent-space) system is solved.
enum class ReducedSolve {
  kAutomatic,  ///< Schur complement when every body's tangent inertia is definite, else augmented
  kAugmented,  ///< always the augmented quasi-definite system (for tests and comparisons)
};

/// Builds the structure once per Model; an empty joint set gives an empty S. With compliant rows
/// (for integrators that solve for the compliant elements' forces) those rows follow the joints'.
ORTHODYN_EXPORT std::shared_ptr<const KktStructure> MakeKktStructure(
    const Model& model, ReducedSolve method = ReducedSolve::kAutomatic,
    bool with_compliant_rows = false);

}  // namespace orthodyn
