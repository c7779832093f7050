#include "orthodyn/core/simple_pendulum.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "orthodyn/core/jacobi_elliptic.h"

namespace orthodyn {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

SimplePendulum::SimplePendulum(double length, double gravity, double phi0) {
  if (!(length > 0.0) || !std::isfinite(length) || !(gravity > 0.0) || !std::isfinite(gravity)) {
    throw std::invalid_argument(fmt::format(
        "SimplePendulum: the length and gravity must be positive and finite, got L = {}, g = {}",
        length, gravity));
  }
  if (!(std::abs(phi0) < kPi)) {
    throw std::invalid_argument(fmt::format(
        "SimplePendulum: the release angle must be in (-pi, pi), got {} (at pi the period is "
        "infinite)",
        phi0));
  }
  omega0_ = std::sqrt(gravity / length);
  k_ = std::sin(0.5 * phi0);
  m_ = k_ * k_;
  K_ = EllipticK(m_);
}

double SimplePendulum::ReducedArgument(double t) const {
  const double period = 4.0 * K_;
  const double u = K_ - omega0_ * t;
  return u - period * std::floor((u + 2.0 * K_) / period);
}

double SimplePendulum::Angle(double t) const {
  return 2.0 * std::asin(k_ * JacobiSnCnDn(ReducedArgument(t), m_).sn);
}

double SimplePendulum::AngularVelocity(double t) const {
  // d/dt asin(k sn u) = k cn u dn u u̇ / √(1 − k² sn² u), and √(1 − m sn²) = dn: the dn cancel.
  return -2.0 * k_ * omega0_ * JacobiSnCnDn(ReducedArgument(t), m_).cn;
}

double SimplePendulum::Period() const { return 4.0 * K_ / omega0_; }

}  // namespace orthodyn
