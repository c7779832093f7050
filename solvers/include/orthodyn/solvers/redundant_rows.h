#pragma once

#include <string>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;
struct State;

/// The joint rows that are linearly dependent on the others at a configuration (redundant
/// constraints: a planar loop of spatial revolutes repeats three rows, Bricard's mechanism one),
/// and how the solvers treat them.
///
/// Detection. A rank-revealing sparse QR (Eigen::SparseQR, column pivoting by norm) of Âᵀ, Â the
/// joint rows' tangent Jacobian A = G T with each row scaled to unit length, in the model's row
/// order: a row whose part orthogonal to the rows before it is below kRedundantRowTolerance is
/// redundant. The later rows are the ones named, so a loop-closing joint (written after the tree
/// joints) carries its loop's redundant rows. A model whose joints form a forest (no loop, no
/// coupling) cannot have dependent rows between joints and is not factored.
///
/// Treatment, the same on every solver path: each redundant row gets the compliance
/// kRedundantRowCompliance relative to its equilibrated diagonal. For rows that are exactly
/// dependent and consistent right-hand sides this is the removal of the rows: their multipliers
/// are zero (round-off over the compliance), the other rows carry the reactions, and the motion is
/// that of the independent rows.
///
/// The rows are found once, at the first factorization of a Workspace, and treated so for its
/// lifetime. Where the rank drops only at an instant (a four-bar's horizontal passage, where the
/// mechanism's mobility jumps) the factorization there fails its pivot test and the step is
/// rejected; the integrator's error control steps over the instant or fails naming the rows.
struct ORTHODYN_EXPORT RedundantRows {
  struct Entry {
    int row;           ///< among all joint rows (Model::joint_row_offset)
    JointIndex joint;  ///< its joint
    int row_of_joint;  ///< 0-based, within the joint
  };
  std::vector<Entry> rows;  ///< ascending
  int num_joint_rows = 0;   ///< of the model, for the report

  bool empty() const { return rows.empty(); }
  /// One paragraph: how many rows, in which joints, and the loop each joint closes (the bodies of
  /// the shortest cycle through the joint), the first kMaxJointsDescribed joints in full.
  std::string Describe(const Model& model) const;
};

/// Below this length of a unit row's part orthogonal to the rows before it, the row is redundant.
/// Round-off leaves about 1e-15 for an exactly dependent row; 1e-9 also catches a configuration
/// within about 1e-9 of a singular one, whose rows would make pivots of order 1e-18 (squared).
inline constexpr double kRedundantRowTolerance = 1e-9;
/// The compliance of a redundant row relative to its equilibrated diagonal: its pivot, 1e-8, is
/// well above the singular-pivot test (1e-14), and the multipliers it leaves in the null space
/// are round-off over 1e-8.
inline constexpr double kRedundantRowCompliance = 1e-8;
/// Describe() names this many joints, then counts the rest.
inline constexpr int kMaxJointsDescribed = 6;

/// The redundant rows of the model's joints at state.x (as the solvers find them at the first
/// factorization of a run).
/// @throws NumericalError as CalcForwardDynamics for a state that cannot be factored otherwise.
ORTHODYN_EXPORT RedundantRows FindRedundantRows(const Model& model, const State& state);

}  // namespace orthodyn
