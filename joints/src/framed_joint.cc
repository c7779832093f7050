#include "orthodyn/joints/framed_joint.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "orthodyn/core/error.h"
#include "orthodyn/core/math.h"

namespace orthodyn {

namespace {

// Limits of the spec checks (documented on the constructor).
constexpr double kMaxOrthonormalityError = 1e-9;
constexpr double kMinAxisNorm = 1e-12;

std::string FormatVec3(const Vec3& v) { return fmt::format("({}, {}, {})", v.x(), v.y(), v.z()); }

}  // namespace

Vec3 CalcWorldAngularVelocity(const Eigen::Ref<const Mat34>& X,
                              const Eigen::Ref<const Mat34>& Xdot) {
  // vee(skew(Ṙ Rᵀ)) with Ṙ Rᵀ = Σₖ ṙₖ rₖᵀ and vee(skew(b aᵀ)) = ½ a × b.
  return 0.5 *
         (X.col(0).cross(Xdot.col(0)) + X.col(1).cross(Xdot.col(1)) + X.col(2).cross(Xdot.col(2)));
}

Eigen::Matrix<double, 3, kBodyCoords> CalcWorldAngularVelocityMap(
    const Eigen::Ref<const Mat34>& X) {
  Eigen::Matrix<double, 3, kBodyCoords> Omega;
  for (int k = 0; k < 3; ++k) Omega.block<3, 3>(0, 3 * k) = 0.5 * Skew(X.col(k));
  Omega.block<3, 3>(0, 9).setZero();  // ω does not depend on ȧ
  return Omega;
}

void CalcPerpendicularBasis(const Vec3& n, Vec3* e1, Vec3* e2) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(n(i)) < std::abs(n(k))) k = i;  // strict: the first index wins ties
  }
  // |n_k| ≤ 1/√3 for a unit n, so e_k − n_k n has norm ≥ √(2/3): no cancellation.
  *e1 = (Vec3::Unit(k) - n(k) * n).normalized();
  *e2 = n.cross(*e1);
}

double CalcRotationAngle(const Mat3& R_rel, const Vec3& e1, const Vec3& e2) {
  // Rot(n, q) e1 = cos q e1 + sin q e2.
  const Vec3 Re1 = R_rel * e1;
  return std::atan2(e2.dot(Re1), e1.dot(Re1));
}

FramedJoint::FramedJoint(JointSpec spec, std::string_view type, AxisUse axis_use)
    : Joint(std::move(spec)), type_(type) {
  const JointSpec& s = this->spec();
  if (s.bodies.size() != 2) {
    ThrowSpecError(
        fmt::format("expected exactly 2 bodies (parent, child), got {}", s.bodies.size()));
  }
  // The frames: finite, and their left 3 × 3 blocks proper rotations, since every row and every
  // joint coordinate assumes R_PJ, R_CJ map J's axes onto orthonormal body directions.
  const std::pair<const char*, const Mat34*> frames[] = {{"X_PJ", &s.X_PJ}, {"X_CJ", &s.X_CJ}};
  for (const auto& [what, X] : frames) {
    if (!X->allFinite()) ThrowSpecError(fmt::format("{} is not finite", what));
    const Mat3 R = X->leftCols<3>();
    const double error = OrthonormalityError(R);
    if (error > kMaxOrthonormalityError) {
      ThrowSpecError(fmt::format(
          "the rotation of {} (its left 3x3 block) is not orthonormal: max |R^T R - I| = {:.3g} > "
          "{:g}",
          what, error, kMaxOrthonormalityError));
    }
    const double det = R.determinant();
    if (det <= 0.0) {
      ThrowSpecError(fmt::format(
          "the left 3x3 block of {} is not a rotation: det = {:g} <= 0 (a reflection)", what, det));
    }
  }
  R_PJ_ = s.X_PJ.leftCols<3>();
  p_PJ_ = s.X_PJ.col(3);
  R_CJ_ = s.X_CJ.leftCols<3>();
  p_CJ_ = s.X_CJ.col(3);

  axis_ = Vec3::UnitZ();
  if (axis_use == AxisUse::kUsed) {
    if (!s.axis.allFinite()) {
      ThrowSpecError(fmt::format(
          "non-finite or zero axis {}: expected a finite, non-zero direction in J coordinates",
          FormatVec3(s.axis)));
    }
    const double norm = s.axis.norm();
    if (norm < kMinAxisNorm) {
      ThrowSpecError(fmt::format(
          "zero axis {}: norm {:g} < {:g}; expected a non-zero direction in J coordinates",
          FormatVec3(s.axis), norm, kMinAxisNorm));
    }
    axis_ = s.axis / norm;
  }
}

std::string FramedJoint::Label() const { return spec().Label(); }

void FramedJoint::ThrowSpecError(const std::string& what) const {
  throw ModelError(fmt::format("{} ({}): {}", Label(), type_, what));
}

void FramedJoint::AddPointCoincidence() { point_rows_ = true; }

void FramedJoint::AddRow(const primitives::BilinearRow& row) { rows_.push_back(row); }

int FramedJoint::num_rows() const { return (point_rows_ ? 3 : 0) + static_cast<int>(rows_.size()); }

FramedJoint::Frames FramedJoint::CalcFrames(const JointInput& in) const {
  const auto X_P = in.X(0);
  const auto X_C = in.X(1);
  Frames f;
  f.R_Jp = X_P.leftCols<3>() * R_PJ_;
  f.o_Jp = X_P.leftCols<3>() * p_PJ_ + X_P.col(3);
  f.R_Jc = X_C.leftCols<3>() * R_CJ_;
  f.o_Jc = X_C.leftCols<3>() * p_CJ_ + X_C.col(3);
  return f;
}

Mat3 FramedJoint::CalcRelativeRotation(const JointInput& in) const {
  const Frames f = CalcFrames(in);
  return f.R_Jp.transpose() * f.R_Jc;
}

Vec3 FramedJoint::CalcRelativePosition(const JointInput& in) const {
  const Frames f = CalcFrames(in);
  return f.R_Jp.transpose() * (f.o_Jc - f.o_Jp);
}

Vec3 FramedJoint::CalcRelativeAngularVelocity(const JointInput& in, Axes axes) const {
  const Vec3 delta_omega =
      CalcWorldAngularVelocity(in.X(1), in.Xdot(1)) - CalcWorldAngularVelocity(in.X(0), in.Xdot(0));
  const Frames f = CalcFrames(in);
  return (axes == Axes::kParentJoint ? f.R_Jp : f.R_Jc).transpose() * delta_omega;
}

void FramedJoint::CalcRelativeAngularVelocityMap(const JointInput& in, Axes axes,
                                                 PairVelocityMap* W) const {
  const Frames f = CalcFrames(in);
  const Mat3 R_Jt = (axes == Axes::kParentJoint ? f.R_Jp : f.R_Jc).transpose();
  W->leftCols<kBodyCoords>() = -R_Jt * CalcWorldAngularVelocityMap(in.X(0));
  W->rightCols<kBodyCoords>() = R_Jt * CalcWorldAngularVelocityMap(in.X(1));
}

Vec3 FramedJoint::CalcRelativeAngularVelocityBias(const JointInput& in, Axes axes) const {
  const Vec3 delta_omega =
      CalcWorldAngularVelocity(in.X(1), in.Xdot(1)) - CalcWorldAngularVelocity(in.X(0), in.Xdot(0));
  // Ṙ_J = Ṙ_B R_BJ for the body B that carries the frame; Δω̇ has no bias (see
  // CalcWorldAngularVelocity), so the only one is from differentiating R_Jᵀ.
  const Mat3 Rdot_J = axes == Axes::kParentJoint ? Mat3(in.Xdot(0).leftCols<3>() * R_PJ_)
                                                 : Mat3(in.Xdot(1).leftCols<3>() * R_CJ_);
  return Rdot_J.transpose() * delta_omega;
}

Vec3 FramedJoint::CalcRelativeLinearVelocity(const JointInput& in) const {
  const Frames f = CalcFrames(in);
  const Vec3 delta = f.o_Jc - f.o_Jp;
  const Vec3 delta_dot =
      primitives::Point(in.Xdot(1), p_CJ_) - primitives::Point(in.Xdot(0), p_PJ_);
  const Mat3 Rdot_Jp = in.Xdot(0).leftCols<3>() * R_PJ_;
  return f.R_Jp.transpose() * delta_dot + Rdot_Jp.transpose() * delta;
}

void FramedJoint::CalcRelativeLinearVelocityMap(const JointInput& in, PairVelocityMap* P) const {
  const Frames f = CalcFrames(in);
  const Vec3 delta = f.o_Jc - f.o_Jp;
  const Mat3 R_Jpt = f.R_Jp.transpose();
  // R_Jpᵀ Δ̇: Δ̇ = (p̃_CJᵀ ⊗ I₃) ẋ_C − (p̃_PJᵀ ⊗ I₃) ẋ_P.
  for (int k = 0; k < 3; ++k) {
    P->block<3, 3>(0, 3 * k) = -p_PJ_(k) * R_Jpt;
    P->block<3, 3>(0, kBodyCoords + 3 * k) = p_CJ_(k) * R_Jpt;
  }
  P->block<3, 3>(0, 9) = -R_Jpt;
  P->block<3, 3>(0, kBodyCoords + 9) = R_Jpt;
  // Ṙ_Jpᵀ Δ = R_PJᵀ (ṙ₁ᵀΔ, ṙ₂ᵀΔ, ṙ₃ᵀΔ): column block of ṙₖ gets (R_PJᵀ eₖ) Δᵀ.
  for (int k = 0; k < 3; ++k) {
    P->block<3, 3>(0, 3 * k) += R_PJ_.row(k).transpose() * delta.transpose();
  }
}

Vec3 FramedJoint::CalcRelativeLinearVelocityBias(const JointInput& in) const {
  const Vec3 delta_dot =
      primitives::Point(in.Xdot(1), p_CJ_) - primitives::Point(in.Xdot(0), p_PJ_);
  const Mat3 Rdot_Jp = in.Xdot(0).leftCols<3>() * R_PJ_;
  return 2.0 * Rdot_Jp.transpose() * delta_dot;
}

void FramedJoint::DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const {
  const auto X_P = in.X(0);
  const auto X_C = in.X(1);
  int r = 0;
  if (point_rows_) {
    phi.head<3>() = primitives::Point(X_P, p_PJ_) - primitives::Point(X_C, p_CJ_);
    r = 3;
  }
  for (const primitives::BilinearRow& row : rows_) phi(r++) = row.Residual(X_P, X_C);
}

void FramedJoint::DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const {
  const auto X_P = in.X(0);
  const auto X_C = in.X(1);
  int r = 0;
  if (point_rows_) {
    primitives::PointJacobian(p_PJ_, 1.0, G.block(0, 0, 3, kBodyCoords));
    primitives::PointJacobian(p_CJ_, -1.0, G.block(0, kBodyCoords, 3, kBodyCoords));
    r = 3;
  }
  for (const primitives::BilinearRow& row : rows_) {
    row.CalcJacobian(X_P, X_C, G.block(r, 0, 1, kBodyCoords),
                     G.block(r, kBodyCoords, 1, kBodyCoords));
    ++r;
  }
}

void FramedJoint::DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const {
  const auto Xdot_P = in.Xdot(0);
  const auto Xdot_C = in.Xdot(1);
  int r = 0;
  if (point_rows_) {
    gamma.head<3>().setZero();  // linear rows
    r = 3;
  }
  for (const primitives::BilinearRow& row : rows_) gamma(r++) = row.CalcGamma(Xdot_P, Xdot_C);
}

void FramedJoint::DoAddHessianContraction(const JointInput&, Eigen::Ref<const Eigen::VectorXd> mu,
                                          Eigen::Ref<Eigen::MatrixXd> H) const {
  constexpr int n = kBodyCoords;
  int r = point_rows_ ? 3 : 0;  // the point rows are linear: no Hessian
  for (const primitives::BilinearRow& row : rows_) {
    row.AddHessianContraction(mu(r++), H.block(0, 0, n, n), H.block(0, n, n, n),
                              H.block(n, 0, n, n), H.block(n, n, n, n));
  }
}

}  // namespace orthodyn
