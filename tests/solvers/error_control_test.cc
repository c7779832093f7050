// Error-controlled integration (Integrator::Advance with rtol) through what fixed steps cannot
// pass: the velocity spike of a cart-pole whose cart is 10⁶ times lighter than its pendulum, and
// the singular (all-collinear) passages of a four-bar without redundant rows.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/integrator.h"
#include "orthodyn/solvers/rattle.h"

namespace orthodyn {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A cart of 1e-6 kg on a rail along x and a pole of length 1 carrying 1 kg at its tip (a small
// sphere, so that its inertia is definite), about the y axis; gravity −z.
Model LightCartPole() {
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  const BodyIndex cart =
      builder.AddBody(Body("cart", 1e-6, Vec3::Zero(), Vec3::Constant(1e-8).asDiagonal()));
  const BodyIndex pole =
      builder.AddBody(Body("pole", 1.0, Vec3(0, 0, -1), Vec3::Constant(1e-4).asDiagonal()));
  auto add = [&](const char* name, const char* type, BodyIndex parent, BodyIndex child,
                 const Vec3& axis) {
    JointSpec spec;
    spec.name = name;
    spec.type = type;
    spec.bodies = {parent, child};
    spec.axis = axis;
    builder.AddJoint(registry.Create(spec));
  };
  add("rail", "prismatic", kWorld, cart, Vec3::UnitX());
  add("hinge", "revolute", cart, pole, Vec3::UnitY());
  builder.SetGravity(Vec3(0, 0, -9.81));
  return std::move(builder).Build();
}

struct ControlledRun {
  State state;
  IntegratorStats stats;
  double cpu_s;
};

ControlledRun Integrate(const Model& model, State state, double t_end, double rtol, double atol) {
  Rattle rattle(model);
  IntegratorOptions policy;
  policy.rtol = rtol;
  policy.atol = atol;
  policy.h_min = 1e-12;
  rattle.set_options(policy);
  const auto start = std::chrono::steady_clock::now();
  rattle.Advance(&state, t_end, 1e-3);
  const double cpu =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {state, rattle.stats(), cpu};
}

// A step-doubling controller keeps each step's local error within the tolerance; the global
// error of a stable problem then scales with the tolerance, so a run at 100× tighter tolerance is
// a reference for it: the final point must agree to better than 1e-4 (the bound) at
// rtol = 1e-8, where ~2e4 steps with local errors of 1e-8 add up to about 1e-4 at worst.
TEST(ErrorControl, LightCartPoleRunsTenSecondsAndConvergesWithTheTolerance) {
  const Model model = LightCartPole();
  const JointSpace space(model);
  State start(model);
  Eigen::VectorXd q(2);
  q << 0.0, kPi / 2;  // released horizontal
  space.SetState(q, Eigen::VectorXd::Zero(2), &start);
  const ControlledRun coarse = Integrate(model, start, 10.0, 1e-8, 1e-10);
  const ControlledRun fine = Integrate(model, start, 10.0, 1e-10, 1e-12);
  EXPECT_NEAR(coarse.state.t, 10.0, 1e-12);
  const double difference = (coarse.state.x - fine.state.x).cwiseAbs().maxCoeff();
  std::cout << "  cart-pole, 10 s: rtol 1e-8: " << coarse.stats.steps << " steps ("
            << coarse.stats.rejected_steps << " rejected, h from " << coarse.stats.min_step
            << " to " << coarse.stats.max_step << "), " << coarse.cpu_s
            << " s; rtol 1e-10: " << fine.stats.steps << " steps, " << fine.cpu_s
            << " s; max |x_coarse - x_fine| = " << difference << "\n";
  EXPECT_LT(difference, 1e-4);
  EXPECT_LE(coarse.stats.max_position_residual, 1e-12);
}

// IFToMM A02 with N = 1 (references/README.md §4): crank, coupler and rocker, uniform rods of
// 1 m and 1 kg, the crank vertical at x = 0 with its tip B0 moving at 1 m/s along x, gravity −y.
// Revolute, universal, spherical, revolute: 17 rows for 18 freedoms, none redundant; every time
// the links are collinear (horizontal) the rows lose rank for an instant.
Model FourBar() {
  ModelBuilder builder;
  const JointRegistry registry = JointRegistry::WithBuiltins();
  const double axial = 1e-3;  // a rod with an axial inertia, so the Schur path serves it
  const double transverse = 1.0 / 12.0;
  const BodyIndex crank = builder.AddBody(
      Body("crank", 1.0, Vec3(0, 0.5, 0), Vec3(transverse, axial, transverse).asDiagonal()));
  const BodyIndex coupler = builder.AddBody(
      Body("coupler", 1.0, Vec3(0.5, 0, 0), Vec3(axial, transverse, transverse).asDiagonal()));
  const BodyIndex rocker = builder.AddBody(
      Body("rocker", 1.0, Vec3(0, 0.5, 0), Vec3(transverse, axial, transverse).asDiagonal()));
  auto add = [&](const char* name, const char* type, BodyIndex parent, BodyIndex child,
                 const Vec3& on_parent, const Vec3& on_child, const Mat3& R_J) {
    JointSpec spec;
    spec.name = name;
    spec.type = type;
    spec.bodies = {parent, child};
    spec.X_PJ << R_J, on_parent;
    spec.X_CJ << R_J, on_child;
    spec.axis = Vec3::UnitZ();
    builder.AddJoint(registry.Create(spec));
  };
  // The universal's first axis (J's x) along z, the plane's normal; its second along y, across the
  // coupler in the plane (along the coupler it would let the coupler spin between B and C).
  Mat3 universal_axes;
  universal_axes << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  add("A", "revolute", kWorld, crank, Vec3::Zero(), Vec3::Zero(), Mat3::Identity());
  add("B", "universal", crank, coupler, Vec3(0, 1, 0), Vec3::Zero(), universal_axes);
  add("C", "spherical", coupler, rocker, Vec3(1, 0, 0), Vec3(0, 1, 0), Mat3::Identity());
  add("D", "revolute", kWorld, rocker, Vec3(1, 0, 0), Vec3::Zero(), Mat3::Identity());
  builder.SetGravity(Vec3(0, -9.81, 0));
  return std::move(builder).Build();
}

State FourBarStart(const Model& model) {
  State state(model);
  const Mat3 I = Mat3::Identity();
  state.SetBody(BodyIndex(0), I, Vec3::Zero(), Vec3(0, 0, -1), Vec3::Zero());
  state.SetBody(BodyIndex(1), I, Vec3(0, 1, 0), Vec3::Zero(), Vec3(1, 0, 0));
  state.SetBody(BodyIndex(2), I, Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3::Zero());
  return state;
}

// The parallelogram moves as one degree of freedom θ (the crank's angle from +x; the coupler
// translates): T = ½ (2 m L²/3 + m L²) θ̇², V = 2 m g L sin θ, so (5/3) θ̈ = −2 g cos θ for
// m = L = 1. Integrated here by RK4 at 1e-5 s (error ~1e-15), an independent reference for B0.
Vec3 ParallelogramB0(double t_end) {
  const double g = 9.81;
  auto acceleration = [g](double theta) { return -1.2 * g * std::cos(theta); };
  double theta = kPi / 2, omega = -1.0;
  const int steps = static_cast<int>(std::lround(t_end / 1e-5));
  const double h = t_end / steps;
  for (int n = 0; n < steps; ++n) {
    const double k1 = omega, l1 = acceleration(theta);
    const double k2 = omega + 0.5 * h * l1, l2 = acceleration(theta + 0.5 * h * k1);
    const double k3 = omega + 0.5 * h * l2, l3 = acceleration(theta + 0.5 * h * k2);
    const double k4 = omega + h * l3, l4 = acceleration(theta + h * k3);
    theta += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    omega += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
  return Vec3(std::cos(theta), std::sin(theta), 0.0);
}

// RATTLE at steps of 1 ms (halved where Newton needs it, next to a collinear passage) passes all
// 20 passages in 20 s on the parallelogram branch. A second-order method at h = 1e-3 with
// |θ̈| ≲ 12 and |θ̇| ≲ 7 is within about 1e-3 of the reference over 20 s (the phase error grows
// linearly, C h² t). Generalized-α at fixed steps does not pass: its Newton diverges at the
// passage near t = 10 even at h = 1.6e-5; with error control it passes (the next test).
TEST(SingularPassages, FourBarAtFixedStepsFollowsTheParallelogram) {
  const Model model = FourBar();
  for (const char* name : {"rattle"}) {
    State state = FourBarStart(model);
    std::unique_ptr<Integrator> integrator = MakeIntegrator(name, model);
    for (const double t : {1.0, 5.0, 10.0, 20.0}) {
      integrator->Advance(&state, t, 1e-3);
      const Vec3 B0 = state.R(BodyIndex(0)) * Vec3(0, 1, 0) + state.a(BodyIndex(0));
      EXPECT_LT((B0 - ParallelogramB0(t)).norm(), 1e-3) << name << " at t = " << t;
    }
    std::cout << "  four-bar, " << name << ", 20 s at 1 ms: " << integrator->stats().steps
              << " steps, " << integrator->stats().rejected_newton
              << " rejected by Newton (halved) next to the passages\n";
    EXPECT_LE(integrator->stats().max_position_residual, 1e-12) << name;
  }
}

// With error control both integrators pass all 20 passages: next to each, Newton holds the rows
// to round-off while fixing the links' relative angle only to √ε (a row is quadratic in it
// there), which the velocity tolerance atol / h (IntegratorOptions) absorbs. A step-doubling
// controller of order p keeps the global error near C tol^(p / (p + 1)), so a 100× tighter
// tolerance leaves a second-order method 100^(2/3) ≈ 22 times closer to the reference; a run that
// left the parallelogram (for the crossed branch) at a passage would be O(1) away and gain
// nothing from the tighter tolerance.
TEST(ErrorControl, FourBarPassesItsSingularConfigurations) {
  const Model model = FourBar();
  for (const char* name : {"rattle", "generalized-alpha"}) {
    double error[2];
    int rung = 0;
    for (const double tolerance : {1e-6, 1e-8}) {
      State state = FourBarStart(model);
      std::unique_ptr<Integrator> integrator = MakeIntegrator(name, model);
      IntegratorOptions policy;
      policy.rtol = tolerance;
      policy.atol = tolerance;
      policy.h_min = 1e-12;
      integrator->set_options(policy);
      const auto start = std::chrono::steady_clock::now();
      integrator->Advance(&state, 20.0, 1e-3);
      const double cpu =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const Vec3 B0 = state.R(BodyIndex(0)) * Vec3(0, 1, 0) + state.a(BodyIndex(0));
      error[rung++] = (B0 - ParallelogramB0(20.0)).norm();
      const IntegratorStats& stats = integrator->stats();
      std::cout << "  four-bar, " << name << ", 20 s at rtol = atol = " << tolerance
                << ": |B0 - reference| = " << error[rung - 1] << ", " << stats.steps << " steps ("
                << stats.rejected_steps << " rejected, h from " << stats.min_step << " to "
                << stats.max_step << "), " << cpu << " s\n";
      EXPECT_NEAR(state.t, 20.0, 1e-12) << name;
      EXPECT_LE(stats.max_position_residual, 1e-12) << name;
    }
    EXPECT_LT(error[1], 1e-2) << name;
    EXPECT_GT(error[0] / error[1], 10.0) << name << ": the error does not follow the tolerance";
  }
}

}  // namespace
}  // namespace orthodyn
