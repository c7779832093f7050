// Particles (body.h): point masses with no rotational inertia. Where no row depends on how one is
// turned, its rotation is a gauge the solvers fix at rest; the translation is the point mass's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/integrator.h"

namespace orthodyn {
namespace {

// Unity builds share this namespace with other tests: names here are the particle's own.
constexpr double kParticleEpsilon = std::numeric_limits<double>::epsilon();
const Vec3 kParticleGravity(0.0, -9.81, 0.0);

Body Particle(const std::string& name, double mass) {
  return Body(name, mass, Vec3::Zero(), Mat3::Zero());
}

// A particle at (1, 0, 0) held by a massless rod of 1 m to a world pivot at the origin: IFToMM
// A01's pendulum (../shared/references/README.md §3), or with `ball_inertia` > 0 a ball of that
// isotropic inertia held at its centre, whose rotation the rod cannot reach.
Model RodPendulum(double ball_inertia, const Vec3& attachment = Vec3::Zero()) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex bob = builder.AddBody(
      ball_inertia > 0.0 ? Body("bob", 1.0, Vec3::Zero(), ball_inertia * Mat3::Identity())
                         : Particle("bob", 1.0));
  JointSpec rod;
  rod.name = "rod";
  rod.type = "distance";
  rod.bodies = {kWorld, bob};
  rod.X_CJ.col(3) = attachment;
  rod.attributes["length"] = "1";
  builder.AddJoint(registry.Create(rod));
  builder.SetGravity(kParticleGravity);
  return std::move(builder).Build();
}

State HorizontalRelease(const Model& model) {
  State s(model);
  s.SetBody(BodyIndex(0), Mat3::Identity(), Vec3(1.0, 0.0, 0.0), Vec3::Zero(), Vec3::Zero(),
            VelocityFrame::kWorldAxes);
  return s;
}

// Free fall is exact for every integrator here (the force is constant, and each integrates a
// constant acceleration exactly): the position is a₀ + v₀ t + ½ g t² to round-off (ε times the
// largest coordinate, per step), and the particle never turns.
TEST(Particle, FallsFreelyWithEveryIntegratorAndNeverTurns) {
  ModelBuilder builder;
  builder.AddBody(Particle("pebble", 0.2));
  builder.SetGravity(kParticleGravity);
  const Model model = std::move(builder).Build();
  ASSERT_TRUE(model.body(BodyIndex(0)).turns_freely());
  const Mat3 R0 = ExpSkew(Vec3(0.3, -0.2, 0.5));
  const Vec3 a0(1.0, 2.0, -0.5), v0(0.5, 3.0, 0.0);
  for (const std::string& name : IntegratorNames()) {
    State s(model);
    s.SetBody(BodyIndex(0), R0, a0, Vec3::Zero(), v0, VelocityFrame::kWorldAxes);
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(name, model);
    const int steps = 1000;
    const double h = 1e-3;
    for (int n = 0; n < steps; ++n) integrator->Step(&s, h);
    const double t = steps * h;
    const Vec3 exact = a0 + v0 * t + 0.5 * t * t * kParticleGravity;
    const double scale = std::max(1.0, exact.cwiseAbs().maxCoeff());
    EXPECT_LE((s.a(BodyIndex(0)) - exact).cwiseAbs().maxCoeff(),
              64 * steps * kParticleEpsilon * scale)
        << name;
    EXPECT_LE((s.R(BodyIndex(0)) - R0).cwiseAbs().maxCoeff(), 64 * steps * kParticleEpsilon)
        << name;
  }
}

// The particle pendulum against a ball held at its centre: the ball's rotation is decoupled (the
// rod meets it at its centre, gravity acts there), so both bobs move alike, step for step, up to
// the round-off each Newton iteration leaves (a few ε per step, growing at most linearly over a
// stable periodic orbit): 1e-9 over 2000 steps is a hundredfold margin on 2000 · 64 ε.
TEST(Particle, PendulumMovesAsABallHeldAtItsCentre) {
  const Model particle = RodPendulum(0.0);
  const Model ball = RodPendulum(0.1);
  ASSERT_TRUE(particle.body(BodyIndex(0)).turns_freely());
  for (const std::string& name : {std::string("rattle"), std::string("generalized-alpha")}) {
    State p = HorizontalRelease(particle), b = HorizontalRelease(ball);
    const std::unique_ptr<Integrator> on_particle = MakeIntegrator(name, particle);
    const std::unique_ptr<Integrator> on_ball = MakeIntegrator(name, ball);
    double largest = 0.0;
    for (int n = 0; n < 2000; ++n) {
      on_particle->Step(&p, 1e-3);
      on_ball->Step(&b, 1e-3);
      largest = std::max(largest, (p.a(BodyIndex(0)) - b.a(BodyIndex(0))).cwiseAbs().maxCoeff());
    }
    std::printf("%s: particle against ball, largest difference %.3g m\n", name.c_str(), largest);
    EXPECT_LE(largest, 1e-9) << name;
    // It swung: from the horizontal, 2 s is most of a period (2.37 s).
    EXPECT_LT(p.a(BodyIndex(0)).y(), -0.1) << name;
  }
}

// A row that meets a particle away from its centre depends on how it is turned: the particle is
// then not a gauge, and the solvers treat it as any body with zero principal moments.
TEST(Particle, TurnsFreelyOnlyWhereNoRowDependsOnItsRotation) {
  EXPECT_TRUE(RodPendulum(0.0).body(BodyIndex(0)).turns_freely());
  EXPECT_FALSE(RodPendulum(0.0, Vec3(0.0, 0.1, 0.0)).body(BodyIndex(0)).turns_freely());
  EXPECT_FALSE(RodPendulum(0.1).body(BodyIndex(0)).turns_freely());  // not a particle
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  const BodyIndex bead = builder.AddBody(Particle("bead", 0.1));
  JointSpec hinge;
  hinge.name = "hinge";
  hinge.type = "revolute";
  hinge.bodies = {kWorld, bead};
  builder.AddJoint(registry.Create(hinge));
  const Model hinged = std::move(builder).Build();
  EXPECT_FALSE(hinged.body(bead).turns_freely());
  // A body with zero inertia but its centre of mass off its origin is no particle: turning it
  // moves its mass.
  EXPECT_FALSE(Body("offset", 1.0, Vec3(0.1, 0.0, 0.0), Mat3::Zero()).is_particle());
}

}  // namespace
}  // namespace orthodyn
