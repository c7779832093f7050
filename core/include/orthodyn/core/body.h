#pragma once

#include <string>
#include <vector>

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// The principal moments of a symmetric inertia J_G and how they compare with a physical body's,
/// judged up to the round-off J_G carries (see kInertiaRoundOff in body.cc): a moment within
/// `zero_tolerance` of 0 counts as 0.
struct ORTHODYN_EXPORT PrincipalMoments {
  Vec3 values = Vec3::Zero();   ///< ascending, as computed (round-off not removed)
  double zero_tolerance = 0.0;  ///< a few ε · max |λ|
  /// λ_min < −tolerance: no distribution of positive mass has this inertia.
  bool has_negative() const { return values(0) < -zero_tolerance; }
  /// |λ_min| ≤ tolerance: the body has no inertia about one axis (a rod, a point).
  bool has_zero() const { return !has_negative() && values(0) <= zero_tolerance; }
  /// λ_max > λ_min + λ_mid + tolerance: N is indefinite, no physical body has this inertia.
  bool violates_triangle_inequality() const {
    return values(2) > values(0) + values(1) + zero_tolerance;
  }
  /// Neither negative nor violating the triangle inequality (a zero moment is physical: a rod).
  bool is_physical() const { return !has_negative() && !violates_triangle_inequality(); }
  /// "principal moments -3.5e-08, 3.5e-08, 9.1e-08 kg m²"
  std::string ToString() const;
};

/// The principal moments of J_G (symmetrized), with the tolerance that separates round-off from a
/// real violation.
ORTHODYN_EXPORT PrincipalMoments ComputePrincipalMoments(const Mat3& inertia_G);

/// A rigid body and its constant mass properties.
///
/// From the mass m, the centre of mass c (body frame) and the inertia J_G about the centre of mass
/// (body axes) it derives J_A (about the body frame origin A), the pseudo-inertia
/// N = [K0, m c; m cᵀ, m] with K0 = ½ tr(J_A) I − J_A (DESIGN §1), whose Kronecker product with I₃
/// is the constant 12×12 mass matrix, and the 6×6 tangent-space inertia used by the solvers.
///
/// Construction rejects what leaves the motion undefined: a non-finite number, m ≤ 0, an
/// unsymmetric inertia, numbers too large to compute with (ValidateMassProperties), a negative
/// principal moment beyond round-off (PrincipalMoments). It accepts, with a warning in warnings(),
/// what real robot files contain although it is non-physical: principal moments that violate the
/// triangle inequality (N indefinite) or a zero principal moment (N singular). Nothing in orthodyn
/// inverts N.
///
/// @code
///   Body top = Body("top", 1.0, Vec3::Zero(), Vec3(2.0, 2.0, 3.5).asDiagonal());
/// @endcode
class ORTHODYN_EXPORT Body {
 public:
  /// @param inertia_G inertia about the centre of mass, in body axes (kg m²).
  /// @throws ModelError naming the body and the offending numbers.
  Body(std::string name, double mass, const Vec3& com, const Mat3& inertia_G);

  /// The checks of the constructor that do not depend on the principal moments: finite numbers,
  /// m > 0, J_G symmetric, and no number (m, J_A, m c) above kMaxMagnitude, so that the products
  /// the solvers and energies form (m·g, J·ω², pivots of the KKT factor) stay finite. A loader
  /// uses it on parts that are merged before the whole is checked.
  /// @throws ModelError "Body(): body 'name': ..." naming the offending numbers.
  static void ValidateMassProperties(const std::string& name, double mass, const Vec3& com,
                                     const Mat3& inertia_G);

  /// √(largest double) ≈ 1.34e154: the product of two numbers below it is finite.
  static const double kMaxMagnitude;

  const std::string& name() const { return name_; }
  double mass() const { return mass_; }
  /// Centre of mass c in body coordinates.
  const Vec3& com() const { return com_; }
  /// Inertia about the centre of mass, body axes.
  const Mat3& inertia_G() const { return J_G_; }
  /// Inertia about the body frame origin A, body axes.
  Mat3 inertia_A() const;
  /// K0 = ½ tr(J_A) I − J_A = ∫ b0 b0ᵀ dm.
  Mat3 K0() const { return N_.topLeftCorner<3, 3>(); }
  /// The 4×4 pseudo-inertia N; the mass matrix of vec(X) is N ⊗ I₃.
  const Mat4& N() const { return N_; }
  /// The inertia on the tangent space (ω, v), Ẋ = [R j(ω) | R v]: [J_A, m j(c); −m j(c), m I].
  /// Positive definite exactly when m > 0 and J_G ≻ 0, whatever the triangle inequalities say.
  Mat6 tangent_inertia() const;
  /// Principal moments of J_G, ascending.
  const Vec3& principal_moments() const { return principal_moments_; }
  /// True when the tangent inertia is positive definite (no zero principal moment).
  bool has_definite_tangent_inertia() const { return tangent_definite_; }
  /// A point mass: no rotational inertia (J_G = 0 exactly) and the centre of mass at the frame
  /// origin, so that turning the body moves no mass.
  bool is_particle() const { return particle_; }
  /// A particle whose rotation no joint row or compliant row depends on (set when the model is
  /// built): its rotation is then a gauge, undetermined by the dynamics, and the solvers fix it by
  /// a stand-in rotational inertia m·(1 m)² I in tangent_inertia(). No force turns it (every row
  /// meets it at its centre), so it stays at rest, and the translation is the point mass's
  /// exactly; N, and with it the energy, has no rotational part.
  bool turns_freely() const { return turns_freely_; }
  /// Non-fatal findings (triangle inequality violated, zero principal moment), one sentence each.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  friend class ModelBuilder;
  void Validate(const Mat3& inertia_G);
  /// Makes a particle turns_freely().
  void LetTurnFreely();

  // N and the flags first: they hold everything a step reads of a body (m, m c, K0), so that at
  // 10⁵ bodies those reads are two or three cache lines per body, not lines scattered over the
  // whole object.
  Mat4 N_;
  bool turns_freely_ = false;
  bool tangent_definite_ = false;
  bool particle_ = false;
  std::string name_;
  double mass_;
  Vec3 com_;
  Mat3 J_G_;  // J_A, K0 and the tangent inertia follow from it, m and c (formed when asked)
  Vec3 principal_moments_;
  std::vector<std::string> warnings_;
};

}  // namespace orthodyn
