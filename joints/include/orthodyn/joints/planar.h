#pragma once

#include "orthodyn/export.h"
#include "orthodyn/joints/framed_joint.h"

namespace orthodyn {

/// Planar joint: Jc turns about the normal u and its origin moves in the plane through Jp's origin
/// with normal u.
///
/// Rows (3), with (e1, e2) ⊥ u from CalcPerpendicularBasis(u), all in J coordinates:
///   0  dot-1 (R_Jp u)ᵀ (R_Jc e1);
///   1  dot-1 (R_Jp u)ᵀ (R_Jc e2)          (rows 0–1: the normals stay aligned, as in
///   RevoluteJoint); 2  point-in-plane (R_Jp u)ᵀ (o_Jc − o_Jp).
/// Rows 0–1 are independent for every angle (see RevoluteJoint); row 2 is the only one that sees a
/// child translation (along u).
///
/// Coordinates (convention table): R_rel = Rot(u, q3), p_rel = q1 e1 + q2 e2 with exactly the
/// (e1, e2) above; q = (e1ᵀ p_rel, e2ᵀ p_rel, angle, continuous over turns); v = q̇ = (e1ᵀ ṗ_rel,
/// e2ᵀ ṗ_rel, uᵀ ω_rel).
class ORTHODYN_EXPORT PlanarJoint final : public FramedJoint {
 public:
  /// @throws ModelError naming the joint for a malformed spec or a zero axis (see FramedJoint).
  explicit PlanarJoint(JointSpec spec);
  std::string_view type_name() const override { return "planar"; }
  int num_positions() const override { return 3; }
  /// q3 is the angle about the normal; q1, q2 slide in the plane.
  bool IsAngle(int k) const override { return k == 2; }
  int num_velocities() const override { return 3; }
  /// The in-plane basis (e1, e2) of the convention table, in J coordinates.
  const Vec3& e1() const { return e1_; }
  const Vec3& e2() const { return e2_; }

 private:
  void DoCalcPositions(const JointInput& in, Eigen::Ref<Eigen::VectorXd> q) const override;
  void DoCalcVelocityMap(const JointInput& in, Eigen::Ref<Eigen::MatrixXd> V) const override;
  void DoCalcVelocityMapBias(const JointInput& in, Eigen::Ref<Eigen::VectorXd> bias) const override;
  void DoCalcRelativePose(Eigen::Ref<const Eigen::VectorXd> q, Mat34* X_JpJc) const override;
  void DoCalcRelativeVelocity(Eigen::Ref<const Eigen::VectorXd> q,
                              Eigen::Ref<const Eigen::VectorXd> v, Vec3* omega_rel,
                              Vec3* pdot_rel) const override;

  Vec3 e1_, e2_;
};

}  // namespace orthodyn
