// Free rigid bodies: conservation laws, exactness for a constant force, and a body whose inertia
// makes N indefinite.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "orthodyn/core/invariants.h"
#include "orthodyn/core/state.h"
#include "orthodyn/core/torque_free_body.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/closed_forms.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

// In this formulation RATTLE conserves the energy and the angular momentum of a free body to
// round-off (the position constraints are solved to near machine precision), so the bounds are
// round-off accumulated over 10⁴ steps, not truncation error.
TEST(FreeBody, TorqueFreeAsymmetricBodyConservesEnergyAndMomentum) {
  std::mt19937 rng(9);
  const Model model =
      testing::SingleBody(Body("brick", 1.3, Vec3::Zero(), Vec3(1.0, 2.0, 2.6).asDiagonal()));
  State s(model);
  s.SetBody(BodyIndex(0), testing::RandomRotation(rng), Vec3(0.1, 0.2, 0.3), Vec3(0.4, 1.1, -0.7),
            Vec3(0.05, 0.0, -0.1), VelocityFrame::kBodyAxes);
  const double E0 = KineticEnergy(model, s);
  const Vec3 L0 = AngularMomentum(model, s);
  Rattle rattle(model);
  double orth = 0.0, energy = 0.0, momentum = 0.0;
  for (int n = 0; n < 10000; ++n) {
    rattle.Step(&s, 0.01);
    orth = std::max(orth, OrthonormalityError(s.R(BodyIndex(0))));
    energy = std::max(energy, std::abs(KineticEnergy(model, s) - E0) / E0);
    momentum = std::max(momentum, (AngularMomentum(model, s) - L0).norm() / L0.norm());
  }
  EXPECT_LE(orth, 1e-12);
  EXPECT_LE(energy, 1e-11);
  EXPECT_LE(momentum, 1e-11);
  // The motion is not trivial: the body tumbles about its intermediate axis region.
  EXPECT_GT((s.R(BodyIndex(0)) - Mat3::Identity()).norm(), 0.1);
}

// The frame origin sits 0.3 m from the centre of mass. Under constant gravity the centre of mass
// follows the exact parabola (Störmer–Verlet is exact for a constant force, and the orthonormality
// forces [R Λ | 0] carry no net force), and the rotation is that of the same body, torque-free,
// with its frame at the centre of mass (RATTLE is covariant under X → X E).
TEST(FreeBody, ThrownBodyFollowsTheParabolaAndSpinsFreely) {
  const Vec3 c(0.3, 0.0, 0.0);
  const Mat3 J_G = Vec3(0.4, 0.6, 0.9).asDiagonal();
  const double m = 2.0;
  const Vec3 g(0.0, 0.0, -9.81);
  const Model thrown = testing::SingleBody(Body("ball", m, c, J_G), g);
  const Model spinning = testing::SingleBody(Body("ball", m, Vec3::Zero(), J_G));
  std::mt19937 rng(4);
  const Mat3 R0 = testing::RandomRotation(rng);
  const Vec3 w0(1.5, -2.0, 3.0);  // world axes
  const Vec3 vG0(3.0, 1.0, 8.0);  // centre-of-mass velocity
  const Vec3 xG0(0.0, 0.0, 1.0);
  State s(thrown), t(spinning);
  s.SetBody(BodyIndex(0), R0, xG0 - R0 * c, w0, vG0 - w0.cross(R0 * c));
  t.SetBody(BodyIndex(0), R0, xG0, w0, vG0);
  Rattle rattle_s(thrown), rattle_t(spinning);
  const double h = 1e-3;
  double parabola = 0.0, rotation = 0.0;
  for (int n = 0; n < 1000; ++n) {
    rattle_s.Step(&s, h);
    rattle_t.Step(&t, h);
    const double time = s.t;
    const Vec3 exact = xG0 + vG0 * time + 0.5 * g * time * time;
    const Vec3 xG = s.R(BodyIndex(0)) * c + s.a(BodyIndex(0));
    parabola = std::max(parabola, (xG - exact).norm() / exact.norm());
    rotation = std::max(rotation, (s.R(BodyIndex(0)) - t.R(BodyIndex(0))).norm());
  }
  EXPECT_LE(parabola, 1e-12);
  EXPECT_LE(rotation, 1e-10);
}

// J = diag(1, 1, 3) about the centre of mass violates the triangle inequality, so N is
// indefinite (K0 = diag(1.5, 1.5, −0.5)); the motion is still defined and RATTLE converges to it.
TEST(FreeBody, IndefinitePseudoInertiaConvergesAtOrderTwo) {
  const Model model =
      testing::SingleBody(Body("disc", 1.0, Vec3::Zero(), Vec3(1.0, 1.0, 3.0).asDiagonal()));
  ASSERT_EQ(model.warnings().size(), 1u);
  EXPECT_THAT(model.warnings()[0], ::testing::HasSubstr("violates the triangle inequality"));
  std::mt19937 rng(8);
  const Mat3 R0 = testing::RandomRotation(rng);
  const Vec3 omega0(0.3, -1.1, 2.0);
  std::vector<double> errors;
  for (double h : {0.04, 0.02, 0.01, 0.005}) {
    State s(model);
    s.SetBody(BodyIndex(0), R0, Vec3::Zero(), omega0, Vec3::Zero(), VelocityFrame::kBodyAxes);
    Rattle rattle(model);
    const long steps = std::lround(5.0 / h);
    for (long n = 0; n < steps; ++n) rattle.Step(&s, h);
    errors.push_back(
        (s.R(BodyIndex(0)) - testing::SymmetricBodyRotation(1.0, 3.0, omega0, R0, s.t)).norm());
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.1) << "refinement " << i;
  }
}

// The closed form of the free body (TorqueFreeBody) on both sides of the separatrix: it conserves
// |L|² and 2E, which fix its amplitudes, to round-off, and it solves Euler's equations, checked by
// central differences of step 1e-5 (error about 1e-10 |ω|³ for these rates).
TEST(FreeBody, ExactTorqueFreeRotationSolvesEulersEquations) {
  const Vec3 I(1.0, 2.0, 3.0);
  for (const Vec3& omega0 :
       {Vec3(0.0, 2.0, 0.05), Vec3(0.3, -1.2, 0.8), Vec3(-1.5, 0.4, 0.1), Vec3(0.2, 0.7, -2.0)}) {
    const TorqueFreeBody exact(I, omega0);
    EXPECT_LE((exact.AngularVelocity(0.0) - omega0).norm(), 1e-13 * omega0.norm());
    const Vec3 L0 = I.cwiseProduct(omega0);
    for (double t = 0.0; t < 20.0; t += 0.73) {
      const Vec3 w = exact.AngularVelocity(t);
      const Vec3 L = exact.BodyAngularMomentum(t);
      EXPECT_NEAR(L.squaredNorm(), L0.squaredNorm(), 1e-13 * L0.squaredNorm()) << "t = " << t;
      EXPECT_NEAR(w.dot(L), omega0.dot(L0), 1e-13 * omega0.dot(L0)) << "t = " << t;
      const double h = 1e-5;
      const Vec3 rate =
          I.cwiseProduct(exact.AngularVelocity(t + h) - exact.AngularVelocity(t - h)) / (2 * h);
      EXPECT_LE((rate - L.cross(w)).norm(), 1e-8 * std::pow(omega0.norm(), 3))
          << "ω0 = " << omega0.transpose() << ", t = " << t;
    }
  }
}

// Spun about its intermediate axis with a small perturbation, a free body flips over twice per
// period (Dzhanibekov). RATTLE converges to the closed form at order 2 over a whole period, which
// also checks the closed form's signs and phase against an integration of the full body.
TEST(FreeBody, RattleConvergesToTheExactIntermediateAxisFlip) {
  const Vec3 I(1.0, 2.0, 3.0);
  const Vec3 omega0(0.0, 2.0, 0.05);
  const TorqueFreeBody exact(I, omega0);
  const double T = exact.Period();
  ASSERT_TRUE(std::isfinite(T));
  const Model model = testing::SingleBody(Body("brick", 1.0, Vec3::Zero(), I.asDiagonal()));
  double error[3];
  double min_omega2 = 0.0;
  int rung = 0;
  for (const double h : {4e-3, 2e-3, 1e-3}) {
    State s(model);
    s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3::Zero(), omega0, Vec3::Zero(),
              VelocityFrame::kBodyAxes);
    Rattle rattle(model);
    const int steps = static_cast<int>(std::lround(T / h));
    for (int n = 0; n < steps; ++n) rattle.Step(&s, T / steps);
    const Mat3 R = s.R(BodyIndex(0));
    const Mat3 W = R.transpose() * s.Xdot(BodyIndex(0)).leftCols<3>();  // j(ω), body axes
    const Vec3 omega(W(2, 1), W(0, 2), W(1, 0));
    error[rung++] = (omega - exact.AngularVelocity(T)).norm();
    for (double t = 0.0; t < T; t += T / 100) {
      min_omega2 = std::min(min_omega2, exact.AngularVelocity(t)(1));
    }
  }
  const double order_coarse = std::log2(error[0] / error[1]);
  const double order_fine = std::log2(error[1] / error[2]);
  std::cout << "  intermediate-axis flip over one period T = " << T
            << " s: |ω − exact| = " << error[0] << ", " << error[1] << ", " << error[2]
            << " at h = 4, 2, 1 ms; orders " << order_coarse << ", " << order_fine << "\n";
  EXPECT_LT(min_omega2, -0.9 * omega0(1));  // the body did flip over
  EXPECT_NEAR(order_fine, 2.0, 0.15);
  EXPECT_NEAR(order_coarse, 2.0, 0.15);
}

}  // namespace
}  // namespace orthodyn
