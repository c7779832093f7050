// RATTLE's predictor (solvers/src/step_extrapolation.h), an internal class compiled into this
// test: its order selection is what keeps Newton's first guess within the round-off floors on
// smooth motion without amplifying rows that are at round-off.
#include "step_extrapolation.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

namespace orthodyn::internal {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

TEST(StepExtrapolation, StartsFromZeroThenTheLastPoint) {
  StepExtrapolation extrapolation;
  extrapolation.Resize(3);
  Eigen::VectorXd next(3);
  extrapolation.Predict(&next);
  EXPECT_EQ(next, Eigen::VectorXd::Zero(3));
  const Eigen::Vector3d point(1.0, -2.0, 3.0);
  extrapolation.Push(point);
  extrapolation.Predict(&next);
  EXPECT_EQ(next, Eigen::VectorXd(point));
  extrapolation.Reset();
  extrapolation.Predict(&next);
  EXPECT_EQ(next, Eigen::VectorXd::Zero(3));
}

// A cubic's fourth differences vanish, so from five points on the selection takes a p ≥ 4, whose
// extrapolation is exact up to the round-off of the differences: ∇ᵏ, formed from values of size
// V by k rounds of subtraction, is off by at most about k 2ᵏ ε V, and the prediction sums ∇⁰ to
// ∇⁶ at most, so it misses by less than Σ_{k<7} k 2ᵏ ε V ≈ 650 ε V.
TEST(StepExtrapolation, ExtrapolatesACubicExactly) {
  const auto cubic = [](double n, double shift) {
    return shift + 0.5 * n - 0.03 * n * n + 0.001 * n * n * n;
  };
  // Rows of different size and one constant row: the order is chosen for all rows at once.
  const int rows = 9;  // two blocks of four and one row on its own
  StepExtrapolation extrapolation;
  extrapolation.Resize(rows);
  Eigen::VectorXd point(rows), next(rows);
  for (int n = 0; n < 12; ++n) {
    for (int i = 0; i < rows; ++i) point(i) = i == 4 ? 7.0 : (1.0 + i) * cubic(n, 0.1 * i);
    if (n >= 5) {
      extrapolation.Predict(&next);
      const double size = point.cwiseAbs().maxCoeff();
      for (int i = 0; i < rows; ++i) {
        EXPECT_NEAR(next(i), point(i), 1000 * kEpsilon * size) << "n = " << n << ", row " << i;
      }
    }
    extrapolation.Push(point);
  }
}

// A sine sampled at h ω = 0.1: the p-point extrapolation misses by about (h ω)ᵖ, so the highest
// order kept (p = 7) is about 10⁴ times closer than the quadratic one (p = 3) was.
TEST(StepExtrapolation, TakesAHighOrderOnSmoothMotion) {
  StepExtrapolation extrapolation;
  extrapolation.Resize(2);
  Eigen::VectorXd point(2), next(2);
  const double h_omega = 0.1;
  const auto sample = [&](int n) {
    return Eigen::Vector2d(std::sin(h_omega * n), 0.5 * std::cos(h_omega * n + 0.3));
  };
  for (int n = 0; n < 40; ++n) {
    point = sample(n);
    if (n >= StepExtrapolation::kMaxPoints) {
      extrapolation.Predict(&next);
      const Eigen::Vector2d quadratic = 3.0 * sample(n - 1) - 3.0 * sample(n - 2) + sample(n - 3);
      const double miss = (next - point).cwiseAbs().maxCoeff();
      const double quadratic_miss = (quadratic - point).cwiseAbs().maxCoeff();
      EXPECT_LT(miss, 1e-3 * quadratic_miss) << "n = " << n;
      EXPECT_LT(miss, 1e-6) << "n = " << n;  // (h ω)⁷ = 1e-7, times a modest constant
    }
    extrapolation.Push(point);
  }
}

// White noise of size σ: the p-point extrapolation multiplies it by √(Σ binomial²) =
// √(C(2p, p) − 1) (p = 3: 4.4, p = 7: 58), so a fixed high order would make the noise of rows at
// round-off larger. The selection sees the differences grow with the order and stays low: the
// rms miss, the new point's own noise included, stays within that of the quadratic
// extrapolation, √(1 + 9 + 9 + 1) σ = √20 σ.
TEST(StepExtrapolation, StaysLowOnNoise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int rows = 64;
  StepExtrapolation extrapolation;
  extrapolation.Resize(rows);
  Eigen::VectorXd point(rows), next(rows);
  double square_sum = 0.0;
  int samples = 0;
  for (int n = 0; n < 200; ++n) {
    for (int i = 0; i < rows; ++i) point(i) = noise(rng);
    if (n >= StepExtrapolation::kMaxPoints) {
      extrapolation.Predict(&next);
      square_sum += (next - point).squaredNorm();
      samples += rows;
    }
    extrapolation.Push(point);
  }
  EXPECT_LT(std::sqrt(square_sum / samples), std::sqrt(20.0));
}

// At most max_points points are kept: with four, the order is at most 3 points' and a cubic is
// extrapolated as a parabola, whose miss is the cubic's third difference, 6 · 0.001 here.
TEST(StepExtrapolation, KeepsAtMostTheGivenPoints) {
  StepExtrapolation extrapolation;
  extrapolation.Resize(1, 4);
  Eigen::VectorXd point(1), next(1);
  for (int n = 0; n < 10; ++n) {
    point(0) = 0.001 * n * n * n;
    if (n >= 4) {
      extrapolation.Predict(&next);
      EXPECT_NEAR(point(0) - next(0), 0.006, 1e-12) << "n = " << n;
    }
    extrapolation.Push(point);
  }
  EXPECT_EQ(extrapolation.count(), 4);
}

}  // namespace
}  // namespace orthodyn::internal
