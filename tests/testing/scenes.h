#pragma once

// Small scenes shared by the tests.

#include <memory>
#include <random>

#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/spherical.h"

namespace orthodyn::testing {

/// A rotation drawn from a fixed seed, so that tests are repeatable.
inline Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Vec3 w(normal(rng), normal(rng), normal(rng));
  return ExpSkew(w);
}

inline Vec3 RandomVector(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  return Vec3(uniform(rng), uniform(rng), uniform(rng));
}

/// One body, no joints, no forces unless given.
inline Model SingleBody(const Body& body, const Vec3& gravity = Vec3::Zero()) {
  ModelBuilder builder;
  builder.AddBody(body);
  builder.SetGravity(gravity);
  return std::move(builder).Build();
}

/// A spherical joint between parent and child, at parent point p_P and child point p_C.
inline std::unique_ptr<Joint> Spherical(std::string name, BodyIndex parent, BodyIndex child,
                                        const Vec3& p_P, const Vec3& p_C) {
  JointSpec spec;
  spec.name = std::move(name);
  spec.type = "spherical";
  spec.bodies = {parent, child};
  spec.X_PJ.col(3) = p_P;
  spec.X_CJ.col(3) = p_C;
  return std::make_unique<SphericalJoint>(std::move(spec));
}

/// A heavy top: centre of mass 0.4 m above a ball joint at the world origin, under gravity.
inline Model HeavyTop() {
  ModelBuilder builder;
  const BodyIndex top =
      builder.AddBody(Body("top", 2.0, Vec3(0.0, 0.0, 0.4), Vec3(0.3, 0.3, 0.5).asDiagonal()));
  builder.AddJoint(Spherical("pivot", kWorld, top, Vec3::Zero(), Vec3::Zero()));
  builder.SetGravity(Vec3(0.0, 0.0, -9.81));
  return std::move(builder).Build();
}

/// The heavy top tilted 0.3 rad, spinning at 20 rad/s about its axis.
inline State SpinningTop(const Model& model) {
  State s(model);
  s.SetBody(BodyIndex(0), ExpSkew(Vec3(0.3, 0.0, 0.0)), Vec3::Zero(), Vec3(0.1, 0.2, 20.0),
            Vec3::Zero(), VelocityFrame::kBodyAxes);
  return s;
}

}  // namespace orthodyn::testing
