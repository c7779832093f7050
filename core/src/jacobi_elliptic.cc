#include "orthodyn/core/jacobi_elliptic.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace orthodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

void CheckParameter(double m, bool one_allowed, const char* function) {
  if (!(m >= 0.0) || !(one_allowed ? m <= 1.0 : m < 1.0)) {
    throw std::invalid_argument(fmt::format("{}: the parameter m = {} is outside [0, 1{}", function,
                                            m, one_allowed ? "]" : ")"));
  }
}

// Carlson's symmetric integral R_F(x, y, z) by duplication (Carlson 1995): each step divides the
// spread of the arguments by 4, and the series of degree 5 leaves an error of order spread⁶, below
// round-off once the spread is below 1e-3.
double CarlsonRF(double x, double y, double z) {
  for (;;) {
    const double mean = (x + y + z) / 3.0;
    const double spread =
        std::max({std::abs(mean - x), std::abs(mean - y), std::abs(mean - z)}) / mean;
    if (spread < 1e-3) {
      const double X = 1.0 - x / mean, Y = 1.0 - y / mean, Z = -X - Y;
      const double E2 = X * Y - Z * Z, E3 = X * Y * Z;
      return (1.0 - E2 / 10.0 + E3 / 14.0 + E2 * E2 / 24.0 - 3.0 * E2 * E3 / 44.0) /
             std::sqrt(mean);
    }
    const double lambda =
        std::sqrt(x) * std::sqrt(y) + std::sqrt(y) * std::sqrt(z) + std::sqrt(z) * std::sqrt(x);
    x = 0.25 * (x + lambda);
    y = 0.25 * (y + lambda);
    z = 0.25 * (z + lambda);
  }
}

}  // namespace

JacobiElliptic JacobiSnCnDn(double u, double m) {
  CheckParameter(m, true, "JacobiSnCnDn()");
  if (!std::isfinite(u)) {
    throw std::invalid_argument(
        fmt::format("JacobiSnCnDn(): the argument u = {} is not finite", u));
  }
  if (m == 0.0) return {std::sin(u), std::cos(u), 1.0};
  if (m == 1.0) {
    const double sech = 1.0 / std::cosh(u);
    return {std::tanh(u), sech, sech};
  }
  // The AGM of 1 and √(1 − m) converges quadratically: c_n shrinks like c_{n−1}² / (4 a_n), below
  // round-off in at most 6 steps for m ≤ 1 − 1e-300; 32 slots are a safe bound.
  std::array<double, 32> a{}, c{};
  a[0] = 1.0;
  double b = std::sqrt(1.0 - m);
  c[0] = std::sqrt(m);
  int n = 0;
  while (std::abs(c[static_cast<size_t>(n)]) > kEpsilon * a[static_cast<size_t>(n)] &&
         n + 1 < static_cast<int>(a.size())) {
    const double a_prev = a[static_cast<size_t>(n)];
    ++n;
    a[static_cast<size_t>(n)] = 0.5 * (a_prev + b);
    c[static_cast<size_t>(n)] = 0.5 * (a_prev - b);
    b = std::sqrt(a_prev * b);
  }
  // φ_N = 2^N a_N u, then φ_{n−1} = (φ_n + asin(c_n sin φ_n / a_n)) / 2 down to the amplitude φ₀.
  double phi = std::ldexp(a[static_cast<size_t>(n)] * u, n);
  for (int k = n; k >= 1; --k) {
    phi = 0.5 *
          (phi + std::asin(c[static_cast<size_t>(k)] * std::sin(phi) / a[static_cast<size_t>(k)]));
  }
  const double sn = std::sin(phi), cn = std::cos(phi);
  // dn² = 1 − m sn² = (1 − m) + m cn², the second form without cancellation where m sn² is near 1
  // (A&S's cos φ₀ / cos(φ₁ − φ₀) is 0/0 at the quarter period).
  const double dn = std::sqrt((1.0 - m) + m * cn * cn);
  return {sn, cn, dn};
}

double EllipticK(double m) {
  CheckParameter(m, false, "EllipticK()");
  return CarlsonRF(0.0, 1.0 - m, 1.0);
}

double EllipticF(double phi, double m) {
  CheckParameter(m, false, "EllipticF()");
  if (!std::isfinite(phi)) {
    throw std::invalid_argument(
        fmt::format("EllipticF(): the amplitude φ = {} is not finite", phi));
  }
  // F(φ + jπ) = F(φ) + 2 j K: reduce to |φ| ≤ π/2, where F = sin φ R_F(cos²φ, 1 − m sin²φ, 1).
  const double j = std::round(phi / kPi);
  const double reduced = phi - j * kPi;
  const double s = std::sin(reduced), c = std::cos(reduced);
  const double base = s == 0.0 ? 0.0 : s * CarlsonRF(c * c, 1.0 - m * s * s, 1.0);
  return j == 0.0 ? base : base + 2.0 * j * EllipticK(m);
}

}  // namespace orthodyn
