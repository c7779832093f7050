#pragma once

#include <Eigen/Core>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/solvers/joint_blocks.h"

namespace orthodyn {

class Model;
class JointInputs;

namespace internal {

/// The derivative in x of the constraint forces at fixed multipliers, ∂(G(x)ᵀμ + G_orth(x)ᵀλ)/∂x:
/// per row group the joint's Hessian contraction Σₖ μₖ ∇²Φₖ, and per body the orthonormality
/// term δR ↦ δR Λ_b (the force vec([R Λ_b | 0]) is the gradient of ½ tr(RᵀR Λ_b)). Newton's
/// Jacobian of the dynamics M ẍ = f + Gᵀμ in x. Blocks are sized once; a pass allocates nothing.
class ConstraintHessian {
 public:
  /// Row groups [0, num_groups) of `model` (Model::row_group).
  ConstraintHessian(const Model& model, int num_groups);

  /// Evaluates each group's contraction at the configuration `inputs` is bound to, with μ (one
  /// entry per row, in row order) and the bodies' Λ.
  void Assemble(const JointInputs& inputs, const Eigen::VectorXd& mu,
                const std::vector<Mat3>& Lambda);
  /// out = H v (12 per body).
  void Multiply(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* out);

 private:
  const Model* model_;
  int num_groups_;
  JointBlocks H_;                // per group: (12 nb) square
  std::vector<int> first_slot_;  // per group: its first entry in slot_body_
  std::vector<int> slot_body_;   // per group slot: the body's index, −1 for the world
  std::vector<Mat3> Lambda_;
  Eigen::VectorXd gathered_, product_;  // one group's coordinates, its block times them
};

}  // namespace internal
}  // namespace orthodyn
