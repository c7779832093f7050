#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Revolute (hinge) joint, also registered as "continuous": Jc turns about the axis u it shares
/// with Jp, and the two origins coincide.
///
/// Rows (5), with (e1, e2) ⊥ u from CalcPerpendicularBasis(u), all in J coordinates:
///   0–2  point coincidence o_Jp = o_Jc;
///   3    dot-1 (R_Jp u)ᵀ (R_Jc e1);
///   4    dot-1 (R_Jp u)ᵀ (R_Jc e2).
/// The dot-1 rows are independent at every configuration the joint allows: at R_rel = Rot(u, q),
/// a small rotation δθ of the child changes row k by δθ · ((R_Jc eₖ) × (R_Jp u)), and since R_Jc
/// e1, R_Jc e2 stay an orthonormal pair ⊥ R_Jp u, these two directions are orthonormal for every q.
///
/// Coordinates (convention table, core/joint.h): R_rel = Rot(u, q), p_rel = 0; q = the angle
/// (CalcRotationAngle, continuous over turns through Joint::CalcPositions); v = q̇ = uᵀ ω_rel.
class ORTHODYN_EXPORT RevoluteJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit RevoluteJoint(JointSpec spec);
  /// "continuous" when the spec's type is "continuous", else "revolute".
  std::string_view type_name() const override;
  int num_positions() const override { return 1; }
  /// q is the angle about the axis.
  bool IsAngle(int) const override { return true; }
  int num_velocities() const override { return 1; }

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
