#include "orthodyn/joints/revolute.h"

#include <cmath>

#include "orthodyn/core/math.h"

namespace orthodyn {
namespace {

// CalcWorldAngularVelocity, ½ Σₖ rₖ × ṙₖ, inline on a body's 12 numbers.
Vec3 AngularVelocity(const double* x, const double* xdot) {
  using V3 = Eigen::Map<const Vec3>;
  return 0.5 *
         (V3(x).cross(V3(xdot)) + V3(x + 3).cross(V3(xdot + 3)) + V3(x + 6).cross(V3(xdot + 6)));
}

// The one row of the map: ½ (n × rₖ)ᵀ of the child's rₖ, −½ (n × rₖ)ᵀ of the parent's, and zeros
// for ȧ. Row is a 1 × 24 block or map.
template <typename Row>
void WriteAngularRow(const Vec3& n, const JointInput& in, Row&& row) {
  const auto X_P = in.X(0);
  const auto X_C = in.X(1);
  for (int k = 0; k < 3; ++k) {
    row.template segment<3>(3 * k) = -0.5 * n.cross(X_P.col(k)).transpose();
    row.template segment<3>(kBodyCoords + 3 * k) = 0.5 * n.cross(X_C.col(k)).transpose();
  }
  row.template segment<3>(9).setZero();  // ω does not depend on ȧ
  row.template segment<3>(kBodyCoords + 9).setZero();
}

}  // namespace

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

// The map and bias are FramedJoint's uᵀ CalcRelativeAngularVelocityMap and uᵀ
// CalcRelativeAngularVelocityBias, written for the one row: uᵀ R_Jpᵀ = nᵀ with n = R_P R_PJ u (the
// axis in the world), and nᵀ ½ j(rₖ) = ½ (n × rₖ)ᵀ, so no 3 × 24 intermediate.
void RevoluteJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  const Vec3 n = in.X(0).leftCols<3>() * (R_PJ() * axis());
  if (V.outerStride() == 1) {  // a contiguous row (a 1 × 24 matrix): fixed-size stores
    WriteAngularRow(n, in, Eigen::Map<Eigen::Matrix<double, 1, 2 * kBodyCoords>>(V.data()));
  } else {
    WriteAngularRow(n, in, V.row(0));
  }
}

void RevoluteJoint::DoCalcVelocityMapBias(const JointInput& in,
                                          Eigen::Ref<Eigen::VectorXd> bias) const {
  // (Ṙ_Jp u)ᵀ Δω with Ṙ_Jp = Ṙ_P R_PJ.
  const Vec3 ndot = in.Xdot(0).leftCols<3>() * (R_PJ() * axis());
  bias(0) = ndot.dot(AngularVelocity(in.x[1], in.xdot[1]) - AngularVelocity(in.x[0], in.xdot[0]));
}

void RevoluteJoint::DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const {
  // Rodrigues for the unit u, exp(q j(u)) = I + sin q j(u) + (1 − cos q)(u uᵀ − I), with one
  // sin/cos pair of q/2: 1 − cos q = 2 sin²(q/2) has no cancellation near q = 0. Equal to
  // ExpSkew(q u) to round-off.
  const Vec3& u = axis();
  const double s = std::sin(0.5 * q(0));
  const double c = std::cos(0.5 * q(0));
  const double sin_q = 2.0 * s * c;
  const double versine = 2.0 * s * s;  // 1 − cos q
  auto R = X_JpJc->leftCols<3>();
  R.noalias() = versine * (u * u.transpose());
  R.diagonal().array() += 1.0 - versine;
  R(0, 1) -= sin_q * u.z();
  R(1, 0) += sin_q * u.z();
  R(0, 2) += sin_q * u.y();
  R(2, 0) -= sin_q * u.y();
  R(1, 2) -= sin_q * u.x();
  R(2, 1) += sin_q * u.x();
  X_JpJc->col(3).setZero();
}

void RevoluteJoint::DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd>,
                                           Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                                           Vec3* pdot_rel) const {
  if (omega_rel != nullptr) *omega_rel = v(0) * axis();
  if (pdot_rel != nullptr) pdot_rel->setZero();
}

}  // namespace orthodyn
