#include "orthodyn/joints/cylindrical.h"

#include "orthodyn/core/math.h"

namespace orthodyn {

CylindricalJoint::CylindricalJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "cylindrical", AxisUse::kUsed) {
  CalcPerpendicularBasis(axis(), &e1_, &e2_);
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e1_)));
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e2_)));
  AddRow(primitives::PointInPlane(ParentDirection(e1_), p_PJ(), p_CJ()));
  AddRow(primitives::PointInPlane(ParentDirection(e2_), p_PJ(), p_CJ()));
}

void CylindricalJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  q(0) = CalcRotationAngle(CalcRelativeRotation(in), e1_, e2_);
  q(1) = axis().dot(CalcRelativePosition(in));
}

void CylindricalJoint::DoCalcVelocityMap(const JointInput& in,
                                         Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap M;
  CalcRelativeAngularVelocityMap(in, Axes::kParentJoint, &M);
  V.row(0) = axis().transpose() * M;
  CalcRelativeLinearVelocityMap(in, &M);
  V.row(1) = axis().transpose() * M;
}

void CylindricalJoint::DoCalcVelocityMapBias(const JointInput& in,
                                             Eigen::Ref<Eigen::VectorXd> bias) const {
  bias(0) = axis().dot(CalcRelativeAngularVelocityBias(in, Axes::kParentJoint));
  bias(1) = axis().dot(CalcRelativeLinearVelocityBias(in));
}

void CylindricalJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q,
                                          Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>() = ExpSkew(q(0) * axis());
  X_JpJc->col(3) = q(1) * axis();
}

void CylindricalJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                              Vec3* pdot_rel) const {
  if (omega_rel != nullptr) *omega_rel = v(0) * axis();
  if (pdot_rel != nullptr) *pdot_rel = v(1) * axis();
}

}  // namespace orthodyn
