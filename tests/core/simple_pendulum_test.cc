// The simple pendulum's closed form (core/simple_pendulum.h) against IFToMM A01's exact values, its
// period, its small-angle limit and its own derivative. Against a tight integration:
// tests/integration/benchmark_scenes_test.cc.
#include "orthodyn/core/simple_pendulum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace orthodyn {
namespace {

// Not kHalfTurn and kRoundoff: core_test is a unity build, and jacobi_elliptic_test.cc has those.
constexpr double kHalfTurn = 3.14159265358979323846;
constexpr double kRoundoff = std::numeric_limits<double>::epsilon();

TEST(SimplePendulum, MeetsIftommA01sExactPointAtTwoThousandSeconds) {
  // references/README.md §3: φ₀ = −π/2 (x = −1), L = 1, g = 9.81, x = sin φ, y = −cos φ.
  const SimplePendulum exact(1.0, 9.81, -kHalfTurn / 2);
  EXPECT_NEAR(exact.Period(), 2.3678419475762374493, 4 * kRoundoff * 2.37);
  EXPECT_NEAR(std::sin(exact.Angle(0.0)), -1.0, 4 * kRoundoff);
  const double phi = exact.Angle(2000.0);
  // The phase ω₀ t ≈ 6264 carries its round-off (≈ 6264 ε ≈ 1.4e-12) into φ; the exact values
  // are given to 15 digits.
  EXPECT_NEAR(std::sin(phi), 0.814603068589032, 5e-12);
  EXPECT_NEAR(-std::cos(phi), -0.580018827836935, 5e-12);
}

TEST(SimplePendulum, SmallSwingsAreHarmonicAndTheRateIsTheDerivative) {
  // φ₀ = 1e-4: the frequency falls by φ₀²/16 (Landau & Lifshitz §28), a phase lag of
  // ω₀ t φ₀²/16 ≤ 3.5e-8 by t = 12.5 s, so |φ − φ₀ cos ω₀t| ≤ 3.5e-12.
  const double phi0 = 1e-4, omega0 = std::sqrt(9.81 / 0.5);
  const SimplePendulum small(0.5, 9.81, phi0);
  for (const double t : {0.3, 1.7, 12.5}) {
    EXPECT_NEAR(small.Angle(t), phi0 * std::cos(omega0 * t), 1e-11);
  }
  // Central differences, error h² φ''' / 6 ≈ 1e-10 with h = 1e-5 and |φ'''| ≤ ω₀³ ≈ 100.
  const SimplePendulum large(1.0, 9.81, 2.5);
  for (const double t : {0.0, 0.4, 3.3, 100.1}) {
    const double h = 1e-5;
    const double derivative = (large.Angle(t + h) - large.Angle(t - h)) / (2 * h);
    EXPECT_NEAR(large.AngularVelocity(t), derivative, 1e-8) << "t = " << t;
  }
  EXPECT_NEAR(large.Angle(0.0), 2.5, 8 * kRoundoff);
  EXPECT_NEAR(large.Angle(large.Period() / 2), -2.5, 1e-10);
}

TEST(SimplePendulum, RefusesTheInvertedStartAndBadParameters) {
  EXPECT_THROW(SimplePendulum(1.0, 9.81, kHalfTurn), std::invalid_argument);
  EXPECT_THROW(SimplePendulum(0.0, 9.81, 1.0), std::invalid_argument);
  EXPECT_THROW(SimplePendulum(1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SimplePendulum(1.0, 9.81, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace orthodyn
