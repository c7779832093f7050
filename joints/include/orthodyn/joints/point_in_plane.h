#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Point-in-plane joint: the child's J origin stays in the plane through the parent's J origin
/// with normal u (fixed in Jp); rotations and in-plane motions are free.
///
/// Rows (1): (R_Jp u)ᵀ (o_Jc − o_Jp); a child translation along u changes it: never degenerate.
///
/// Coordinates: none (nq = nv = 0).
class ORTHODYN_EXPORT PointInPlaneJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit PointInPlaneJoint(JointSpec spec);
  std::string_view type_name() const override { return "point_in_plane"; }
};

}  // namespace orthodyn
