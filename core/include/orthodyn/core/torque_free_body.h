#pragma once

#include "orthodyn/core/types.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// The exact rotation of a rigid body without torque, in body axes: Euler's equations
/// I ω̇ = (I ω) × ω solved by Jacobi's elliptic functions (Landau & Lifshitz, Mechanics §37), the
/// reference for free-body benchmarks (the flip about the intermediate axis included).
///
/// @code
///   const TorqueFreeBody exact(Vec3(1.0, 2.0, 3.0), Vec3(0.0, 2.0, 0.05));
///   const Vec3 L_body = exact.BodyAngularMomentum(10.0);
/// @endcode
class ORTHODYN_EXPORT TorqueFreeBody {
 public:
  /// `principal_moments` I₁ < I₂ < I₃ about the body axes 1, 2, 3 (in this order, so that the
  /// axes stay right-handed); `omega0` the body-axes angular velocity at t = 0.
  /// @throws std::invalid_argument for moments that are not positive and strictly increasing, a
  ///   non-finite ω₀, or an ω₀ on the separatrix (M² = 2 E I₂, where the period is infinite).
  TorqueFreeBody(const Vec3& principal_moments, const Vec3& omega0);

  /// ω(t) in body axes.
  Vec3 AngularVelocity(double t) const;
  /// I ω(t), the angular momentum in body axes.
  Vec3 BodyAngularMomentum(double t) const;
  /// The period of ω(t) (4 K(m) / |p|), infinite for a rotation about a principal axis.
  double Period() const;

 private:
  Vec3 I_;
  Vec3 omega0_;
  bool steady_ = false;  // ω₀ along a principal axis: ω stays ω₀
  // ω_a = A_a cn s, ω_b = A_b sn s, ω_c = σ A_c dn s with s = σ |p| t + s₀; (a, b, c) = (0, 1, 2)
  // when M² > 2 E I₂ (ω_c about the largest axis), (2, 1, 0) otherwise.
  int a_ = 0, b_ = 1, c_ = 2;
  double amplitude_a_ = 0.0, amplitude_b_ = 0.0, amplitude_c_ = 0.0;
  double rate_ = 0.0;   // σ |p|
  double phase_ = 0.0;  // s₀
  double m_ = 0.0;
  double sign_c_ = 1.0;
};

}  // namespace orthodyn
