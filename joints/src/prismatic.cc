#include "orthodyn/joints/prismatic.h"

namespace orthodyn {

PrismaticJoint::PrismaticJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "prismatic", AxisUse::kUsed) {
  Vec3 e1, e2;
  CalcPerpendicularBasis(axis(), &e1, &e2);
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e1)));
  AddRow(primitives::Dot1(ParentDirection(axis()), ChildDirection(e2)));
  AddRow(primitives::Dot1(ParentDirection(e1), ChildDirection(e2)));
  AddRow(primitives::PointInPlane(ParentDirection(e1), p_PJ(), p_CJ()));
  AddRow(primitives::PointInPlane(ParentDirection(e2), p_PJ(), p_CJ()));
}

void PrismaticJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  q(0) = axis().dot(CalcRelativePosition(in));
}

void PrismaticJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap P;
  CalcRelativeLinearVelocityMap(in, &P);
  V.row(0) = axis().transpose() * P;
}

void PrismaticJoint::DoCalcVelocityMapBias(const JointInput& in,
                                           Eigen::Ref<Eigen::VectorXd> bias) const {
  bias(0) = axis().dot(CalcRelativeLinearVelocityBias(in));
}

void PrismaticJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>().setIdentity();
  X_JpJc->col(3) = q(0) * axis();
}

void PrismaticJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                            Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                            Vec3* pdot_rel) const {
  if (omega_rel != nullptr) omega_rel->setZero();
  if (pdot_rel != nullptr) *pdot_rel = v(0) * axis();
}

}  // namespace orthodyn
