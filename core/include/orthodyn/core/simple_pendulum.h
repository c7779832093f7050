#pragma once

#include "orthodyn/export.h"

namespace orthodyn {

/// The exact motion of a planar simple pendulum (a point mass on a massless rod of length L under
/// gravity g) released at rest from the angle φ₀ (from the downward vertical, |φ₀| < π): with
/// k = sin(φ₀/2), m = k² and ω₀ = √(g/L),
///   φ(t) = 2 asin(k sn(K(m) − ω₀ t | m)),
/// the reference of IFToMM A01 (shared/references/README.md §3; φ₀ = −π/2 there).
///
/// @code
///   const SimplePendulum exact(1.0, 9.81, -M_PI / 2);
///   const double phi = exact.Angle(2000.0);  // x = L sin φ, y = −L cos φ
/// @endcode
class ORTHODYN_EXPORT SimplePendulum {
 public:
  /// @throws std::invalid_argument for L or g not positive and finite, or |φ₀| ≥ π (the inverted
  ///   position, where the period is infinite) or not finite.
  SimplePendulum(double length, double gravity, double phi0);

  /// φ(t) from the downward vertical, same sign convention as φ₀.
  double Angle(double t) const;
  /// φ̇(t) = −2 k ω₀ cn(K(m) − ω₀ t | m).
  double AngularVelocity(double t) const;
  /// 4 K(m) / ω₀.
  double Period() const;

 private:
  // u = K − ω₀ t reduced into [−2K, 2K), where sn has its period 4K: the AGM's error grows with
  // |u|, and t = 2000 s is 845 periods.
  double ReducedArgument(double t) const;

  double omega0_ = 0.0;
  double k_ = 0.0;  // sin(φ₀ / 2), signed
  double m_ = 0.0;
  double K_ = 0.0;
};

}  // namespace orthodyn
