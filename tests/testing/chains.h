#pragma once

// Random open chains described once and built twice: as an orthodyn Model (maximal coordinates,
// joints from the registry) and as the independent joint-space reference of the tests.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/model.h"
#include "orthodyn/joints/registry.h"
#include "testing/joint_space_reference.h"
#include "testing/scenes.h"

namespace orthodyn::testing {

struct ChainLink {
  std::string type;  // registry name
  ReferenceJoint::Type reference_type;
  Mat3 R_PJ = Mat3::Identity(), R_CJ = Mat3::Identity();
  Vec3 p_PJ = Vec3::Zero(), p_CJ = Vec3::Zero(), axis = Vec3::UnitZ();
  double mass = 1.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia_G = Mat3::Identity();
  double damping = 0.0;
};

inline JointSpec ChainJointSpec(const ChainLink& link, int index, BodyIndex parent,
                                BodyIndex child) {
  JointSpec spec;
  spec.name = "j" + std::to_string(index);
  spec.type = link.type;
  spec.bodies = {parent, child};
  spec.X_PJ << link.R_PJ, link.p_PJ;
  spec.X_CJ << link.R_CJ, link.p_CJ;
  spec.axis = link.axis;
  return spec;
}

/// Link i hangs from link i − 1 (link 0 from the world). A link's damping becomes a
/// JointSpringDamper with zero stiffness.
inline Model BuildChainModel(const std::vector<ChainLink>& links, const Vec3& gravity) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  BodyIndex parent = kWorld;
  for (size_t i = 0; i < links.size(); ++i) {
    const ChainLink& link = links[i];
    const BodyIndex body =
        builder.AddBody(Body("link" + std::to_string(i), link.mass, link.com, link.inertia_G));
    auto joint = registry.Create(ChainJointSpec(link, static_cast<int>(i), parent, body));
    const int nq = joint->num_positions();
    const JointIndex j = builder.AddJoint(std::move(joint));
    if (link.damping > 0.0) {
      builder.AddForceElement(std::make_unique<JointSpringDamper>(
          "damper" + std::to_string(i), j, 0.0, link.damping, Eigen::VectorXd::Zero(nq)));
    }
    parent = body;
  }
  builder.SetGravity(gravity);
  return std::move(builder).Build();
}

inline ReferenceTree BuildChainReference(const std::vector<ChainLink>& links, const Vec3& gravity) {
  std::vector<ReferenceJoint> joints;
  std::vector<ReferenceBody> bodies;
  for (size_t i = 0; i < links.size(); ++i) {
    const ChainLink& link = links[i];
    ReferenceJoint joint;
    joint.type = link.reference_type;
    joint.parent = static_cast<int>(i) - 1;
    joint.R_PJ = link.R_PJ;
    joint.p_PJ = link.p_PJ;
    joint.R_CJ = link.R_CJ;
    joint.p_CJ = link.p_CJ;
    joint.axis = link.axis;
    joint.damping = link.damping;
    joints.push_back(joint);
    bodies.push_back({link.mass, link.com, link.inertia_G});
  }
  return ReferenceTree(joints, bodies, gravity);
}

/// Random joint types from `types` (registry names), random frames, axes, inertias.
inline std::vector<ChainLink> RandomChain(int n, const std::vector<std::string>& types,
                                          std::mt19937& rng) {
  std::uniform_int_distribution<size_t> pick(0, types.size() - 1);
  std::uniform_real_distribution<double> uniform(0.2, 1.0);
  std::vector<ChainLink> links;
  for (int i = 0; i < n; ++i) {
    ChainLink link;
    link.type = types[pick(rng)];
    if (link.type == "revolute") link.reference_type = ReferenceJoint::Type::kRevolute;
    if (link.type == "prismatic") link.reference_type = ReferenceJoint::Type::kPrismatic;
    if (link.type == "universal") link.reference_type = ReferenceJoint::Type::kUniversal;
    if (link.type == "spherical") link.reference_type = ReferenceJoint::Type::kSpherical;
    link.R_PJ = RandomRotation(rng);
    link.R_CJ = RandomRotation(rng);
    link.p_PJ = RandomVector(rng, 0.5);
    link.p_CJ = RandomVector(rng, 0.5);
    link.axis = RandomVector(rng).normalized();
    link.mass = 0.5 + uniform(rng);
    link.com = RandomVector(rng, 0.3);
    const Mat3 R = RandomRotation(rng);
    const Vec3 moments(uniform(rng), uniform(rng), uniform(rng));
    // Keep the triangle inequality here; the tests that want it violated say so.
    const Vec3 m = moments + Vec3::Constant(0.5 * moments.maxCoeff());
    link.inertia_G = R * m.asDiagonal() * R.transpose();
    links.push_back(link);
  }
  return links;
}

}  // namespace orthodyn::testing
