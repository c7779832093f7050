#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Prismatic (slider) joint: Jc keeps Jp's orientation and its origin slides along the axis u
/// through Jp's origin.
///
/// Rows (5), with (e1, e2) ⊥ u from CalcPerpendicularBasis(u), all in J coordinates:
///   0  dot-1 (R_Jp u)ᵀ (R_Jc e1);
///   1  dot-1 (R_Jp u)ᵀ (R_Jc e2);
///   2  dot-1 (R_Jp e1)ᵀ (R_Jc e2)          (rows 0–2: no relative rotation);
///   3  point-on-line (R_Jp e1)ᵀ (o_Jc − o_Jp);
///   4  point-on-line (R_Jp e2)ᵀ (o_Jc − o_Jp).
/// At R_rel = I a small child rotation δθ changes rows 0–2 by δθ · (e1 × u, e2 × u, e2 × e1) in Jp
/// axes = δθ · (−e2, e1, −u): independent; rows 3–4 are the only ones that see a translation of the
/// child, and they see it along e1 and e2: independent of the others and of each other.
///
/// Coordinates (convention table): R_rel = I, p_rel = q u; q = uᵀ p_rel; v = q̇ = uᵀ ṗ_rel.
class ORTHODYN_EXPORT PrismaticJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit PrismaticJoint(JointSpec spec);
  std::string_view type_name() const override { return "prismatic"; }
  int num_positions() const override { return 1; }
  int num_velocities() const override { return 1; }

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
