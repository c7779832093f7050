#include "orthodyn/joints/revolute.h"

#include "orthodyn/core/math.h"

namespace orthodyn {

RevoluteJoint::RevoluteJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "revolute", AxisUse::kUsed) {
  CalcPerpendicularBasis(axis(), &e1_, &e2_);
  AddPointCoincidence();
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e1_)));
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e2_)));
}

std::string_view RevoluteJoint::type_name() const {
  return spec().type == "continuous" ? "continuous" : "revolute";
}

void RevoluteJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  q(0) = CalcRotationAngle(CalcRelativeRotation(in), e1_, e2_);
}

void RevoluteJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap W;
  CalcRelativeAngularVelocityMap(in, Axes::kParentJoint, &W);
  V.row(0) = axis().transpose() * W;
}

void RevoluteJoint::DoCalcVelocityMapBias(const JointInput& in,
                                          Eigen::Ref<Eigen::VectorXd> bias) const {
  bias(0) = axis().dot(CalcRelativeAngularVelocityBias(in, Axes::kParentJoint));
}

void RevoluteJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>() = ExpSkew(q(0) * axis());
  X_JpJc->col(3).setZero();
}

void RevoluteJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                           Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                           Vec3* pdot_rel) const {
  if (omega_rel != nullptr) *omega_rel = v(0) * axis();
  if (pdot_rel != nullptr) pdot_rel->setZero();
}

}  // namespace orthodyn
