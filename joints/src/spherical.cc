#include "orthodyn/joints/spherical.h"

#include <Eigen/Geometry>

#include "orthodyn/core/math.h"

namespace orthodyn {

SphericalJoint::SphericalJoint(JointSpec spec)
    : FramedJoint(std::move(spec), "spherical", AxisUse::kIgnored) {
  AddPointCoincidence();
}

void SphericalJoint::DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const {
  // The rotation vector through a unit quaternion: Shepperd's method and 2 atan2(|v|, |w|) keep
  // full accuracy near 0 and near π, where acos((tr R − 1)/2) loses digits.
  Eigen::Quaterniond quaternion(CalcRelativeRotation(in));
  quaternion.normalize();
  const Eigen::AngleAxisd angle_axis(quaternion);  // angle ∈ [0, π]
  q = angle_axis.angle() * angle_axis.axis();
}

void SphericalJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  PairVelocityMap W;
  CalcRelativeAngularVelocityMap(in, Axes::kChildJoint, &W);
  V = W;
}

void SphericalJoint::DoCalcVelocityMapBias(const JointInput& in,
                                           Eigen::Ref<Eigen::VectorXd> bias) const {
  bias = CalcRelativeAngularVelocityBias(in, Axes::kChildJoint);
}

void SphericalJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  X_JpJc->leftCols<3>() = ExpSkew(q.head<3>());
  X_JpJc->col(3).setZero();
}

void SphericalJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                                            Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                            Vec3* pdot_rel) const {
  // v is in Jc axes: ω_rel = R_rel v.
  if (omega_rel != nullptr) *omega_rel = ExpSkew(q.head<3>()) * v.head<3>();
  if (pdot_rel != nullptr) pdot_rel->setZero();
}

}  // namespace orthodyn
