#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Distance joint: a massless rod of length L between the origins of Jp and Jc, free to turn at
/// both ends.
///
/// Rows (1): Φ = ‖o_Jc − o_Jp‖² − L² (the squared form keeps the row a polynomial of degree 2, with
/// a constant Hessian, and smooth where a norm would not be). Its gradient 2 (o_Jc − o_Jp)ᵀ ∂o/∂x
/// vanishes only where the two origins meet, which L > 0 keeps off the joint's configurations.
///
/// L is spec.attributes["length"] (a decimal number, as in a scene file). Without that attribute,
/// L = ‖p_PJ − p_CJ‖, the distance between the two J origins when both bodies are at the reference
/// pose X = [I | 0]: a spec written with both points in one common frame, as a scene drawn in its
/// reference configuration gives them, needs no length. The axis and the frame rotations are not
/// used (the rotations are still validated).
///
/// Coordinates: none (nq = nv = 0).
class ORTHODYN_EXPORT DistanceJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec (see FramedJoint), a "length" that is
  ///   not a number, or L ≤ 0 or not finite.
  explicit DistanceJoint(JointSpec spec);
  std::string_view type_name() const override { return "distance"; }
  /// L.
  double length() const { return length_; }

 private:
  double length_ = 0.0;
};

}  // namespace orthodyn
