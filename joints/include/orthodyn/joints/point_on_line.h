#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Point-on-line joint: the child's J origin stays on the line through the parent's J origin along
/// the axis u (fixed in Jp); rotations are free.
///
/// Rows (2), with (e1, e2) ⊥ u from CalcPerpendicularBasis(u):
///   0  (R_Jp e1)ᵀ (o_Jc − o_Jp);
///   1  (R_Jp e2)ᵀ (o_Jc − o_Jp).
/// A child translation changes them along the orthonormal e1, e2: independent everywhere.
///
/// Coordinates: none (nq = nv = 0).
class ORTHODYN_EXPORT PointOnLineJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit PointOnLineJoint(JointSpec spec);
  std::string_view type_name() const override { return "point_on_line"; }
};

}  // namespace orthodyn
