#pragma once

#include <Eigen/Core>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn::primitives {

// The classical joint primitives (Haug 1989) on x = vec([R | a]); all are polynomials of degree ≤ 2
// in x (DESIGN §2). Each writes whole blocks so that a joint is a short table of primitives.
//
// Every primitive acts on two bodies i and j (either may be the world, whose X = [I | 0] is simply
// passed in like any other body; its blocks are computed and left to the caller to ignore). Body
// vectors enter through the 4-vector c that X multiplies: X c = R c₀..₂ + c₃ a, so a body point p
// is c = p̃ = [p; 1] (PointCoefficients) and a body direction d is c = [d; 0]
// (DirectionCoefficients). Since X c = (cᵀ ⊗ I₃) x, every such world vector is linear in x with the
// constant 3 × 12 Jacobian cᵀ ⊗ I₃, which is what makes the rows below at most quadratic with
// constant Hessians.

/// ∂(X p̃)/∂vec(X) = p̃ᵀ ⊗ I₃ (3 × 12), times `sign`, written into G (3 × 12).
ORTHODYN_EXPORT void PointJacobian(const Vec3& p, double sign, Eigen::Ref<Eigen::MatrixXd> G);

/// The world position X p̃ of body point p.
inline Vec3 Point(const Eigen::Ref<const Mat34>& X, const Vec3& p) {
  return X.leftCols<3>() * p + X.col(3);
}

/// p̃ = [p; 1]: the coefficients of a body point p (X p̃ is its world position).
inline Vec4 PointCoefficients(const Vec3& p) { return Vec4(p.x(), p.y(), p.z(), 1.0); }

/// [d; 0]: the coefficients of a body direction d (X [d; 0] = R d is it in world axes).
inline Vec4 DirectionCoefficients(const Vec3& d) { return Vec4(d.x(), d.y(), d.z(), 0.0); }

/// Point coincidence (the spherical primitive): Φ = X_i p̃_i − X_j p̃_j, 3 rows, linear in x.
/// Its Jacobian is constant, γ = 0 and ∇²Φ = 0, so it has no Hessian contraction.
struct ORTHODYN_EXPORT PointCoincidence {
  Vec3 p_i = Vec3::Zero();  ///< the point on body i, in i's coordinates
  Vec3 p_j = Vec3::Zero();  ///< the point on body j, in j's coordinates

  /// Φ (3).
  Vec3 Residual(const Eigen::Ref<const Mat34>& X_i, const Eigen::Ref<const Mat34>& X_j) const {
    return Point(X_i, p_i) - Point(X_j, p_j);
  }
  /// G_i = p̃_iᵀ ⊗ I₃ and G_j = −p̃_jᵀ ⊗ I₃ (3 × 12 each, overwritten; independent of x).
  void CalcJacobian(Eigen::Ref<Eigen::MatrixXd> G_i, Eigen::Ref<Eigen::MatrixXd> G_j) const;
  /// γ = 0: the rows are linear. (Kept so that a table of primitives reads uniformly.)
  Vec3 CalcGamma() const { return Vec3::Zero(); }
  /// Adds nothing: ∇²Φ = 0.
  void AddHessianContraction(const Vec3& /*mu*/) const {}
};

/// One scalar row Φ = Aᵀ B − κ with A = X_i a_i + X_j a_j and B = X_i b_i + X_j b_j (a, b: the
/// 4-vector coefficients above). Every scalar primitive of DESIGN §2 has this form; the factories
/// Dot1, PointInPlane and Distance below build them. With C(c) = cᵀ ⊗ I₃:
///
///   ∂Φ/∂x_k = a_kᵀ ⊗ Bᵀ + b_kᵀ ⊗ Aᵀ                      (1 × 12, k ∈ {i, j}, linear in x)
///   ∂²Φ/∂x_k∂x_l = (a_k b_lᵀ + b_k a_lᵀ) ⊗ I₃            (12 × 12, constant)
///   γ = −ẋᵀ ∇²Φ ẋ = −2 Ȧᵀ Ḃ,  Ȧ = Ẋ_i a_i + Ẋ_j a_j      (needs only Ẋ)
///
/// Small and copyable (four Vec4 and a double); evaluation allocates nothing.
class ORTHODYN_EXPORT BilinearRow {
 public:
  BilinearRow() = default;
  /// Φ = (X_i a_i + X_j a_j)ᵀ (X_i b_i + X_j b_j) − kappa.
  BilinearRow(const Vec4& a_i, const Vec4& a_j, const Vec4& b_i, const Vec4& b_j, double kappa)
      : a_i_(a_i), a_j_(a_j), b_i_(b_i), b_j_(b_j), kappa_(kappa) {}

  /// Φ (a scalar).
  double Residual(const Eigen::Ref<const Mat34>& X_i, const Eigen::Ref<const Mat34>& X_j) const;
  /// The two 1 × 12 blocks of ∂Φ/∂x (overwritten).
  void CalcJacobian(const Eigen::Ref<const Mat34>& X_i, const Eigen::Ref<const Mat34>& X_j,
                    Eigen::Ref<Eigen::MatrixXd> G_i, Eigen::Ref<Eigen::MatrixXd> G_j) const;
  /// γ = −2 Ȧᵀ Ḃ from the velocities alone (the Hessian is constant).
  double CalcGamma(const Eigen::Ref<const Mat34>& Xdot_i,
                   const Eigen::Ref<const Mat34>& Xdot_j) const;
  /// H_kl += mu ∂²Φ/∂x_k∂x_l for the four 12 × 12 blocks (k, l ∈ {i, j}).
  void AddHessianContraction(double mu, Eigen::Ref<Eigen::MatrixXd> H_ii,
                             Eigen::Ref<Eigen::MatrixXd> H_ij, Eigen::Ref<Eigen::MatrixXd> H_ji,
                             Eigen::Ref<Eigen::MatrixXd> H_jj) const;
  /// S_kl = a_k b_lᵀ + b_k a_lᵀ (4 × 4), so that ∂²Φ/∂x_k∂x_l = S_kl ⊗ I₃; k, l ∈ {0 (i), 1 (j)}.
  Mat4 HessianCoefficients(int k, int l) const;

  const Vec4& a_i() const { return a_i_; }
  const Vec4& a_j() const { return a_j_; }
  const Vec4& b_i() const { return b_i_; }
  const Vec4& b_j() const { return b_j_; }
  double kappa() const { return kappa_; }

 private:
  Vec4 a_i_ = Vec4::Zero(), a_j_ = Vec4::Zero(), b_i_ = Vec4::Zero(), b_j_ = Vec4::Zero();
  double kappa_ = 0.0;
};

/// dot-1: Φ = (R_i u_i)ᵀ (R_j v_j), zero when the body-i direction u_i is perpendicular to the
/// body-j direction v_j (each in its body's coordinates).
ORTHODYN_EXPORT BilinearRow Dot1(const Vec3& u_i, const Vec3& v_j);

/// Point in plane: Φ = (R_i w_i)ᵀ (X_j p̃_j − X_i p̃_i), the offset of point p_j of body j from point
/// p_i of body i along the body-i direction w_i. One row keeps p_j in the plane through p_i with
/// normal w_i; two rows with w_1, w_2 ⊥ a line direction keep p_j on that line (point on line).
/// Note the term (R_i w_i)ᵀ(R_i p_i) is kept as it is (a quadratic in x_i), not replaced by
/// w_iᵀp_i: that holds only where R_i is orthonormal, and the row must be exactly this polynomial
/// everywhere.
ORTHODYN_EXPORT BilinearRow PointInPlane(const Vec3& w_i, const Vec3& p_i, const Vec3& p_j);

/// Distance: Φ = ‖X_i p̃_i − X_j p̃_j‖² − L², zero when the two points are `length` apart.
ORTHODYN_EXPORT BilinearRow Distance(const Vec3& p_i, const Vec3& p_j, double length);

}  // namespace orthodyn::primitives
