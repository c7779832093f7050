#include "orthodyn/core/joint_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/joints/registry.h"
#include "testing/scenes.h"

namespace orthodyn {
// Named, so that the unity build keeps these helpers apart from the other core tests'.
namespace joint_space_test {
namespace {

using ::testing::HasSubstr;
using testing::RandomRotation;
using testing::RandomVector;
using ::testing::ThrowsMessage;

constexpr double kU = std::numeric_limits<double>::epsilon();

// Every type of tree joint, one- and multi-velocity, on a branching tree: a chain from the world
// through all of them, a second child on the first link, and a free body (placed by the caller)
// with a revolute child, so that parents are the world, placed bodies and a free body.
struct Tree {
  Model model;
  BodyIndex free_body;
};

Tree BuildTree() {
  std::mt19937 rng(3);
  const JointRegistry registry = JointRegistry::WithBuiltins();
  ModelBuilder builder;
  int count = 0;
  auto add = [&](const std::string& type, BodyIndex parent) {
    const BodyIndex body = builder.AddBody(Body("b" + std::to_string(count), 1.0 + 0.1 * count,
                                                RandomVector(rng, 0.2), Mat3::Identity()));
    JointSpec spec;
    spec.name = "j" + std::to_string(count++);
    spec.type = type;
    spec.bodies = {parent, body};
    spec.X_PJ << RandomRotation(rng), RandomVector(rng, 0.5);
    spec.X_CJ << RandomRotation(rng), RandomVector(rng, 0.5);
    spec.axis = RandomVector(rng);
    builder.AddJoint(registry.Create(spec));
    return body;
  };
  BodyIndex parent = kWorld;
  BodyIndex first = kWorld;
  for (const char* type : {"revolute", "prismatic", "universal", "cylindrical", "planar",
                           "spherical", "weld", "continuous"}) {
    parent = add(type, parent);
    if (first == kWorld) first = parent;
  }
  add("prismatic", first);
  const BodyIndex free_body =
      builder.AddBody(Body("free", 2.0, Vec3(0.1, 0.0, -0.1), Mat3::Identity()));
  add("revolute", free_body);
  return {std::move(builder).Build(), free_body};
}

TEST(JointSpaceVelocityMaps, CachedMapsGiveTheDirectEffortsAndAccelerations) {
  const Tree tree = BuildTree();
  const JointSpace space(tree.model, JointSpaceOptions{true});
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random_vector = [&](Eigen::Index n) {
    return Eigen::VectorXd(Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); }));
  };
  JointVelocityMaps maps(space);
  State state(tree.model);
  const int nc = tree.model.num_coordinates();
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    state.SetBody(tree.free_body, RandomRotation(rng), RandomVector(rng), RandomVector(rng, 2.0),
                  RandomVector(rng), VelocityFrame::kWorldAxes);
    Eigen::VectorXd q = 0.5 * random_vector(space.num_positions());
    const Eigen::VectorXd v = random_vector(space.num_velocities());
    space.SetState(q, v, &state);
    const Eigen::VectorXd tau = random_vector(space.num_velocities());
    const Eigen::VectorXd xddot = random_vector(nc);

    // Both paths run the same joint code on the same numbers: equal to the last bit.
    space.CalcVelocityMaps(state, &maps);
    Eigen::VectorXd f_direct = Eigen::VectorXd::Zero(nc), f_cached = Eigen::VectorXd::Zero(nc);
    space.AddEffort(state, tau, f_direct);
    space.AddEffort(maps, tau, f_cached);
    EXPECT_EQ(f_cached, f_direct);
    Eigen::VectorXd vdot_direct, vdot_cached;
    space.GetVelocityDerivatives(state, xddot, &vdot_direct);
    space.GetVelocityDerivatives(state, maps, xddot, &vdot_cached);
    EXPECT_EQ(vdot_cached, vdot_direct);

    // And what they compute: the power of the efforts' forces on the placed motion is τᵀ v
    // (f = Vᵀ τ, V ẋ = v), to round-off in the sums of the ~12 · 10 products of f · ẋ.
    const double power_scale = (f_direct.cwiseAbs().array() * state.xdot.cwiseAbs().array()).sum();
    EXPECT_NEAR(f_direct.dot(state.xdot), tau.dot(v), 64 * kU * power_scale);
    Eigen::VectorXd v_read;
    space.GetVelocities(state, &v_read);
    EXPECT_LE((v_read - v).cwiseAbs().maxCoeff(), 64 * kU * (1.0 + v.cwiseAbs().maxCoeff()));
  }
}

TEST(JointSpaceVelocityMaps, RejectsMapsItDidNotCompute) {
  const Tree tree = BuildTree();
  const JointSpace space(tree.model, JointSpaceOptions{true});
  const JointSpace other(tree.model, JointSpaceOptions{true});
  State state(tree.model);
  JointVelocityMaps never_filled(space);
  JointVelocityMaps filled_by_other;
  other.CalcVelocityMaps(state, &filled_by_other);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(space.num_velocities());
  const Eigen::VectorXd xddot = Eigen::VectorXd::Zero(tree.model.num_coordinates());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(tree.model.num_coordinates()), vdot;
  for (const JointVelocityMaps* maps : {&never_filled, &filled_by_other}) {
    EXPECT_THAT([&] { space.AddEffort(*maps, tau, f); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(
                    "AddEffort(): the velocity maps were not computed by this JointSpace")));
    EXPECT_THAT([&] { space.GetVelocityDerivatives(state, *maps, xddot, &vdot); },
                ThrowsMessage<std::invalid_argument>(HasSubstr(
                    "GetVelocityDerivatives(): the velocity maps were not computed by this")));
  }
}

}  // namespace
}  // namespace joint_space_test
}  // namespace orthodyn
