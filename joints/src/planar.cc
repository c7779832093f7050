#include "orthodyn/joints/planar.h"

#include "orthodyn/core/math.h"

namespace orthodyn {

PlanarJoint::PlanarJoint(JointSpec spec) : FramedJoint(std::move(spec), "planar", AxisUse::kUsed) {
  CalcPerpendicularBasis(axis(), &e1_, &e2_);
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e1_)));
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e2_)));
  AddRow(primitives::PointInPlane(ParentDirection(axis()), p_PJ(), p_CJ()));
}

void PlanarJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  const Vec3 p_rel = CalcRelativePosition(in);
  q(0) = e1_.dot(p_rel);
  q(1) = e2_.dot(p_rel);
  q(2) = CalcRotationAngle(CalcRelativeRotation(in), e1_, e2_);
}

void PlanarJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap M;
  CalcRelativeLinearVelocityMap(in, &M);
  V.row(0) = e1_.transpose() * M;
  V.row(1) = e2_.transpose() * M;
  CalcRelativeAngularVelocityMap(in, Axes::kParentJoint, &M);
  V.row(2) = axis().transpose() * M;
}

void PlanarJoint::DoCalcVelocityMapBias(const JointInput& in,
                                        Eigen::Ref<Eigen::VectorXd> bias) const {
  const Vec3 b = CalcRelativeLinearVelocityBias(in);
  bias(0) = e1_.dot(b);
  bias(1) = e2_.dot(b);
  bias(2) = axis().dot(CalcRelativeAngularVelocityBias(in, Axes::kParentJoint));
}

void PlanarJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>() = ExpSkew(q(2) * axis());
  X_JpJc->col(3) = q(0) * e1_ + q(1) * e2_;
}

void PlanarJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                         Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                         Vec3* pdot_rel) const {
  if (omega_rel != nullptr) *omega_rel = v(2) * axis();
  if (pdot_rel != nullptr) *pdot_rel = v(0) * e1_ + v(1) * e2_;
}

}  // namespace orthodyn
