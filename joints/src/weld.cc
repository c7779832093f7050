#include "orthodyn/joints/weld.h"

namespace orthodyn {

WeldJoint::WeldJoint(JointSpec spec) : FramedJoint(std::move(spec), "weld", AxisUse::kIgnored) {
  AddPointCoincidence();
  AddRow(primitives::Dot1(ParentDirection(Vec3::UnitZ()), ChildDirection(Vec3::UnitX())));
  AddRow(primitives::Dot1(ParentDirection(Vec3::UnitZ()), ChildDirection(Vec3::UnitY())));
  AddRow(primitives::Dot1(ParentDirection(Vec3::UnitX()), ChildDirection(Vec3::UnitY())));
}

std::string_view WeldJoint::type_name() const { return spec().type == "fixed" ? "fixed" : "weld"; }

void WeldJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd>, Mat34* X_JpJc) const {
  X_JpJc->setIdentity();  // [I | 0]
}

void WeldJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                       Eigen::Ref<const Eigen::VectorXd>, Vec3* omega_rel,
                                       Vec3* pdot_rel) const {
  if (omega_rel != nullptr) omega_rel->setZero();
  if (pdot_rel != nullptr) pdot_rel->setZero();
}

}  // namespace orthodyn
