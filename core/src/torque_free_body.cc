#include "orthodyn/core/torque_free_body.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "orthodyn/core/jacobi_elliptic.h"

namespace orthodyn {

TorqueFreeBody::TorqueFreeBody(const Vec3& principal_moments, const Vec3& omega0)
    : I_(principal_moments), omega0_(omega0) {
  if (!(I_(0) > 0.0 && I_(0) < I_(1) && I_(1) < I_(2)) || !I_.allFinite()) {
    throw std::invalid_argument(fmt::format(
        "TorqueFreeBody: the principal moments must be positive and strictly increasing, got {}, "
        "{}, {}",
        I_(0), I_(1), I_(2)));
  }
  if (!omega0_.allFinite()) {
    throw std::invalid_argument("TorqueFreeBody: the initial angular velocity is not finite");
  }
  if ((omega0_.array() != 0.0).count() <= 1) {
    steady_ = true;  // a rotation about a principal axis (or none at all)
    return;
  }
  const Vec3 L = I_.cwiseProduct(omega0_);
  const double M2 = L.squaredNorm();
  const double E2 = omega0_.dot(L);  // 2 E
  // Which axis ω circles: the largest (c = 2) when M² > 2 E I₂, the smallest otherwise.
  const double separatrix = M2 - E2 * I_(1);
  if (separatrix == 0.0) {
    throw std::invalid_argument(
        "TorqueFreeBody: ω₀ lies on the separatrix (M² = 2 E I₂): the motion is not periodic");
  }
  if (separatrix < 0.0) {
    a_ = 2;
    c_ = 0;
  }
  const double Ia = I_(a_), Ib = I_(b_), Ic = I_(c_);
  auto root = [](double numerator, double denominator) {
    const double q = numerator / denominator;
    return q > 0.0 ? std::sqrt(q) : 0.0;  // round-off can make a vanishing amplitude negative
  };
  amplitude_a_ = root(E2 * Ic - M2, Ia * (Ic - Ia));
  amplitude_b_ = root(E2 * Ic - M2, Ib * (Ic - Ib));
  amplitude_c_ = root(M2 - E2 * Ia, Ic * (Ic - Ia));
  if (amplitude_a_ == 0.0 || amplitude_b_ == 0.0) {
    steady_ = true;  // ω₀ along a principal axis to round-off
    return;
  }
  m_ = (Ib - Ia) * (E2 * Ic - M2) / ((Ic - Ib) * (M2 - E2 * Ia));
  if (!(m_ < 1.0)) {
    throw std::invalid_argument(fmt::format(
        "TorqueFreeBody: ω₀ lies on the separatrix to round-off (parameter m = {})", m_));
  }
  // ω_c keeps its sign (dn > 0); Euler's equation for ω_b then fixes the direction of s.
  sign_c_ = omega0_(c_) < 0.0 ? -1.0 : 1.0;
  rate_ = sign_c_ * root((Ic - Ib) * (M2 - E2 * Ia), Ia * Ib * Ic);
  // The amplitude φ₀ with cn = cos φ₀ = ω_a / A_a and sn = sin φ₀ = ω_b / A_b, and s₀ = F(φ₀ | m).
  const double phi0 = std::atan2(omega0_(b_) / amplitude_b_, omega0_(a_) / amplitude_a_);
  phase_ = EllipticF(phi0, m_);
}

Vec3 TorqueFreeBody::AngularVelocity(double t) const {
  if (steady_) return omega0_;
  const JacobiElliptic f = JacobiSnCnDn(rate_ * t + phase_, m_);
  Vec3 omega;
  omega(a_) = amplitude_a_ * f.cn;
  omega(b_) = amplitude_b_ * f.sn;
  omega(c_) = sign_c_ * amplitude_c_ * f.dn;
  return omega;
}

Vec3 TorqueFreeBody::BodyAngularMomentum(double t) const {
  return I_.cwiseProduct(AngularVelocity(t));
}

double TorqueFreeBody::Period() const {
  if (steady_) return std::numeric_limits<double>::infinity();
  return 4.0 * EllipticK(m_) / std::abs(rate_);
}

}  // namespace orthodyn
