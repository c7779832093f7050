#pragma once

#include <Eigen/Core>
#include <array>

namespace orthodyn::internal {

/// Predicts the next member of a sequence of vectors that is smooth in the step index (one vector
/// per step at a fixed h) by extrapolating the polynomial through its last p points, p chosen at
/// each step.
///
/// In Newton's backward form the p-point extrapolation is Σ_{k<p} ∇ᵏ c_n and misses by about
/// ∇ᵖ c_{n+1} ≈ ∇ᵖ c_n, so it takes the p whose max |∇ᵖ c_n| over the rows is smallest: smooth
/// motion takes a high order, where the differences fall by about h ω per order, and motion at
/// round-off, whose differences grow with the order (white noise by √C(2p, p)), a low one.
///
/// A fixed order cannot do both. RATTLE's Newton iterations per step on Robot/Step at 1 ms (with
/// the history as it was before rattle.cc added the last residual's correction to it):
///
/// | points | panda | kinova | ur5 | simple_humanoid | anymal |
/// |---|---|---|---|---|---|
/// | 3 (fixed, the quadratic RATTLE had) | 3.13 | 3.48 | 1.55 | 1.41 | 1.00 |
/// | 6 (fixed) | 1.94 | 2.46 | 1.02 | 1.00 | 1.00 |
/// | 8 (fixed) | 1.81 | 2.35 | 1.29 | 1.39 | 1.25 |
/// | up to 8, chosen per step (this) | 1.78 | 2.30 | 1.04 | 1.00 | 1.00 |
///
/// Up to 6 points chosen per step gave panda 2.18 and kinova 2.76, up to 12 gave 1.71 and 2.10;
/// 8 keeps most of that at 8 vectors of history. Choosing p per row gave the same counts (panda
/// 1.75) at several times the cost, which on ur5 ate what the saved iterations gained.
///
/// Least-squares fits of a lower degree than the points amplify the round-off in c less (degree 5
/// through 12 points by 4.4, the 7-point interpolation by 58.6) but miss more where the motion is
/// fast: alone they left kinova at 2.97, panda at 2.36 and chain10 at 2.01 iterations per step.
/// Chosen per step by a backtest against the interpolations (degrees 4 to 6 through 12 points),
/// they took 0.10–0.22 iterations per step off anymal, simple_humanoid, solo12, ur5, z1 and the
/// double pendulum, and none off kinova and panda, whose first misses (mostly 10 to 10⁴ floors)
/// are truncation, not noise. Not kept: 5 more vectors of history, and a backtest of 36
/// multiply-adds per row and step, about what those iterations cost.
class StepExtrapolation {
 public:
  static constexpr int kMaxPoints = 8;

  /// Sizes the rows (allocates) and forgets the history; at most max_points points are kept
  /// (2 ≤ max_points ≤ kMaxPoints), so the order is at most max_points − 1.
  void Resize(Eigen::Index rows, int max_points = kMaxPoints);
  /// Forgets the history: the next prediction is zero.
  void Reset() { count_ = 0; }
  /// How many points the history holds (at most the max_points of Resize).
  int count() const { return count_; }
  /// The prediction of the next point (zero without history). Allocates nothing.
  void Predict(Eigen::VectorXd* next) const;
  /// Appends the newest point. Allocates nothing.
  void Push(const Eigen::VectorXd& point);

 private:
  // The backward differences ∇ᵏ c_n of the newest point, k < count_: a new point updates them
  // with one subtraction per difference, where forming them again from the points would take
  // count_² / 2, and the prediction is their partial sum.
  std::array<Eigen::VectorXd, kMaxPoints> differences_;
  std::array<double, kMaxPoints> largest_{};  // max |∇ᵏ c_n| over the rows
  int max_points_ = kMaxPoints;
  int count_ = 0;
};

}  // namespace orthodyn::internal
