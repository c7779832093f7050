#pragma once

#include "orthodyn/core/joint.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// Ball joint: the origin of J on the parent coincides with the origin of J on the child.
/// Φ = X_P p̃_PJ − X_C p̃_CJ (3 rows, linear in x, so γ = 0 and the Hessian vanishes).
class ORTHODYN_EXPORT SphericalJoint final : public Joint {
 public:
  /// @throws ModelError naming the joint unless spec.bodies holds exactly two bodies.
  explicit SphericalJoint(JointSpec spec);
  std::string_view type_name() const override { return "spherical"; }
  int num_rows() const override { return 3; }
  bool is_quadratic() const override { return true; }

 private:
  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override;
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override;
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override;
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override;

  Vec3 p_P_;  // joint origin in parent coordinates
  Vec3 p_C_;  // joint origin in child coordinates
};

}  // namespace orthodyn
