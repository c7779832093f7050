#include "orthodyn/joints/prismatic.h"

namespace orthodyn {
namespace {

// The one row of the map (Row: a 1 × 24 block or map), with Δ = o_Jc − o_Jp: in the parent's
// ṙₖ columns (u_P)ₖ Δᵀ − (p_PJ)ₖ nᵀ, in its ȧ columns −nᵀ, in the child's (p_CJ)ₖ nᵀ and nᵀ.
template <typename Row>
void WriteLinearRow(const Vec3& n, const Vec3& u_P, const Vec3& delta, const Vec3& p_PJ,
                    const Vec3& p_CJ, Row&& row) {
  for (int k = 0; k < 3; ++k) {
    row.template segment<3>(3 * k) = (u_P(k) * delta - p_PJ(k) * n).transpose();
    row.template segment<3>(kBodyCoords + 3 * k) = p_CJ(k) * n.transpose();
  }
  row.template segment<3>(9) = -n.transpose();
  row.template segment<3>(kBodyCoords + 9) = n.transpose();
}

}  // namespace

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

// The map and bias are FramedJoint's uᵀ CalcRelativeLinearVelocityMap and uᵀ
// CalcRelativeLinearVelocityBias, written for the one row: uᵀ R_Jpᵀ = nᵀ with n = R_P u_P, u_P =
// R_PJ u, and uᵀ R_PJᵀ eₖ = (u_P)ₖ, so no 3 × 24 intermediate.
void PrismaticJoint::DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const {
  const auto X_P = in.X(0);
  const Vec3 u_P = R_PJ() * axis();
  const Vec3 n = X_P.leftCols<3>() * u_P;
  const Vec3 delta = primitives::Point(in.X(1), p_CJ()) - primitives::Point(X_P, p_PJ());
  if (V.outerStride() == 1) {  // a contiguous row (a 1 × 24 matrix): fixed-size stores
    WriteLinearRow(n, u_P, delta, p_PJ(), p_CJ(),
                   Eigen::Map<Eigen::Matrix<double, 1, 2 * kBodyCoords>>(V.data()));
  } else {
    WriteLinearRow(n, u_P, delta, p_PJ(), p_CJ(), V.row(0));
  }
}

void PrismaticJoint::DoCalcVelocityMapBias(const JointInput& in,
                                           Eigen::Ref<Eigen::VectorXd> bias) const {
  // 2 (Ṙ_Jp u)ᵀ Δ̇ with Ṙ_Jp = Ṙ_P R_PJ.
  const Vec3 ndot = in.Xdot(0).leftCols<3>() * (R_PJ() * axis());
  const Vec3 delta_dot =
      primitives::Point(in.Xdot(1), p_CJ()) - primitives::Point(in.Xdot(0), p_PJ());
  bias(0) = 2.0 * ndot.dot(delta_dot);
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
