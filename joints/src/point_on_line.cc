#include "orthodyn/joints/point_on_line.h"

namespace orthodyn {

PointOnLineJoint::PointOnLineJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "point_on_line", AxisUse::kUsed) {
  Vec3 e1, e2;
  CalcPerpendicularBasis(axis(), &e1, &e2);
  AddRow(primitives::PointInPlane(ParentDirection(e1), p_PJ(), p_CJ()));
  AddRow(primitives::PointInPlane(ParentDirection(e2), p_PJ(), p_CJ()));
}

}  // namespace orthodyn
