#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Weld joint, also registered as "fixed": Jc coincides with Jp. spec.axis is ignored (URDF fixed
/// joints carry a zero axis).
///
/// Rows (6), with e_x, e_y, e_z J's axes:
///   0–2  point coincidence o_Jp = o_Jc;
///   3    dot-1 (R_Jp e_z)ᵀ (R_Jc e_x);
///   4    dot-1 (R_Jp e_z)ᵀ (R_Jc e_y);
///   5    dot-1 (R_Jp e_x)ᵀ (R_Jc e_y).
/// At R_rel = I a small child rotation δθ changes rows 3–5 by δθ · (e_x × e_z, e_y × e_z,
/// e_y × e_x) = δθ · (−e_y, e_x, −e_z) in Jp axes: independent, and blind to translations.
///
/// Coordinates: none (nq = nv = 0); CalcRelativePose gives [I | 0] and CalcRelativeVelocity zeros,
/// so that a tree can place a welded child like any other.
class ORTHODYN_EXPORT WeldJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec (see FramedJoint).
  explicit WeldJoint(JointSpec spec);
  /// "fixed" when the spec's type is "fixed", else "weld".
  std::string_view type_name() const override;
  /// True: no coordinates, but a child placed at [I | 0] in Jp, so the weld can be a tree joint.
  bool defines_relative_pose() const override { return true; }

 private:
  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override;
  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override;
};

}  // namespace orthodyn
