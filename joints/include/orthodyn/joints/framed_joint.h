#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "orthodyn/core/joint.h"
#include "orthodyn/core/types.h"
#include "orthodyn/export.h"
#include "orthodyn/joints/primitives.h"

namespace orthodyn {

/// ∂vec(Y)/∂ẋ for the two bodies of a joint: 3 rows, 24 columns (parent's 12, then child's 12).
using PairVelocityMap = Eigen::Matrix<double, 3, 2 * kBodyCoords>;

/// World angular velocity ω = vee(skew(Ṙ Rᵀ)) = ½ Σₖ rₖ × ṙₖ of a body with X = [R | a].
/// On the motions of a rigid body (Ṙ = j(ω) R) this is the usual ω. It is linear in ẋ at fixed x,
/// and its time derivative is exactly ½ Σₖ rₖ × r̈ₖ (the terms ṙₖ × ṙₖ vanish): the skew part makes
/// ω̇ = vee(skew(R̈ Rᵀ)) with no velocity-dependent bias.
ORTHODYN_EXPORT Vec3 CalcWorldAngularVelocity(const Eigen::Ref<const Mat34>& X,
                                              const Eigen::Ref<const Mat34>& Xdot);

/// Ω = ∂ω/∂ẋ = ½ [j(r₁) j(r₂) j(r₃) 0] (3 × 12), so that ω = Ω ẋ and ω̇ = Ω ẍ. Its transpose maps a
/// world torque τ to the generalized force [½ j(τ) R | 0] of DESIGN §1.
ORTHODYN_EXPORT Eigen::Matrix<double, 3, kBodyCoords> CalcWorldAngularVelocityMap(
    const Eigen::Ref<const Mat34>& X);

/// The in-plane basis of the convention table (core/joint.h): for a unit n, k = the index of the
/// smallest |n_k| (the first on ties), e1 = normalize(e_k − (n·e_k) n), e2 = n × e1; (e1, e2, n) is
/// right-handed and orthonormal. Also used for the directions ⊥ the axis in the joints' rows.
ORTHODYN_EXPORT void CalcPerpendicularBasis(const Vec3& n, Vec3* e1, Vec3* e2);

/// The angle q of a rotation R_rel = Rot(n, q) about the unit n, with (e1, e2) from
/// CalcPerpendicularBasis(n): q = atan2(e2ᵀ R e1, e1ᵀ R e1) ∈ (−π, π]. For an R that is not exactly
/// a rotation about n, this is the angle of the projection of R e1 onto the plane ⊥ n.
ORTHODYN_EXPORT double CalcRotationAngle(const Mat3& R_rel, const Vec3& e1, const Vec3& e2);

/// Base of the two-body joints with joint frames J on the parent (X_PJ) and on the child (X_CJ):
/// validation of the spec, the joint frames in the world, the relative pose and velocity of Jc in
/// Jp with their velocity maps and biases, and a table of primitive rows (DESIGN §2) from which the
/// residual, Jacobian, γ and Hessian contraction are evaluated.
///
/// Notation (the convention table in core/joint.h): parent P, child C, X = [R | a];
///   Jp: R_Jp = R_P R_PJ, o_Jp = X_P p̃_PJ;   Jc: R_Jc = R_C R_CJ, o_Jc = X_C p̃_CJ;
///   R_rel = R_Jpᵀ R_Jc,  p_rel = R_Jpᵀ Δ with Δ = o_Jc − o_Jp;
///   Δω = ω_C − ω_P (world, from CalcWorldAngularVelocity), ω_rel = R_Jpᵀ Δω (Jp axes),
///   ṗ_rel = d/dt p_rel = R_Jpᵀ Δ̇ + Ṙ_Jpᵀ Δ.
/// Every formula is evaluated as written at any x, also where R_P, R_C are not orthonormal, so that
/// a map M and its bias b satisfy d/dt (M ẋ) = M ẍ + b along any smooth motion.
///
/// Rows: the table holds an optional point coincidence of the two J origins (3 rows, always first)
/// followed by scalar primitives::BilinearRow rows, in the order they were added. A derived joint
/// fills the table in its constructor (AddPointCoincidence, AddRow); a derived joint whose rows are
/// not primitives overrides num_rows(), is_quadratic() and the four row hooks instead.
class ORTHODYN_EXPORT FramedJoint : public Joint {
 public:
  /// Which axes a joint-frame quantity is expressed in.
  enum class Axes {
    kParentJoint,  ///< Jp's axes
    kChildJoint,   ///< Jc's axes
  };

  /// The joint frames of both bodies in the world.
  struct Frames {
    Mat3 R_Jp;  ///< R_P R_PJ
    Vec3 o_Jp;  ///< X_P p̃_PJ
    Mat3 R_Jc;  ///< R_C R_CJ
    Vec3 o_Jc;  ///< X_C p̃_CJ
  };

  /// Rows of the table.
  int num_rows() const override;
  /// True: every primitive of the table is at most quadratic in x.
  bool is_quadratic() const override { return true; }

  /// @name The spec, validated
  ///@{
  const Mat3& R_PJ() const { return R_PJ_; }
  const Vec3& p_PJ() const { return p_PJ_; }
  const Mat3& R_CJ() const { return R_CJ_; }
  const Vec3& p_CJ() const { return p_CJ_; }
  /// The unit axis u in J coordinates (spec.axis normalized); J's z axis for joints that ignore it.
  const Vec3& axis() const { return axis_; }
  /// "joint 'elbow'", prefixed by spec.source when that is non-empty and does not name the joint
  /// already ("robot.urdf: joint 'elbow'"): how every message about this joint starts.
  std::string Label() const;
  ///@}

  /// @name Relative pose and velocity of Jc in Jp, read from the bodies
  /// Maps take only in.x; values and biases also need in.xdot.
  ///@{
  Frames CalcFrames(const JointInput& in) const;
  /// R_rel = R_Jpᵀ R_Jc.
  Mat3 CalcRelativeRotation(const JointInput& in) const;
  /// p_rel = R_Jpᵀ (o_Jc − o_Jp), in Jp axes.
  Vec3 CalcRelativePosition(const JointInput& in) const;

  /// The relative angular velocity Δω = ω_C − ω_P in Jp axes (R_Jpᵀ Δω = ω_rel) or Jc axes
  /// (R_Jcᵀ Δω, which equals R_relᵀ ω_rel wherever R_P is a rotation).
  Vec3 CalcRelativeAngularVelocity(const JointInput& in, Axes axes) const;
  /// Its map (3 × 24): R_Jᵀ [−Ω_P, Ω_C], with R_J = R_Jp or R_Jc and Ω from
  /// CalcWorldAngularVelocityMap.
  void CalcRelativeAngularVelocityMap(const JointInput& in, Axes axes, PairVelocityMap* W) const;
  /// Its bias Ṙ_Jᵀ Δω (Ṙ_Jp = Ṙ_P R_PJ, Ṙ_Jc = Ṙ_C R_CJ): d/dt (R_Jᵀ Δω) = Ṙ_Jᵀ Δω + R_Jᵀ Δω̇, and
  /// Δω̇ = [−Ω_P, Ω_C] ẍ exactly.
  Vec3 CalcRelativeAngularVelocityBias(const JointInput& in, Axes axes) const;

  /// ṗ_rel = R_Jpᵀ Δ̇ + Ṙ_Jpᵀ Δ, Δ̇ = Ẋ_C p̃_CJ − Ẋ_P p̃_PJ (Jp axes; on rigid motions
  /// R_Jpᵀ (Δ̇ − ω_P × Δ)).
  Vec3 CalcRelativeLinearVelocity(const JointInput& in) const;
  /// Its map (3 × 24): R_Jpᵀ [−p̃_PJᵀ ⊗ I₃, p̃_CJᵀ ⊗ I₃] from Δ̇, plus, in the parent's ṙₖ columns,
  /// R_PJᵀ eₖ Δᵀ from Ṙ_Jpᵀ Δ = R_PJᵀ Ṙ_Pᵀ Δ = R_PJᵀ (ṙₖᵀ Δ)ₖ.
  void CalcRelativeLinearVelocityMap(const JointInput& in, PairVelocityMap* P) const;
  /// Its bias 2 Ṙ_Jpᵀ Δ̇: d/dt ṗ_rel = R_Jpᵀ Δ̈ + R̈_Jpᵀ Δ + 2 Ṙ_Jpᵀ Δ̇, and the map applied to ẍ gives
  /// the first two terms.
  Vec3 CalcRelativeLinearVelocityBias(const JointInput& in) const;
  ///@}

 protected:
  /// Whether the joint reads spec.axis (and so rejects a zero one).
  enum class AxisUse { kUsed, kIgnored };

  /// Validates and stores the spec. `type` is the joint type for messages ("revolute").
  /// @throws ModelError starting with Label() when spec.bodies does not hold exactly two bodies,
  ///   X_PJ or X_CJ is not finite, the left 3 × 3 block of X_PJ or X_CJ is "not orthonormal"
  ///   (max |RᵀR − I| > 1e-9) or "not a rotation" (det ≤ 0), or, if the axis is used, it is a
  ///   "zero axis" (norm < 1e-12) or not finite.
  FramedJoint(JointSpec spec, std::string_view type, AxisUse axis_use);

  /// Throws ModelError "<Label()> (<type>): <what>".
  [[noreturn]] void ThrowSpecError(const std::string& what) const;

  /// Appends the 3 rows X_P p̃_PJ − X_C p̃_CJ (o_Jp = o_Jc) at the front of the table.
  void AddPointCoincidence();
  /// Appends a scalar row; its body i is the parent, body j the child.
  void AddRow(const primitives::BilinearRow& row);
  /// The directions of J in parent / child body coordinates: R_PJ d, R_CJ d.
  Vec3 ParentDirection(const Vec3& d_J) const { return R_PJ_ * d_J; }
  Vec3 ChildDirection(const Vec3& d_J) const { return R_CJ_ * d_J; }
  bool has_point_coincidence() const { return point_rows_; }
  const std::vector<primitives::BilinearRow>& rows() const { return rows_; }

  void DoCalcResidual(const JointInput& in, Eigen::Ref<Eigen::VectorXd> phi) const override;
  void DoCalcJacobian(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> G) const override;
  void DoCalcGamma(const JointInput& in, Eigen::Ref<Eigen::VectorXd> gamma) const override;
  void DoAddHessianContraction(const JointInput& in, Eigen::Ref<const Eigen::VectorXd> mu,
                               Eigen::Ref<Eigen::MatrixXd> H) const override;

 private:
  std::string type_;  // for messages
  Mat3 R_PJ_, R_CJ_;
  Vec3 p_PJ_, p_CJ_;
  Vec3 axis_;
  bool point_rows_ = false;
  std::vector<primitives::BilinearRow> rows_;
};

}  // namespace orthodyn
