#include "orthodyn/joints/primitives.h"

namespace orthodyn::primitives {

void PointJacobian(const Vec3& p, double sign, Eigen::Ref<Eigen::MatrixXd> G) {
  for (int k = 0; k < 3; ++k) {
    G.block<3, 3>(0, 3 * k) = (sign * p(k)) * Mat3::Identity();
  }
  G.block<3, 3>(0, 9) = sign * Mat3::Identity();
}

}  // namespace orthodyn::primitives
