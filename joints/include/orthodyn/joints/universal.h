#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Universal (Hooke / Cardan) joint: the origins coincide, and J's x axis on the parent stays
/// perpendicular to J's y axis on the child; the cross turns about Jp's x, then the child about
/// the cross's y. spec.axis is ignored.
///
/// Rows (4):
///   0–2  point coincidence o_Jp = o_Jc;
///   3    dot-1 (R_Jp e_x)ᵀ (R_Jc e_y).
/// Row 3 is independent of the point rows (it sees only rotations) and never degenerates: a small
/// child rotation δθ changes it by δθ · ((R_Jc e_y) × (R_Jp e_x)), a unit vector since the two axes
/// stay perpendicular.
///
/// Coordinates (convention table): R_rel = Rot(e_x, q1) Rot(e_y, q2), p_rel = 0;
///   q1 = atan2(R_rel(2,1), R_rel(1,1)), q2 = atan2(R_rel(0,2), R_rel(0,0)), both continuous over
///   turns (the entries s1, c1 and s2, c2 of the product, exact for every (q1, q2)); v = q̇: with
///   ω_rel = e_x q̇1 + Rot(e_x, q1) e_y q̇2 and Rot(e_x, q1) e_y = R_rel e_y ⊥ e_x, v1 = e_xᵀ ω_rel
///   (read in Jp axes) and v2 = e_yᵀ R_relᵀ ω_rel (read in Jc axes, R_Jcᵀ Δω).
class ORTHODYN_EXPORT UniversalJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec (see FramedJoint).
  explicit UniversalJoint(JointSpec spec);
  std::string_view type_name() const override { return "universal"; }
  int num_positions() const override { return 2; }
  /// Both are angles, about J's x axis and the child's y axis.
  bool IsAngle(int) const override { return true; }
  int num_velocities() const override { return 2; }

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
