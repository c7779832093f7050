#pragma once

#include <Eigen/Core>
#include <vector>

#include "orthodyn/core/joint.h"
#include "orthodyn/export.h"

namespace orthodyn {

class Model;

/// The JointInput of every row group of a model (its joints, and with `num_groups` above
/// num_joints() its compliant groups: Model::row_group), pointing into a given x and ẋ (the
/// world's entries point at the constant [I | 0] and 0). Sized once; Bind() only rewrites pointers.
class ORTHODYN_EXPORT JointInputs {
 public:
  /// num_groups < 0: the joints.
  explicit JointInputs(const Model& model, int num_groups = -1);
  /// @pre x (and xdot and reference_positions, unless null) outlive every use of input().
  /// reference_positions: State::reference_positions, so that joints read continuous angles
  /// (null or empty: angles in their charts).
  void Bind(const Eigen::VectorXd& x, const Eigen::VectorXd* xdot, double t,
            const Eigen::VectorXd* reference_positions = nullptr);
  const JointInput& input(int joint) const { return inputs_[static_cast<size_t>(joint)]; }
  int num_groups() const { return static_cast<int>(inputs_.size()); }

 private:
  const Model* model_;
  std::vector<const double*> x_ptrs_, xdot_ptrs_;
  std::vector<size_t> offsets_;
  std::vector<int> slot_body_;  // per group slot: its body's index, −1 for the world
  std::vector<JointInput> inputs_;
};

/// Φ of every row group of `inputs` (the joints, then any compliant groups' g), stacked in row
/// order.
ORTHODYN_EXPORT void CalcJointResiduals(const Model& model, const JointInputs& inputs,
                                        Eigen::Ref<Eigen::VectorXd> phi);
/// The same for row groups [first_group, end_group) only, into their rows of phi.
ORTHODYN_EXPORT void CalcRowGroupResiduals(const Model& model, const JointInputs& inputs,
                                           int first_group, int end_group,
                                           Eigen::Ref<Eigen::VectorXd> phi);
/// The orthonormality residual r_kᵀ r_l − δ_kl (k ≤ l, order 00 01 02 11 12 22) of every body.
ORTHODYN_EXPORT void CalcOrthonormalityResiduals(const Eigen::VectorXd& x,
                                                 Eigen::Ref<Eigen::VectorXd> phi);

}  // namespace orthodyn
