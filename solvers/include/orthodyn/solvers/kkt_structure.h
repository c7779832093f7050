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
/// The solver eliminates each body's orthonormality rows and works on the tangent space (DESIGN §3),
/// so the matrix it factors is S = A M₆⁻¹ Aᵀ over the joint rows only, A = G T the joint Jacobian on
/// the tangent space. Two joints' rows couple in S when the joints share a moving body. S is stored
/// as the lower triangle in compressed columns; `couplings` say where each joint pair's block goes,
/// so that a step only zeroes the values and scatters, never sorts or allocates.
struct ORTHODYN_EXPORT KktStructure {
  /// One contribution A_{row joint, body} M₆⁻¹ A_{col joint, body}ᵀ to a block of S.
  struct Coupling {
    int row_joint, col_joint;  ///< row_joint ≥ col_joint
    int row_slot, col_slot;    ///< position of the shared body in each joint's body list
    int body;                  ///< the shared body
    /// value index of entry (r, c) of the block is col_start[c] + r (lower part only if diagonal)
    std::vector<int> col_start;
    bool diagonal() const { return row_joint == col_joint; }
  };

  int num_rows = 0;            ///< joint rows, the size of S
  std::vector<int> col_ptr;    ///< CSC, lower triangle, rows sorted
  std::vector<int> row_index;
  std::vector<Coupling> couplings;
  std::vector<int> row_joint;  ///< joint that owns each row
  /// For each body, the (joint, slot) pairs that touch it.
  std::vector<std::vector<std::pair<int, int>>> body_joints;
};

/// @throws nothing for a valid Model; an empty joint set gives an empty structure.
ORTHODYN_EXPORT std::shared_ptr<const KktStructure> MakeKktStructure(const Model& model);

}  // namespace orthodyn
