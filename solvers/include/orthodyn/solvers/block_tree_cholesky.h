#pragma once

#include <vector>

#include "orthodyn/export.h"
#include "orthodyn/solvers/cholmod_solver.h"

namespace orthodyn {

/// LLᵀ of S block by block, one block per row group (a joint's rows, a compliant element's), for
/// a group graph that has an elimination order without fill: the joint graph of a tree, where the
/// groups on one body are a clique and the cliques hang together as the tree does. In that order
/// (found by maximum cardinality search at Analyze()) L has exactly S's blocks, so each step is a
/// handful of dense products on a joint's 5 × 5 or 5 × 3 blocks, with the joint's row count known
/// at compile time for the built-in joints, instead of SimplicialCholesky's entry-by-entry
/// bookkeeping. Groups that the caller puts in one class and that have the same neighbours (a
/// joint and the damper on its coordinate, on the same two bodies) are one block: a 6 × 6 block
/// per body instead of a 5 × 5, a 1 × 1 and seven small ones between them, where the cost is in
/// the number of blocks, not in their flops. Rows keep their numbering unless groups are merged;
/// then Solve() permutes on the way in and out.
/// S is written straight into the factor's block storage (StorageIndex() maps the pattern's
/// entries there): a value array in the pattern's order would be one more copy of S per
/// factorization, and at 10⁵ bodies one more pass over memory. Allocates nothing after Analyze().
/// Not thread-safe: one per Workspace.
class ORTHODYN_EXPORT BlockTreeCholesky {
 public:
  /// Analyses the n × n lower-triangular pattern (CSC, rows sorted) with row r in group
  /// row_group[r] (each group's rows contiguous). Groups g of one group_class[g] (empty: every
  /// group its own) with the same neighbours are factored as one block. False, keeping nothing,
  /// when the groups have no elimination order without fill (a closed loop) or a group's rows
  /// are not contiguous. Entry k of the pattern (in the order of row_index) lives at
  /// storage()[(*storage_index)[k]]: the caller places its values once and keeps what it needs
  /// (at 10⁵ bodies the map is 160 bytes per body that no factorization reads).
  bool Analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_index,
               const std::vector<int>& row_group, const std::vector<int>& group_class,
               std::vector<int>* storage_index);
  /// The blocks, column-major, each block's upper part zero where it is a diagonal block. The
  /// caller zeroes and fills them before each Factorize(), which overwrites them with the factor.
  double* storage() { return storage_.data(); }
  int storage_size() const { return static_cast<int>(storage_.size()); }
  /// storage (r, c) *= scale[r] scale[c] over every stored entry: the symmetric equilibration.
  void ScaleSymmetric(const double* scale_by_row);
  FactorStatus Factorize();
  /// x = A⁻¹ b with the current factor; b and x have n entries and may alias.
  [[nodiscard]] FactorStatus Solve(const double* b, double* x);
  /// L_kk² for each row: the pivots of this elimination order.
  void PivotsByRow(double* d) const;
  int size() const { return n_; }
  int num_analyses() const { return num_analyses_; }
  int num_factorizations() const { return num_factorizations_; }

 private:
  struct Block {
    int offset, rows, cols;
  };
  // A later group i of a group k: the block L_ikᵀ (k's rows × i's columns), stored where S_ki was.
  // A diagonal block holds L_kk⁻¹ once factored (lower part; the upper stays zero).
  struct Neighbor {
    int first_row, block;
  };
  // S_ab −= L_akᵀᵀ L_bkᵀ for two later groups a, b of k: target block −= W_aᵀ W_b.
  struct Update {
    int block_a, block_b, target;
    bool diagonal;
  };
  // Per group, in elimination order: its first row, rows, diagonal block, neighbors and updates.
  struct Group {
    int first_row, rows, diagonal_block;
    int first_neighbor, end_neighbor, first_update, end_update;
  };
  int n_ = 0;
  std::vector<Group> groups_;
  std::vector<Neighbor> neighbors_;
  std::vector<Update> updates_;
  std::vector<Block> blocks_;
  std::vector<double> storage_;  // every block, column-major
  // Where groups are merged, each row's position in the factor's numbering and back (empty when
  // every row keeps its number).
  std::vector<int> position_of_row_, row_at_position_;
  int RowAt(int position) const {
    return row_at_position_.empty() ? position : row_at_position_[static_cast<size_t>(position)];
  }
  std::vector<double> work_;     // n
  std::vector<double> scratch_;  // the largest group's rows
  int num_analyses_ = 0;
  int num_factorizations_ = 0;
};

}  // namespace orthodyn
