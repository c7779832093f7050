#include "orthodyn/joints/universal.h"

#include <cmath>

#include "orthodyn/core/math.h"

namespace orthodyn {

UniversalJoint::UniversalJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "universal", AxisUse::kIgnored) {
  AddPointCoincidence();
  AddRow(primitives::Dot1(ParentDirection(Vec3::UnitX()), ChildDirection(Vec3::UnitY())));
}

void UniversalJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  // Rot(x, q1) Rot(y, q2) = [c2 0 s2; s1 s2 c1 −s1 c2; −c1 s2 s1 c1 c2].
  const Mat3 R = CalcRelativeRotation(in);
  q(0) = std::atan2(R(2, 1), R(1, 1));
  q(1) = std::atan2(R(0, 2), R(0, 0));
}

void UniversalJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap W;
  CalcRelativeAngularVelocityMap(in, Axes::kParentJoint, &W);
  V.row(0) = W.row(0);  // e_xᵀ ω_rel
  CalcRelativeAngularVelocityMap(in, Axes::kChildJoint, &W);
  V.row(1) = W.row(1);  // e_yᵀ R_Jcᵀ Δω
}

void UniversalJoint::DoCalcVelocityMapBias(const JointInput& in,
                                           Eigen::Ref<Eigen::VectorXd> bias) const {
  bias(0) = CalcRelativeAngularVelocityBias(in, Axes::kParentJoint)(0);
  bias(1) = CalcRelativeAngularVelocityBias(in, Axes::kChildJoint)(1);
}

void UniversalJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>() = ExpSkew(q(0) * Vec3::UnitX()) * ExpSkew(q(1) * Vec3::UnitY());
  X_JpJc->col(3).setZero();
}

void UniversalJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                                            Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                            Vec3* pdot_rel) const {
  if (omega_rel != nullptr) {
    *omega_rel = v(0) * Vec3::UnitX() + v(1) * (ExpSkew(q(0) * Vec3::UnitX()) * Vec3::UnitY());
  }
  if (pdot_rel != nullptr) pdot_rel->setZero();
}

}  // namespace orthodyn
