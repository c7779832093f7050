#include "orthodyn/joints/primitives.h"

namespace orthodyn::primitives {

namespace {

// H += S ⊗ I₃ (S 4 × 4, H 12 × 12): the Hessian block of a product of two world vectors X c.
void AddKroneckerIdentity(const Mat4& S, Eigen::Ref<Eigen::MatrixXd> H) {
  for (int n = 0; n < 4; ++n) {
    for (int m = 0; m < 4; ++m) {
      if (S(m, n) == 0.0) continue;
      for (int l = 0; l < 3; ++l) H(3 * m + l, 3 * n + l) += S(m, n);
    }
  }
}

}  // namespace

void PointJacobian(const Vec3& p, double sign, Eigen::Ref<Eigen::MatrixXd> G) {
  for (int k = 0; k < 3; ++k) {
    G.block<3, 3>(0, 3 * k) = (sign * p(k)) * Mat3::Identity();
  }
  G.block<3, 3>(0, 9) = sign * Mat3::Identity();
}

void PointCoincidence::CalcJacobian(Eigen::Ref<Eigen::MatrixXd> G_i,
                                    Eigen::Ref<Eigen::MatrixXd> G_j) const {
  PointJacobian(p_i, 1.0, G_i);
  PointJacobian(p_j, -1.0, G_j);
}

double BilinearRow::Residual(const Eigen::Ref<const Mat34>& X_i,
                             const Eigen::Ref<const Mat34>& X_j) const {
  const Vec3 A = X_i * a_i_ + X_j * a_j_;
  const Vec3 B = X_i * b_i_ + X_j * b_j_;
  return A.dot(B) - kappa_;
}

namespace {

// G(0, 3m + l) = a_m B_l + b_m A_l: the row ∂(AᵀB)/∂x_k for one body, written in one pass (the
// blocks are single rows of a column-major G, so consecutive entries are a stride apart).
void WriteBilinearRow(const Vec4& a, const Vec4& b, const Vec3& A, const Vec3& B,
                      Eigen::Ref<Eigen::MatrixXd> G) {
  double* out = G.data();
  const Eigen::Index stride = G.outerStride();
  for (int m = 0; m < 4; ++m) {
    for (int l = 0; l < 3; ++l) out[stride * (3 * m + l)] = a(m) * B(l) + b(m) * A(l);
  }
}

}  // namespace

void BilinearRow::CalcJacobian(const Eigen::Ref<const Mat34>& X_i,
                               const Eigen::Ref<const Mat34>& X_j, Eigen::Ref<Eigen::MatrixXd> G_i,
                               Eigen::Ref<Eigen::MatrixXd> G_j) const {
  const Vec3 A = X_i * a_i_ + X_j * a_j_;
  const Vec3 B = X_i * b_i_ + X_j * b_j_;
  // ∂(AᵀB)/∂x_k = Bᵀ ∂A/∂x_k + Aᵀ ∂B/∂x_k, with ∂A/∂x_k = a_kᵀ ⊗ I₃.
  WriteBilinearRow(a_i_, b_i_, A, B, G_i);
  WriteBilinearRow(a_j_, b_j_, A, B, G_j);
}

double BilinearRow::CalcGamma(const Eigen::Ref<const Mat34>& Xdot_i,
                              const Eigen::Ref<const Mat34>& Xdot_j) const {
  // d²/dt² (AᵀB) = ÄᵀB + 2ȦᵀḂ + AᵀB̈, and G ẍ is the part with Ä, B̈: what remains is 2ȦᵀḂ.
  const Vec3 Adot = Xdot_i * a_i_ + Xdot_j * a_j_;
  const Vec3 Bdot = Xdot_i * b_i_ + Xdot_j * b_j_;
  return -2.0 * Adot.dot(Bdot);
}

Mat4 BilinearRow::HessianCoefficients(int k, int l) const {
  const Vec4& a_k = k == 0 ? a_i_ : a_j_;
  const Vec4& b_k = k == 0 ? b_i_ : b_j_;
  const Vec4& a_l = l == 0 ? a_i_ : a_j_;
  const Vec4& b_l = l == 0 ? b_i_ : b_j_;
  return a_k * b_l.transpose() + b_k * a_l.transpose();
}

void BilinearRow::AddHessianContraction(double mu, Eigen::Ref<Eigen::MatrixXd> H_ii,
                                        Eigen::Ref<Eigen::MatrixXd> H_ij,
                                        Eigen::Ref<Eigen::MatrixXd> H_ji,
                                        Eigen::Ref<Eigen::MatrixXd> H_jj) const {
  if (mu == 0.0) return;
  AddKroneckerIdentity(mu * HessianCoefficients(0, 0), H_ii);
  AddKroneckerIdentity(mu * HessianCoefficients(0, 1), H_ij);
  AddKroneckerIdentity(mu * HessianCoefficients(1, 0), H_ji);
  AddKroneckerIdentity(mu * HessianCoefficients(1, 1), H_jj);
}

BilinearRow Dot1(const Vec3& u_i, const Vec3& v_j) {
  return BilinearRow(DirectionCoefficients(u_i), Vec4::Zero(), Vec4::Zero(),
                     DirectionCoefficients(v_j), 0.0);
}

BilinearRow PointInPlane(const Vec3& w_i, const Vec3& p_i, const Vec3& p_j) {
  // A = R_i w_i, B = X_j p̃_j − X_i p̃_i.
  return BilinearRow(DirectionCoefficients(w_i), Vec4::Zero(), -PointCoefficients(p_i),
                     PointCoefficients(p_j), 0.0);
}

BilinearRow Distance(const Vec3& p_i, const Vec3& p_j, double length) {
  // A = B = X_i p̃_i − X_j p̃_j.
  const Vec4 c_i = PointCoefficients(p_i);
  const Vec4 c_j = -PointCoefficients(p_j);
  return BilinearRow(c_i, c_j, c_i, c_j, length * length);
}

}  // namespace orthodyn::primitives
