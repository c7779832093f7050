// A closed loop: a spatial four-bar (revolute, universal, spherical, revolute: 17 rows on 18
// coordinates, one degree of freedom, no redundant row) moving in the x–y plane, against a
// one-degree-of-freedom reference written here from the planar loop closure.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "orthodyn/core/math.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/rattle.h"
#include "testing/scenes.h"

namespace orthodyn {
namespace {

// Grashof crank-rocker: shortest + longest = 1.6 ≤ 2.1, so the crank turns fully.
constexpr double kA = 0.4, kB = 1.2, kC = 1.0, kD = 1.1;  // crank, coupler, rocker, ground
constexpr double kMass[3] = {0.8, 1.5, 1.1};
constexpr double kLength[3] = {kA, kB, kC};

Vec3 E(double angle) { return Vec3(std::cos(angle), std::sin(angle), 0.0); }

// The planar kinematics as a function of the crank angle θ: coupler angle φ, rocker angle ψ
// (upper assembly branch) and their derivatives dφ/dθ, dψ/dθ.
struct Configuration {
  double theta, phi, psi, dphi, dpsi;
};

Configuration Solve(double theta) {
  const Vec3 P = kA * E(theta), D(kD, 0, 0);
  const Vec3 PD = D - P;
  const double l = PD.norm();
  // B at distance b from P and c from D, to the left of P → D.
  const double along = (kB * kB - kC * kC + l * l) / (2 * l);
  const double across = std::sqrt(kB * kB - along * along);
  const Vec3 u = PD / l, n(-u.y(), u.x(), 0.0);
  const Vec3 B = P + along * u + across * n;
  Configuration c{theta, std::atan2(B.y() - P.y(), B.x() - P.x()),
                  std::atan2(B.y() - D.y(), B.x() - D.x()), 0, 0};
  // d/dθ of a e(θ) + b e(φ) − c e(ψ) = 0: [−b sφ, c sψ; b cφ, −c cψ] (φ', ψ') = (a sθ, −a cθ).
  Eigen::Matrix2d J;
  J << -kB * std::sin(c.phi), kC * std::sin(c.psi), kB * std::cos(c.phi), -kC * std::cos(c.psi);
  const Eigen::Vector2d d =
      J.lu().solve(Eigen::Vector2d(kA * std::sin(theta), -kA * std::cos(theta)));
  c.dphi = d(0);
  c.dpsi = d(1);
  return c;
}

// Centres of mass and their derivatives with respect to θ.
std::array<Vec3, 3> Centres(const Configuration& c) {
  return {0.5 * kA * E(c.theta), kA * E(c.theta) + 0.5 * kB * E(c.phi),
          Vec3(kD, 0, 0) + 0.5 * kC * E(c.psi)};
}
std::array<Vec3, 3> CentreRates(const Configuration& c) {
  auto dE = [](double angle) { return Vec3(-std::sin(angle), std::cos(angle), 0.0); };
  return {0.5 * kA * dE(c.theta), kA * dE(c.theta) + 0.5 * kB * dE(c.phi) * c.dphi,
          0.5 * kC * dE(c.psi) * c.dpsi};
}

// T = ½ M(θ) θ̇², with rods' moments m L²/12 about their centres.
double EffectiveInertia(double theta) {
  const Configuration c = Solve(theta);
  const auto v = CentreRates(c);
  const double rates[3] = {1.0, c.dphi, c.dpsi};
  double M = 0.0;
  for (int i = 0; i < 3; ++i) {
    M += kMass[i] * v[static_cast<size_t>(i)].squaredNorm() +
         kMass[i] * kLength[i] * kLength[i] / 12 * rates[i] * rates[i];
  }
  return M;
}

TEST(FourBar, StaysOnTheManifoldAndMatchesTheOneDofReference) {
  const double theta0 = 0.3, rate0 = 0.5;
  ModelBuilder builder;
  std::array<BodyIndex, 3> link;
  const char* names[3] = {"crank", "coupler", "rocker"};
  for (int i = 0; i < 3; ++i) {
    const double m = kMass[i], L = kLength[i];
    link[static_cast<size_t>(i)] = builder.AddBody(
        Body(names[i], m, Vec3::Zero(), Vec3(1e-4, m * L * L / 12, m * L * L / 12).asDiagonal()));
  }
  const JointRegistry registry = JointRegistry::WithBuiltins();
  auto joint = [&](const char* name, const char* type, BodyIndex parent, BodyIndex child,
                   const Mat3& R_PJ, const Vec3& p_PJ, const Mat3& R_CJ, const Vec3& p_CJ) {
    JointSpec spec;
    spec.name = name;
    spec.type = type;
    spec.bodies = {parent, child};
    spec.X_PJ << R_PJ, p_PJ;
    spec.X_CJ << R_CJ, p_CJ;
    builder.AddJoint(registry.Create(spec));
  };
  const Mat3 I = Mat3::Identity();
  // The universal's first axis (J's x on the crank) is the plane normal, its second (J's y on the
  // coupler) lies in the plane across the coupler, so the coupler cannot spin about itself.
  Mat3 R_crank_J, R_coupler_J;
  R_crank_J << Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY();
  R_coupler_J << Vec3::UnitZ(), Vec3::UnitY(), -Vec3::UnitX();
  joint("crank_pivot", "revolute", kWorld, link[0], I, Vec3::Zero(), I, Vec3(-kA / 2, 0, 0));
  joint("crank_coupler", "universal", link[0], link[1], R_crank_J, Vec3(kA / 2, 0, 0), R_coupler_J,
        Vec3(-kB / 2, 0, 0));
  joint("coupler_rocker", "spherical", link[1], link[2], I, Vec3(kB / 2, 0, 0), I,
        Vec3(kC / 2, 0, 0));
  joint("rocker_pivot", "revolute", kWorld, link[2], I, Vec3(kD, 0, 0), I, Vec3(-kC / 2, 0, 0));
  // Gravity normal to the plane: it loads every joint but does no work on the planar motion.
  builder.SetGravity(Vec3(0, 0, -9.81));
  const Model model = std::move(builder).Build();

  State s(model);
  {
    const Configuration c = Solve(theta0);
    const auto G = Centres(c);
    const auto dG = CentreRates(c);
    const double angles[3] = {c.theta, c.phi, c.psi};
    const double rates[3] = {1.0, c.dphi, c.dpsi};
    for (int i = 0; i < 3; ++i) {
      s.SetBody(link[static_cast<size_t>(i)], ExpSkew(angles[i] * Vec3::UnitZ()),
                G[static_cast<size_t>(i)], rates[i] * rate0 * Vec3::UnitZ(),
                dG[static_cast<size_t>(i)] * rate0);
    }
  }

  // Reference: energy ½ M(θ) θ̇² is conserved, so θ̇ = √(2E / M(θ)) > 0; RK4 at 1e-4 s has an error
  // of order 1e-16 here, far below the 1e-6 rad asked of the simulation.
  const double energy = 0.5 * EffectiveInertia(theta0) * rate0 * rate0;
  auto rate = [&](double theta) { return std::sqrt(2 * energy / EffectiveInertia(theta)); };
  double theta_ref = theta0;
  const double dt_ref = 1e-4;
  int ref_steps = 0;

  Rattle rattle(model);
  const double h = 1e-3;
  double worst = 0.0, unwrapped = theta0, previous = theta0;
  for (int n = 1; n <= 10000; ++n) {
    rattle.Step(&s, h);
    // crank angle from its rotation, unwrapped
    const Vec3 x_axis = s.R(link[0]).col(0);
    double angle = std::atan2(x_axis.y(), x_axis.x());
    double delta = std::remainder(angle - previous, 2 * M_PI);
    unwrapped += delta;
    previous = angle;
    if (n % 100 == 0) {
      while (ref_steps * dt_ref < n * h - 1e-12) {
        const double k1 = rate(theta_ref), k2 = rate(theta_ref + 0.5 * dt_ref * k1);
        const double k3 = rate(theta_ref + 0.5 * dt_ref * k2), k4 = rate(theta_ref + dt_ref * k3);
        theta_ref += dt_ref / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        ++ref_steps;
      }
      worst = std::max(worst, std::abs(unwrapped - theta_ref));
    }
  }
  std::printf(
      "four-bar: crank turned %.3f rad; max |crank - reference| %.3e rad; max |Phi| %.3e; "
      "max |G xdot| %.3e\n",
      unwrapped - theta0, worst, rattle.stats().max_position_residual,
      rattle.stats().max_velocity_residual);
  EXPECT_GT(unwrapped - theta0, 4.0);  // the crank really turns
  EXPECT_LE(rattle.stats().max_position_residual, 1e-10);
  EXPECT_LE(rattle.stats().max_velocity_residual, 1e-10);
  EXPECT_LE(worst, 1e-6);
}

}  // namespace
}  // namespace orthodyn
