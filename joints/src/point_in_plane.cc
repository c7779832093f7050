#include "orthodyn/joints/point_in_plane.h"

namespace orthodyn {

PointInPlaneJoint::PointInPlaneJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "point_in_plane", AxisUse::kUsed) {
  AddRow(primitives::PointInPlane(ParentDirection(axis()), p_PJ(), p_CJ()));
}

}  // namespace orthodyn
