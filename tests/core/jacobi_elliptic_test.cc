// Jacobi's elliptic functions and the elliptic integral of the first kind against their limits,
// identities, derivatives and a tabulated value.
#include "orthodyn/core/jacobi_elliptic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace orthodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

TEST(JacobiElliptic, LimitsAreTheCircularAndHyperbolicFunctions) {
  for (const double u : {-3.0, -0.4, 0.0, 0.7, 2.5, 11.0}) {
    const JacobiElliptic circular = JacobiSnCnDn(u, 0.0);
    EXPECT_NEAR(circular.sn, std::sin(u), 4 * kEpsilon);
    EXPECT_NEAR(circular.cn, std::cos(u), 4 * kEpsilon);
    EXPECT_EQ(circular.dn, 1.0);
    const JacobiElliptic hyperbolic = JacobiSnCnDn(u, 1.0);
    EXPECT_NEAR(hyperbolic.sn, std::tanh(u), 4 * kEpsilon);
    EXPECT_NEAR(hyperbolic.cn, 1.0 / std::cosh(u), 4 * kEpsilon);
    // Just below m = 1 the AGM path must meet the limit: sn − tanh is O(1 − m) (A&S 16.15).
    const JacobiElliptic near_one = JacobiSnCnDn(u, 1.0 - 1e-12);
    EXPECT_NEAR(near_one.sn, std::tanh(u), 1e-10);
  }
}

// sn² + cn² = 1 and dn² + m sn² = 1 hold to round-off of the amplitude (|u| ≤ 20, so the angle
// carries about 20 ε); the derivatives d sn = cn dn, d cn = −sn dn, d dn = −m sn cn by central
// differences of step 1e-4, whose error is about 1e-8 times the third derivative (O(1) here).
TEST(JacobiElliptic, IdentitiesAndDerivativesHold) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> arg(-20.0, 20.0), param(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const double u = arg(rng), m = param(rng);
    const JacobiElliptic f = JacobiSnCnDn(u, m);
    EXPECT_NEAR(f.sn * f.sn + f.cn * f.cn, 1.0, 8 * kEpsilon) << "u = " << u << ", m = " << m;
    EXPECT_NEAR(f.dn * f.dn + m * f.sn * f.sn, 1.0, 8 * kEpsilon) << "u = " << u << ", m = " << m;
    const double h = 1e-4;
    const JacobiElliptic plus = JacobiSnCnDn(u + h, m), minus = JacobiSnCnDn(u - h, m);
    EXPECT_NEAR((plus.sn - minus.sn) / (2 * h), f.cn * f.dn, 1e-7);
    EXPECT_NEAR((plus.cn - minus.cn) / (2 * h), -f.sn * f.dn, 1e-7);
    EXPECT_NEAR((plus.dn - minus.dn) / (2 * h), -m * f.sn * f.cn, 1e-7);
  }
}

// K(1/2) = 1.85407 46773 01372 (A&S Table 17.1); sn(K) = 1 and cn(K) = 0, so K is the quarter
// period the AGM sees.
TEST(JacobiElliptic, QuarterPeriodIsTheCompleteIntegral) {
  EXPECT_NEAR(EllipticK(0.0), kPi / 2, 2 * kEpsilon);
  EXPECT_NEAR(EllipticK(0.5), 1.8540746773013719, 4 * kEpsilon);
  for (const double m : {0.1, 0.5, 0.9, 0.999999}) {
    const double K = EllipticK(m);
    const JacobiElliptic f = JacobiSnCnDn(K, m);
    EXPECT_NEAR(f.sn, 1.0, 16 * kEpsilon) << "m = " << m;
    // cn near its zero has slope −dn = −√(1 − m): the error of K times that.
    EXPECT_NEAR(f.cn, 0.0, 16 * kEpsilon * K) << "m = " << m;
  }
}

// F inverts the amplitude on the whole line: sn(F(φ)) = sin φ and cn(F(φ)) = cos φ.
TEST(JacobiElliptic, IncompleteIntegralInvertsTheAmplitude) {
  for (const double m : {0.0, 0.3, 0.8, 0.99}) {
    for (double phi = -3 * kPi; phi <= 3 * kPi; phi += 0.37) {
      const JacobiElliptic f = JacobiSnCnDn(EllipticF(phi, m), m);
      EXPECT_NEAR(f.sn, std::sin(phi), 64 * kEpsilon) << "φ = " << phi << ", m = " << m;
      EXPECT_NEAR(f.cn, std::cos(phi), 64 * kEpsilon) << "φ = " << phi << ", m = " << m;
    }
  }
  EXPECT_NEAR(EllipticF(kPi / 2, 0.7), EllipticK(0.7), 4 * kEpsilon);
}

TEST(JacobiElliptic, ParametersOutsideTheRangeAreBadInput) {
  EXPECT_THROW(JacobiSnCnDn(0.5, -0.1), std::invalid_argument);
  EXPECT_THROW(JacobiSnCnDn(0.5, 1.5), std::invalid_argument);
  EXPECT_THROW(JacobiSnCnDn(std::nan(""), 0.5), std::invalid_argument);
  EXPECT_THROW(EllipticK(1.0), std::invalid_argument);
  EXPECT_THROW(EllipticF(0.3, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace orthodyn
