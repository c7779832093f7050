#include "orthodyn/joints/spherical.h"

#include <fmt/format.h>

#include "orthodyn/core/error.h"
#include "orthodyn/joints/primitives.h"

namespace orthodyn {

SphericalJoint::SphericalJoint(JointSpec spec) : Joint(std::move(spec)) {
  if (bodies().size() != 2) {
    throw ModelError(fmt::format("SphericalJoint(): joint '{}': expected 2 bodies (parent, child), "
                                 "got {}",
                                 name(), bodies().size()));
  }
  if (!this->spec().X_PJ.allFinite() || !this->spec().X_CJ.allFinite()) {
    throw ModelError(fmt::format("SphericalJoint(): joint '{}': joint frame is not finite", name()));
  }
  p_P_ = this->spec().X_PJ.col(3);
  p_C_ = this->spec().X_CJ.col(3);
}

void SphericalJoint::DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const {
  phi = primitives::Point(in.X(0), p_P_) - primitives::Point(in.X(1), p_C_);
}

void SphericalJoint::DoCalcJacobian(const JointInput&, Eigen::Ref<Eigen::MatrixXd> G) const {
  primitives::PointJacobian(p_P_, 1.0, G.leftCols<kBodyCoords>());
  primitives::PointJacobian(p_C_, -1.0, G.rightCols<kBodyCoords>());
}

void SphericalJoint::DoCalcGamma(const JointInput&, Eigen::Ref<Eigen::VectorXd> gamma) const {
  gamma.setZero();
}

void SphericalJoint::DoAddHessianContraction(const JointInput&, Eigen::Ref<const Eigen::VectorXd>,
                                             Eigen::Ref<Eigen::MatrixXd>) const {}

}  // namespace orthodyn
