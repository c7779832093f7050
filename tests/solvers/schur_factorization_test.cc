// The three factorizations of the joint rows' Schur complement (WorkspaceOptions::
// schur_factorization) solve the same system, CHOLMOD and SimplicialCholesky in the same
// elimination order and BlockTreeCholesky joint by joint in an order without fill: on every scene
// they must give the same accelerations and multipliers up to rounding, and RATTLE the same
// trajectory.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_loader.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/rattle.h"
#include "orthodyn/solvers/workspace.h"
#include "testing/chains.h"
#include "testing/scenes.h"
#include "testing/shared_robots.h"

namespace orthodyn {
namespace {

// Backward-stable Cholesky factorizations in any order: the results differ by about n ε κ(Ŝ)
// relative, with n the joint rows and κ(Ŝ) the equilibrated S's condition number; the scenes below
// have n ≤ 200 and κ(Ŝ) well below 1e4, so 1e-9 leaves a wide margin and still catches any wrong
// entry.
constexpr double kAgreement = 1e-9;

Workspace MakeWorkspace(const Model& model, SchurFactorization factorization) {
  WorkspaceOptions options;
  options.schur_factorization = factorization;
  return Workspace(model, options);
}

// The block-tree factorization serves joint graphs with an elimination order without fill
// (trees, and loops closed through the world alone); any other gets the simplicial one instead,
// reported as such.
void ExpectSameForwardDynamics(const Model& model, const State& s, const std::string& scene,
                               bool without_fill = true) {
  Workspace cholmod = MakeWorkspace(model, SchurFactorization::kCholmod);
  Workspace simplicial = MakeWorkspace(model, SchurFactorization::kSimplicial);
  Workspace block_tree = MakeWorkspace(model, SchurFactorization::kBlockTree);
  Workspace automatic = MakeWorkspace(model, SchurFactorization::kAuto);
  ASSERT_EQ(cholmod.schur_factorization(), SchurFactorization::kCholmod) << scene;
  ASSERT_EQ(simplicial.schur_factorization(), SchurFactorization::kSimplicial) << scene;
  ASSERT_EQ(block_tree.schur_factorization(),
            without_fill ? SchurFactorization::kBlockTree : SchurFactorization::kSimplicial)
      << scene;
  if (without_fill) {
    EXPECT_EQ(automatic.schur_factorization(), SchurFactorization::kBlockTree) << scene;
  }
  CalcForwardDynamics(model, s, &cholmod);
  const double scale = 1.0 + cholmod.xddot.cwiseAbs().maxCoeff();
  const double mu_scale = 1.0 + cholmod.mu.cwiseAbs().maxCoeff();
  for (Workspace* other : {&simplicial, &block_tree}) {
    CalcForwardDynamics(model, s, other);
    const double difference = (cholmod.xddot - other->xddot).cwiseAbs().maxCoeff();
    EXPECT_LE(difference, kAgreement * scale) << scene << ", " << other->solver_method();
    EXPECT_LE((cholmod.mu - other->mu).cwiseAbs().maxCoeff(), kAgreement * mu_scale)
        << scene << ", " << other->solver_method();
    std::printf("%s, %s: %d joint rows, max |Δẍ| = %.2e (|ẍ| ≤ %.2e)\n", scene.c_str(),
                other->solver_method().c_str(), model.num_joint_rows(), difference, scale - 1.0);
  }
}

State RandomJointState(const Model& model, std::mt19937& rng) {
  const JointSpace space(model);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(space.num_positions()), v(space.num_velocities());
  for (Eigen::Index k = 0; k < q.size(); ++k) q(k) = 0.5 * u(rng);
  for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = u(rng);
  State s(model);
  space.SetState(q, v, &s);
  return s;
}

// Every body at a random pose and velocity: off the joints' manifold, which forward dynamics
// does not need.
State RandomBodyState(const Model& model, std::mt19937& rng) {
  State s(model);
  for (int b = 0; b < model.num_bodies(); ++b) {
    s.SetBody(BodyIndex(b), testing::RandomRotation(rng), testing::RandomVector(rng, 0.3),
              testing::RandomVector(rng), testing::RandomVector(rng));
  }
  return s;
}

TEST(SchurFactorization, BothAgreeOnTheHeavyTop) {
  const Model model = testing::HeavyTop();
  ExpectSameForwardDynamics(model, testing::SpinningTop(model), "heavy top");
}

TEST(SchurFactorization, BothAgreeOnRandomChainsOfEveryJointType) {
  std::mt19937 rng(11);
  for (int n : {1, 7, 40}) {
    const auto links =
        testing::RandomChain(n, {"revolute", "prismatic", "universal", "spherical"}, rng);
    const Model model = testing::BuildChainModel(links, Vec3(0, 0, -9.81));
    ExpectSameForwardDynamics(model, RandomJointState(model, rng),
                              "random chain of " + std::to_string(n));
  }
}

// A closed loop (crank, coupler, rocker: revolute–spherical–spherical–revolute) at a
// configuration off the loop's manifold. Closed through the world, its joints couple in a path
// (the world is no unknown), which the block-tree factorization takes; closed through a moving
// frame hinged to the world, they couple in a cycle, where every order makes fill and the block
// tree hands over to the simplicial factorization.
TEST(SchurFactorization, AllAgreeOnAClosedLoop) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  for (const bool moving_frame : {false, true}) {
    ModelBuilder builder;
    const Mat3 I = Vec3(0.02, 0.03, 0.01).asDiagonal();
    const BodyIndex frame =
        moving_frame ? builder.AddBody(Body("frame", 2.0, Vec3(0.2, 0, 0), I)) : kWorld;
    const BodyIndex crank = builder.AddBody(Body("crank", 1.0, Vec3(0, 0, 0.1), I));
    const BodyIndex coupler = builder.AddBody(Body("coupler", 0.5, Vec3(0.2, 0, 0), I));
    const BodyIndex rocker = builder.AddBody(Body("rocker", 0.8, Vec3(0, 0, 0.15), I));
    auto add = [&](const std::string& name, const std::string& type, BodyIndex a, BodyIndex b,
                   const Vec3& p_a, const Vec3& p_b) {
      JointSpec spec;
      spec.name = name;
      spec.type = type;
      spec.bodies = {a, b};
      spec.axis = Vec3::UnitY();
      spec.X_PJ.col(3) = p_a;
      spec.X_CJ.col(3) = p_b;
      builder.AddJoint(registry.Create(spec));
    };
    if (moving_frame) add("world-frame", "revolute", kWorld, frame, Vec3::Zero(), Vec3::Zero());
    add("ground-crank", "revolute", frame, crank, Vec3::Zero(), Vec3::Zero());
    add("crank-coupler", "spherical", crank, coupler, Vec3(0, 0, 0.2), Vec3::Zero());
    add("coupler-rocker", "spherical", coupler, rocker, Vec3(0.4, 0, 0), Vec3(0, 0, 0.3));
    add("rocker-ground", "revolute", rocker, frame, Vec3::Zero(), Vec3(0.4, 0, -0.1));
    builder.SetGravity(Vec3(0, 0, -9.81));
    const Model model = std::move(builder).Build();
    std::mt19937 rng(5);
    ExpectSameForwardDynamics(model, RandomBodyState(model, rng),
                              moving_frame ? "closed loop on a moving frame" : "closed loop",
                              /*without_fill=*/!moving_frame);
  }
}

// Every shared robot (trees with branches, the panda's mimic coupling row), with a fixed base and
// a floating one. The floating robot takes the fixed one's joint state with its root at the
// origin, so that both are on their joints' manifold (random body poses make S of a robot with
// light fingers far worse conditioned than any state it can reach).
TEST(SchurFactorization, BothAgreeOnTheSharedRobots) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const JointRegistry registry = JointRegistry::WithBuiltins();
  std::mt19937 rng(3);
  for (const auto& entry : std::filesystem::directory_iterator(testing::kSharedRobots)) {
    if (entry.path().extension() != ".urdf") continue;
    const std::string name = entry.path().stem().string();
    const UrdfModel fixed = LoadUrdfFile(entry.path(), registry);
    const State fixed_state = RandomJointState(fixed.model, rng);
    ExpectSameForwardDynamics(fixed.model, fixed_state, name);
    UrdfOptions options;
    options.floating_base = true;
    const UrdfModel floating = LoadUrdfFile(entry.path(), registry, options);
    State s(floating.model);
    for (int b = 0; b < floating.model.num_bodies(); ++b) {
      const auto same = fixed.model.FindBody(floating.model.body(BodyIndex(b)).name());
      if (!same) continue;  // the root: at rest at the origin
      s.x.segment<kBodyCoords>(kBodyCoords * b) =
          fixed_state.x.segment<kBodyCoords>(kBodyCoords * same->value());
      s.xdot.segment<kBodyCoords>(kBodyCoords * b) =
          fixed_state.xdot.segment<kBodyCoords>(kBodyCoords * same->value());
    }
    ExpectSameForwardDynamics(floating.model, s, name + " (floating)");
  }
}

// RATTLE's Newton and projections through each factor: the same trajectory to rounding.
// Rounding differences are amplified by a chain's sensitivity over 0.2 s (a Lyapunov factor of
// order e^(λ t) with λ of a few per second): far below 1e-9 still.
void ExpectSameRattleTrajectory(const Model& model, const State& start, const std::string& scene) {
  for (const SchurFactorization other :
       {SchurFactorization::kSimplicial, SchurFactorization::kBlockTree}) {
    State a = start, b = start;
    WorkspaceOptions cholmod, options;
    cholmod.schur_factorization = SchurFactorization::kCholmod;
    options.schur_factorization = other;
    Rattle ra(model, RattleOptions{}, cholmod), rb(model, RattleOptions{}, options);
    ASSERT_EQ(rb.workspace().schur_factorization(), other) << scene;
    for (int n = 0; n < 200; ++n) {
      ra.Step(&a, 1e-3);
      rb.Step(&b, 1e-3);
    }
    EXPECT_LE((a.x - b.x).cwiseAbs().maxCoeff(), kAgreement) << scene;
    EXPECT_LE((a.xdot - b.xdot).cwiseAbs().maxCoeff(),
              kAgreement * (1.0 + a.xdot.cwiseAbs().maxCoeff()))
        << scene;
  }
}

TEST(SchurFactorization, RattleFollowsTheSameTrajectoryWithEach) {
  std::mt19937 rng(8);
  const auto links = testing::RandomChain(12, {"revolute", "universal", "spherical"}, rng);
  const Model model = testing::BuildChainModel(links, Vec3(0, 0, -9.81));
  ExpectSameRattleTrajectory(model, RandomJointState(model, rng), "random chain of 12");
}

// Dampers on the joints' coordinates are compliant rows on the joint's two bodies, which the
// block tree factors in one block with the joint's rows (rows renumbered inside the factor).
// Damping from weak (explicit to O(h³)) to strong (h d over the link's inertia of order 1,
// implicit) on chains of one, two (the whole system one block per joint) and twelve links.
TEST(SchurFactorization, RattleFollowsTheSameTrajectoryWithDampedJoints) {
  std::mt19937 rng(21);
  for (const int n : {1, 2, 12}) {
    auto links = testing::RandomChain(n, {"revolute", "prismatic", "universal"}, rng);
    for (size_t i = 0; i < links.size(); ++i) links[i].damping = i % 2 == 0 ? 0.05 : 500.0;
    const Model model = testing::BuildChainModel(links, Vec3(0, 0, -9.81));
    ASSERT_GT(model.num_compliant_groups(), 0);
    ExpectSameRattleTrajectory(model, RandomJointState(model, rng),
                               "damped chain of " + std::to_string(n));
  }
}

// The damped shared robots (the panda, the z1, the double pendulum: every joint damped in its
// URDF), as the Robot benchmarks step them.
TEST(SchurFactorization, RattleFollowsTheSameTrajectoryOnTheDampedSharedRobots) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  const JointRegistry registry = JointRegistry::WithBuiltins();
  std::mt19937 rng(4);
  int damped = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::kSharedRobots)) {
    if (entry.path().extension() != ".urdf") continue;
    const UrdfModel robot = LoadUrdfFile(entry.path(), registry);
    if (robot.model.num_compliant_groups() == 0) continue;
    ++damped;
    ExpectSameRattleTrajectory(robot.model, RandomJointState(robot.model, rng),
                               entry.path().stem().string());
  }
  EXPECT_GE(damped, 3);  // the panda, the z1 and the double pendulum
}

}  // namespace
}  // namespace orthodyn
