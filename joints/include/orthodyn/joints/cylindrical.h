#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Cylindrical joint: Jc turns about and slides along the axis u through Jp's origin.
///
/// Rows (4), with (e1, e2) ⊥ u from CalcPerpendicularBasis(u), all in J coordinates:
///   0  dot-1 (R_Jp u)ᵀ (R_Jc e1);
///   1  dot-1 (R_Jp u)ᵀ (R_Jc e2)          (rows 0–1: the axes stay aligned, as in RevoluteJoint);
///   2  point-on-line (R_Jp e1)ᵀ (o_Jc − o_Jp);
///   3  point-on-line (R_Jp e2)ᵀ (o_Jc − o_Jp).
/// Rows 0–1 see only rotations and are independent for every angle (see RevoluteJoint); rows 2–3
/// see a child translation along e1 and e2: the four are independent everywhere on the joint.
///
/// Coordinates (convention table): R_rel = Rot(u, q1), p_rel = q2 u; q1 = the angle (continuous
/// over turns), q2 = uᵀ p_rel; v = q̇ = (uᵀ ω_rel, uᵀ ṗ_rel).
class ORTHODYN_EXPORT CylindricalJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit CylindricalJoint(JointSpec spec);
  std::string_view type_name() const override { return "cylindrical"; }
  int num_positions() const override { return 2; }
  /// q1 is the angle about the axis; q2 the slide along it.
  bool IsAngle(int k) const override { return k == 0; }
  int num_velocities() const override { return 2; }

 private:
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override;
  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override;
  void DoCalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const override;
  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override;
  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override;

  Vec3 e1_, e2_;  // ⊥ axis(), in J coordinates
};

}  // namespace orthodyn
