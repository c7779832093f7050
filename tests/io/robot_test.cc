// The joint-space robot API (io/include/orthodyn/io/robot.h) on the shared robots: forward dynamics
// against the independent joint-space reference, fixed and floating base; two seconds of
// simulation under gravity on the constraint manifold with a small energy-balance drift; link
// poses; reactions against Newton's second law for the whole robot.
#include "orthodyn/io/robot.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "io/shared_robots.h"
#include "io/urdf_reference.h"
#include "orthodyn/core/error.h"
#include "orthodyn/core/joint_force_elements.h"
#include "orthodyn/core/joint_space.h"
#include "orthodyn/core/math.h"
#include "orthodyn/core/model.h"
#include "orthodyn/core/state.h"
#include "orthodyn/io/urdf_coordinates.h"
#include "orthodyn/joints/registry.h"
#include "orthodyn/solvers/forward_dynamics.h"
#include "orthodyn/solvers/workspace.h"

namespace orthodyn {
namespace {

using testing::kRobots;
using testing::ReadText;
const Vec3 kGravity(0.0, 0.0, -9.81);
const char* const kAllRobots[] = {
    "anymal.urdf",          "double_pendulum.urdf", "kinova.urdf",    "panda.urdf",
    "simple_humanoid.urdf", "solo12.urdf",          "ur5_robot.urdf", "z1.urdf"};
const char* const kLeggedRobots[] = {"solo12.urdf", "anymal.urdf", "simple_humanoid.urdf"};

const JointRegistry& Registry() { return testing::BuiltinRegistry(); }

RobotOptions Floating() {
  RobotOptions options;
  options.urdf.floating_base = true;
  return options;
}

TEST(RobotDynamics, FixedBaseMatchesTheReference) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  for (const char* name : kAllRobots) {
    SCOPED_TRACE(name);
    const std::string xml = ReadText(kRobots / name);
    const UrdfModel loaded = LoadUrdfFile(kRobots / name, Registry());
    Robot robot = Robot::FromUrdfFile(kRobots / name);
    const testing::ReferenceComparison result = testing::CompareWithUrdfReference(
        loaded, xml, kGravity, 20, 7u, 1e-8,
        [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
          return robot.ForwardDynamics(q, v, tau);
        });
    std::cout << "  " << name << ": " << result.dof
              << " DoF, Robot::ForwardDynamics vs reference over 20 states: " << result.worst_vdot
              << "\n";
  }
}

// The reference's free joint: q = (p, rotation vector), v = (ω, ν) in the base's axes, ν = Rᵀṗ.
// The API's BaseTwist is (ω, ṗ) in world axes; ω̇_body = Rᵀ ω̇_world, ν̇ = Ṙᵀ ṗ + Rᵀ p̈.
TEST(RobotDynamics, FloatingBaseMatchesTheReference) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  for (const char* name : kLeggedRobots) {
    SCOPED_TRACE(name);
    Robot robot = Robot::FromUrdfFile(kRobots / name, Floating());
    ASSERT_TRUE(robot.floating_base());
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(ReadText(kRobots / name));
    const testing::UrdfReference ref = testing::BuildUrdfReference(*urdf, /*floating_base=*/true);
    const testing::ReferenceTree tree(ref.joints, ref.bodies, kGravity);
    const int nw = robot.num_velocities();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q_ref = Eigen::VectorXd::Zero(tree.nq());
      Eigen::VectorXd v_ref = Eigen::VectorXd::Zero(tree.nv());
      Eigen::VectorXd tau_ref = Eigen::VectorXd::Zero(tree.nv());
      for (int i = 0; i < 6; ++i) {
        q_ref(i) = (i < 3 ? 0.5 : 1.5) * u(rng);
        v_ref(i) = 2.0 * u(rng);
      }
      Eigen::VectorXd q(nw), v(nw), tau(nw);
      for (int k = 0; k < nw; ++k) {
        const int r = ref.joint_of.at(robot.joint_names()[static_cast<size_t>(k)]);
        q(k) = q_ref(tree.position_offset(r)) = M_PI * u(rng);
        v(k) = v_ref(tree.velocity_offset(r)) = 2.0 * u(rng);
        tau(k) = tau_ref(tree.velocity_offset(r)) = 5.0 * u(rng);
      }
      BasePose pose;
      BaseTwist twist;
      tree.BodyPose(q_ref, 0, &pose.R, &pose.p);
      tree.BodyVelocity(q_ref, v_ref, 0, &twist.omega, &twist.v);
      BaseAcceleration base_acceleration;
      const Eigen::VectorXd qdd = robot.ForwardDynamics(q, v, tau, pose, twist, &base_acceleration);
      const Eigen::VectorXd expected = tree.Acceleration(q_ref, v_ref, tau_ref);
      Eigen::VectorXd got(tree.nv());
      got.head<3>() = pose.R.transpose() * base_acceleration.omega_dot;
      const Mat3 Rdot = Skew(twist.omega) * pose.R;
      got.segment<3>(3) = Rdot.transpose() * twist.v + pose.R.transpose() * base_acceleration.v_dot;
      for (int k = 0; k < nw; ++k) {
        got(tree.velocity_offset(ref.joint_of.at(robot.joint_names()[static_cast<size_t>(k)]))) =
            qdd(k);
      }
      const double err = testing::RelativeError(got, expected);
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-8) << "trial " << trial;
    }
    std::cout << "  " << name << " (floating base): 6 + " << nw
              << " DoF, Robot::ForwardDynamics vs reference over 20 states: " << worst << "\n";
  }
}

TEST(RobotDynamics, ForwardDynamicsLeavesTheSimulationAlone) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  Robot robot = Robot::FromUrdfFile(kRobots / "ur5_robot.urdf");
  const Eigen::VectorXd q0 = Eigen::VectorXd::LinSpaced(6, 0.1, 0.6);
  robot.SetState(q0, Eigen::VectorXd::Zero(6));
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(6, 2.0);
  robot.Step(1e-3, tau);
  const Eigen::VectorXd qdd_before = robot.qdd();
  const Eigen::VectorXd x_before = robot.state().x;
  robot.ForwardDynamics(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6),
                        Eigen::VectorXd::Constant(6, -7.0));
  EXPECT_EQ(robot.state().x, x_before);
  EXPECT_EQ(robot.qdd(), qdd_before);
  // A new run starts without efforts.
  robot.SetState(q0, Eigen::VectorXd::Zero(6));
  EXPECT_EQ(robot.qdd(),
            robot.ForwardDynamics(q0, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)));
  EXPECT_THROW(robot.ForwardDynamics(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(6),
                                     Eigen::VectorXd::Zero(6)),
               StateError);
  EXPECT_THROW(robot.Step(1e-3, Eigen::VectorXd::Zero(7)), std::invalid_argument);
  EXPECT_THROW(robot.LinkPose("no_such_link"), std::out_of_range);
  EXPECT_THROW(robot.Reaction("no_such_joint"), std::out_of_range);
  Robot floating = Robot::FromUrdfFile(kRobots / "solo12.urdf", Floating());
  EXPECT_THROW(floating.ForwardDynamics(Eigen::VectorXd::Zero(12), Eigen::VectorXd::Zero(12),
                                        Eigen::VectorXd::Zero(12)),
               std::logic_error);
}

// Robot::ForwardDynamics takes the joint spring-dampers in joint space, τ −= k (q − q₀) + d v,
// and evaluates the other compliant elements from the bodies: the same q̈ as forward dynamics with
// every element evaluated from the bodies, on the z1 (URDF damping on every joint) with a spring
// added on each joint and a point spring-damper between two links. Both solve the same system
// with the same factor; they differ by the rounding of the efforts, about ε κ relative with κ the
// conditioning of the z1's mass matrix (well below 1e3 in this pose): 1e-10 leaves room and still
// catches a wrong sign or a missing element (each changes q̈ by 1e-2 or more).
TEST(RobotDynamics, JointSpaceSpringsAndDampersMatchTheForcesOnTheBodies) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  ModelBuilder builder;
  UrdfOptions options;
  options.floating_base = false;
  UrdfInfo info = AddUrdfFile(kRobots / "z1.urdf", Registry(), options, &builder);
  builder.SetGravity(options.gravity);
  for (size_t k = 0; k < info.joint_names.size(); ++k) {
    const JointIndex j = *builder.FindJoint(info.joint_names[k]);
    builder.AddForceElement(std::make_unique<JointSpringDamper>(
        "spring " + info.joint_names[k], j, 20.0 + 5.0 * static_cast<double>(k), 0.3,
        Eigen::VectorXd::Constant(1, 0.1 * static_cast<double>(k))));
  }
  const BodyIndex first(0), last(builder.num_bodies() - 1);
  builder.AddForceElement(std::make_unique<PointSpringDamper>(
      "tether", first, Vec3(0.05, 0.0, 0.0), last, Vec3(0.0, 0.02, 0.0), 150.0, 2.0, 0.1));
  Robot robot(UrdfModel(std::move(builder).Build(), info));
  const Model& model = robot.model();
  ASSERT_GT(model.num_compliant_groups(), static_cast<int>(info.joint_names.size()));

  const JointSpace space(model, JointSpaceOptions{true});
  const UrdfJointMap map(info, model, space);
  Workspace ws(model);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = robot.num_velocities();
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(n), v(n), tau(n);
    for (int k = 0; k < n; ++k) {
      q(k) = 0.5 * u(rng);
      v(k) = 2.0 * u(rng);
      tau(k) = u(rng);
    }
    State s(model);
    space.SetState(map.ToSpacePositions(q), map.ToSpaceVelocities(v), &s);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(model.num_coordinates());
    space.AddEffort(s, map.ToSpaceEfforts(tau), f);
    CalcForwardDynamics(model, s, &ws, &f);  // every element from the bodies
    Eigen::VectorXd vdot_space;
    space.GetVelocityDerivatives(s, ws.xddot, &vdot_space);
    const Eigen::VectorXd expected = map.FromSpaceVelocities(vdot_space);
    const Eigen::VectorXd qdd = robot.ForwardDynamics(q, v, tau);
    EXPECT_LE((qdd - expected).cwiseAbs().maxCoeff(),
              1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()))
        << "trial " << trial;
  }
}

// Two seconds at h = 1 ms under gravity from a bent pose: every step ends on the manifold
// (the acceptance bound 1e-9; RATTLE's Newton tolerance is 1e-15). The energy balance is printed
// here and its order checked below.
TEST(RobotSimulation, TwoSecondsUnderGravityStayOnTheManifold) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  for (const char* name : kAllRobots) {
    SCOPED_TRACE(name);
    RobotOptions options;
    options.rattle.track_energy = true;
    Robot robot = Robot::FromUrdfFile(kRobots / name, options);
    const int n = robot.num_positions();
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) q0(k) = 0.3 * std::sin(1.0 + k);
    if (std::string(name) == "panda.urdf") q0(n - 1) = 0.02;  // the finger inside [0, 0.04]
    robot.SetState(q0, Eigen::VectorXd::Zero(n));
    for (int step = 0; step < 2000; ++step) robot.Step(1e-3);
    const IntegratorStats& stats = robot.stats();
    const EnergyBalance& energy = robot.energy();
    EXPECT_NEAR(robot.time(), 2.0, 1e-12);
    // URDF damping is a compliant row, stable at any step: a damped robot takes one RATTLE step
    // per 1 ms step (the z1's gripper needed 4 explicit substeps). Rejections of conservative
    // robots are Newton's (a fast light link), unrelated to dampers.
    if (!energy.conservative) {
      EXPECT_EQ(stats.steps, 2000) << name;
      EXPECT_EQ(stats.rejected_steps, 0) << name;
    }
    EXPECT_LE(stats.max_position_residual, 1e-9);
    EXPECT_LE(stats.max_velocity_residual, 1e-9);
    EXPECT_TRUE(std::isfinite(energy.max_drift));
    std::cout << "  " << name << ": t = " << robot.time() << " s, " << stats.steps
              << " RATTLE steps, max |Phi| = " << stats.max_position_residual
              << ", max |G xdot| = " << stats.max_velocity_residual
              << ", energy drift = " << energy.max_drift << " J"
              << (energy.conservative
                      ? std::string()
                      : " (balance with damper work " + std::to_string(energy.work) + " J)")
              << "\n";
  }
}

// RATTLE's energy error is bounded and O(h²) (symplectic, second order); with dampers the balance
// E − E₀ − W carries the trapezoidal rule's O(h²) as well. Halving h must divide the largest drift
// over the same interval by about 4; the tolerance allows 3.
TEST(RobotSimulation, EnergyBalanceDriftIsSecondOrder) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  for (const char* name : {"ur5_robot.urdf", "double_pendulum.urdf"}) {
    SCOPED_TRACE(name);
    double drift[2];
    for (int level = 0; level < 2; ++level) {
      RobotOptions options;
      options.rattle.track_energy = true;
      Robot robot = Robot::FromUrdfFile(kRobots / name, options);
      const int n = robot.num_positions();
      Eigen::VectorXd q0(n);
      for (int k = 0; k < n; ++k) q0(k) = 0.3 * std::sin(1.0 + k);
      robot.SetState(q0, Eigen::VectorXd::Zero(n));
      const double h = 2e-3 / (1 << level);
      for (int step = 0; step < (250 << level); ++step) robot.Step(h);
      drift[level] = robot.energy().max_drift;
    }
    EXPECT_GE(drift[0] / drift[1], 3.0);
    std::cout << "  " << name << ": energy-balance drift over 0.5 s at h = 2 ms: " << drift[0]
              << " J, at 1 ms: " << drift[1] << " J, ratio " << drift[0] / drift[1] << "\n";
  }
}

// Newton for the whole fixed-base robot: the reaction of the root joint on the first moving body,
// plus gravity, equals the rate of change of the robot's momentum, Σ m (R̈ c + ä). Efforts are
// internal (each acts on both sides of its joint) and do not enter.
TEST(RobotReactions, RootJointCarriesTheWholeRobot) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  Robot robot = Robot::FromUrdfFile(kRobots / "ur5_robot.urdf");
  robot.SetState(Eigen::VectorXd::LinSpaced(6, -0.5, 0.7), Eigen::VectorXd::LinSpaced(6, 1, -1));
  robot.Step(1e-3, Eigen::VectorXd::LinSpaced(6, 3.0, -3.0));
  const Model& model = robot.model();
  const State& s = robot.state();
  Vec3 momentum_rate = Vec3::Zero(), weight = Vec3::Zero();
  Workspace ws(model);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.num_coordinates());
  // The same accelerations as the robot's: its efforts of the last step at this state.
  const JointSpace space(model);
  const UrdfJointMap map(robot.info(), model, space);
  space.AddEffort(s, map.ToSpaceEfforts(Eigen::VectorXd::LinSpaced(6, 3.0, -3.0)), f);
  CalcForwardDynamics(model, s, &ws, &f);
  for (int b = 0; b < model.num_bodies(); ++b) {
    const Body& body = model.body(BodyIndex(b));
    const Eigen::Map<const Mat34> Xddot(ws.xddot.data() + kBodyCoords * b);
    momentum_rate += body.mass() * (Xddot.leftCols<3>() * body.com() + Xddot.col(3));
    weight += body.mass() * kGravity;
  }
  const JointReaction root = robot.Reaction(robot.joint_names().front());
  EXPECT_LE((root.force + weight - momentum_rate).norm(), 1e-9 * weight.norm())
      << "reaction " << root.force.transpose() << ", m a − m g "
      << (momentum_rate - weight).transpose();
}

TEST(RobotPoses, LinkPosesFollowTheBodies) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  Robot robot = Robot::FromUrdfFile(kRobots / "ur5_robot.urdf");
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, 0.2, -0.4);
  robot.SetState(q, Eigen::VectorXd::Zero(6));
  for (const UrdfFrame& frame : robot.info().frames) {
    const Mat34 X = robot.LinkPose(frame.name);
    EXPECT_LE((X.leftCols<3>().transpose() * X.leftCols<3>() - Mat3::Identity()).norm(), 1e-14);
  }
  // ee_link is merged into wrist_3_link: the same rotation up to the fixed joint's, one frame on
  // the other's body.
  const UrdfFrame* ee = robot.info().FindFrame("ee_link");
  ASSERT_NE(ee, nullptr);
  const Mat34 X_W3 = robot.LinkPose("wrist_3_link"), X_WE = robot.LinkPose("ee_link");
  EXPECT_LE((X_WE.col(3) - (X_W3.leftCols<3>() * ee->X_BF.col(3) + X_W3.col(3))).norm(), 1e-14);
  EXPECT_LE((robot.q() - q).norm(), 1e-14);
}

TEST(RobotState, FloatingBaseRoundTrip) {
  ORTHODYN_REQUIRE_SHARED_ROBOTS();
  Robot robot = Robot::FromUrdfFile(kRobots / "solo12.urdf", Floating());
  BasePose pose;
  pose.R = RotationFromRpy(Vec3(0.1, -0.2, 0.3));
  pose.p = Vec3(0.5, -0.1, 0.4);
  BaseTwist twist;
  twist.omega = Vec3(0.3, 0.2, -0.1);
  twist.v = Vec3(1.0, 0.0, 0.5);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(12, -0.6, 0.6);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(12, 0.5, -0.5);
  robot.SetState(q, v, pose, twist);
  EXPECT_LE((robot.base_pose().R - pose.R).norm(), 1e-15);
  EXPECT_LE((robot.base_pose().p - pose.p).norm(), 1e-15);
  EXPECT_LE((robot.base_twist().omega - twist.omega).norm(), 1e-14);
  EXPECT_LE((robot.base_twist().v - twist.v).norm(), 1e-15);
  EXPECT_LE((robot.q() - q).norm(), 1e-13);
  EXPECT_LE((robot.v() - v).norm(), 1e-13);
  // Free fall for 0.1 s: the centre of mass follows the parabola, which RATTLE (Störmer–Verlet
  // for the centre of mass under a constant force) reproduces to round-off.
  const auto centre_of_mass = [&](Vec3* c, Vec3* cdot) {
    const Model& model = robot.model();
    const State& s = robot.state();
    double mass = 0.0;
    *c = *cdot = Vec3::Zero();
    for (int b = 0; b < model.num_bodies(); ++b) {
      const Body& body = model.body(BodyIndex(b));
      *c += body.mass() * (s.R(BodyIndex(b)) * body.com() + s.a(BodyIndex(b)));
      *cdot += body.mass() *
               (s.Xdot(BodyIndex(b)).leftCols<3>() * body.com() + s.Xdot(BodyIndex(b)).col(3));
      mass += body.mass();
    }
    *c /= mass;
    *cdot /= mass;
  };
  Vec3 c0, cdot0, c1, cdot1;
  centre_of_mass(&c0, &cdot0);
  for (int step = 0; step < 100; ++step) robot.Step(1e-3);
  centre_of_mass(&c1, &cdot1);
  const double t = robot.time();
  EXPECT_LE((c1 - (c0 + cdot0 * t + 0.5 * kGravity * t * t)).norm(), 1e-12);
  EXPECT_LE((cdot1 - (cdot0 + kGravity * t)).norm(), 1e-12);
  EXPECT_LE(robot.stats().max_position_residual, 1e-9);
  BasePose bad = pose;
  bad.R(0, 0) = -bad.R(0, 0);
  EXPECT_THROW(robot.SetState(q, v, bad, twist), StateError);
}

}  // namespace
}  // namespace orthodyn
