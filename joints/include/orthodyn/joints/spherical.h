#pragma once

#include "orthodyn/core/joint.h"
#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Ball joint: the origin of J on the parent coincides with the origin of J on the child.
///
/// Rows (3): Φ = X_P p̃_PJ − X_C p̃_CJ (point coincidence, linear in x, so γ = 0 and the Hessian
/// vanishes). spec.axis is ignored.
///
/// Coordinates (convention table, core/joint.h): q = the rotation vector of R_rel = exp(j(q)),
/// |q| ≤ π (read back through a unit quaternion, so accurate at every angle); v = R_relᵀ ω_rel, the
/// relative angular velocity in Jc axes, read as R_Jcᵀ (ω_C − ω_P). v ≠ q̇: on the joint's motions
/// v = J_r(q) q̇ with J_r the right Jacobian of exp.
class ORTHODYN_EXPORT SphericalJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec (see FramedJoint).
  explicit SphericalJoint(JointSpec spec);
  std::string_view type_name() const override { return "spherical"; }
  int num_positions() const override { return 3; }
  /// v is the relative angular velocity, not the rate of the rotation vector q.
  bool velocities_are_position_rates() const override { return false; }
  int num_velocities() const override { return 3; }

 private:
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override;
  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override;
  void DoCalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const override;
  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override;
  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override;
};

}  // namespace orthodyn
